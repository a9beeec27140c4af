// probe_publisher: publishes probe::Reading (probe.idl, compiled only into this program) at a known rate, count
// and QoS, for the introspection tests. Values are functions of the index alone (see probe.idl), so a test can
// check every printed or exported value exactly.
//   --lossy: a writer that loses samples on purpose: keep-last 1 history, asynchronous publishing through a flow
//   controller of one sample per 50 ms, bursts of 5 writes; the samples replaced in its history before they
//   were sent never reach any reader, so a recorder sees gaps in its sequence numbers.
//   --keep-all: keep-all history of --depth samples, so a reliable write blocks rather than drops a sample a
//   reader has not acknowledged (the recorder's load benchmark).
// A history that loses nothing is allocated whole (allocated_samples = depth): Fast DDS 2.9 grows each matched
// reader's list of changes one element at a time past the allocation, copying it every time (perf: a third of
// the publisher's time at a depth of 30 000, and 10 kHz was out of reach).
// Prints "published N" on stdout when done; SIGINT/SIGTERM stop it cleanly.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include "probe.h"
#include "probePubSubTypes.h"
#include "probeTypeObject.h"

namespace fdds = eprosima::fastdds::dds;

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"probe_publisher: probe::Reading at a known rate and QoS"};
  int domain = 0;
  std::string topic_name = "probe/Reading", sensor = "s1", reliability = "reliable", durability = "volatile";
  double rate = 100.0, wait_s = 1.0, linger_s = 1.0;
  long count = 100;
  int depth = 1000;
  bool lossy = false, no_cyclone = false, keep_all = false;
  cli.add_option("--domain", domain)->check(CLI::Range(0, 232));
  cli.add_option("--topic", topic_name);
  cli.add_option("--sensor", sensor);
  cli.add_option("--rate", rate, "[Hz]")->check(CLI::PositiveNumber);
  cli.add_option("--count", count, "samples to publish (0: until SIGINT)");
  cli.add_option("--reliability", reliability)->check(CLI::IsMember({"reliable", "best_effort"}));
  cli.add_option("--durability", durability)->check(CLI::IsMember({"volatile", "transient_local"}));
  cli.add_option("--depth", depth, "keep-last depth (keep-all: the most samples held)")->check(CLI::Range(1, 10'000'000));
  cli.add_flag("--keep-all", keep_all, "keep-all history: a reliable write waits for acknowledgements, never drops");
  cli.add_option("--wait", wait_s, "[s] wait for a matched reader (at most) before publishing");
  cli.add_option("--linger", linger_s, "[s] stay after the last sample (acknowledgements, late joiners)");
  cli.add_flag("--lossy", lossy, "lose samples on purpose (see the file comment)");
  cli.add_flag("--type-information", no_cyclone, "also announce TypeInformation (Fast DDS default)");
  CLI11_PARSE(cli, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  registerprobeTypes();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pq = factory->get_default_participant_qos();
  pq.name("probe_publisher");
  pq.transport().use_builtin_transports = false;
  pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  static const char* kSlow = "probe_slow";
  if (lossy) {
    auto fc = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
    fc->name = kSlow;
    fc->max_bytes_per_period = 300;  // one sample (~230 B on the wire) per period, not two
    fc->period_ms = 50;
    pq.flow_controllers().push_back(fc);
  }
  fdds::DomainParticipant* p = factory->create_participant(domain, pq);
  if (!p) return 2;
  fdds::TypeSupport type(new probe::ReadingPubSubType());
  type->auto_fill_type_information(no_cyclone);
  type.register_type(p);
  fdds::Topic* topic = p->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Publisher* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = reliability == "reliable" ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  wq.durability().kind = durability == "volatile" ? fdds::VOLATILE_DURABILITY_QOS : fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  wq.history().kind = keep_all && !lossy ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  wq.history().depth = lossy ? 1 : depth;
  wq.resource_limits().max_instances = 1;  // one sensor per publisher
  wq.resource_limits().max_samples = lossy ? 1 : depth;
  wq.resource_limits().max_samples_per_instance = lossy ? 1 : depth;
  wq.resource_limits().allocated_samples = lossy ? std::min(depth, 1000) : depth;
  wq.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(10, 0);  // keep-all: a write waits at most 10 s
  wq.data_sharing().off();
  wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
  if (lossy) {
    wq.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
    wq.publish_mode().flow_controller_name = kSlow;
  }
  fdds::DataWriter* writer = pub->create_datawriter(topic, wq);
  if (!topic || !pub || !writer) return 2;

  const auto wait_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  fdds::PublicationMatchedStatus st;
  while (!g_stop && std::chrono::steady_clock::now() < wait_end) {
    writer->get_publication_matched_status(st);
    if (st.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  probe::Reading r;
  r.sensor(sensor);
  const auto t0 = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(1.0 / rate);
  long i = 0, failed = 0;
  for (; !g_stop && (count == 0 || i < count); ++i) {
    if (!lossy || i % 5 == 0) {
      std::this_thread::sleep_until(t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * (lossy ? i / 5 : i)));
    }
    const auto u = static_cast<std::uint64_t>(i);
    r.index(u);
    r.stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count());
    r.value(static_cast<double>(i) / 3.0 + 0.1);
    r.gain(static_cast<float>(i) * 0.25f + 0.1f);
    r.vector({static_cast<double>(i), -static_cast<double>(i), 1e-300 * static_cast<double>(i)});
    auto& h = r.history();
    h.push_back(static_cast<std::int32_t>(i));
    if (h.size() > 8) h.erase(h.begin());
    r.ok(i % 2 == 0);
    r.label("reading " + std::to_string(i) + ", with a comma and \"quotes\"");
    if (!writer->write(&r)) ++failed;
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("published %ld\n", i - failed);
  std::fprintf(stderr, "probe_publisher: %ld samples in %.3f s (%.1f Hz)\n", i - failed, elapsed,
               elapsed > 0 ? static_cast<double>(i - failed) / elapsed : 0.0);
  std::fflush(stdout);
  const auto linger_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(linger_s);
  if (reliability == "reliable") writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(linger_s));
  while (!g_stop && std::chrono::steady_clock::now() < linger_end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  p->delete_contained_entities();
  factory->delete_participant(p);
  if (failed > 0) std::fprintf(stderr, "probe_publisher: %ld writes failed (keep-all: not acknowledged within 10 s)\n", failed);
  return failed > 0 ? 1 : 0;
}
