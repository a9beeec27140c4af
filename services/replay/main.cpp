// softloop-replay: plays a softloop-record file back (replay/replay.hpp).
//   softloop-replay FILE.db --domain N            lockstep: re-publishes the recorded TendonCommands as the
//       participant "replay" (start softloop-physics with --participants replay and the recorded run's model,
//       step, state rate and duration); compares every RobotState the new physics publishes with the recorded
//       one byte for byte; exit 0 only when all are identical.
//   softloop-replay FILE.db --domain N --topics A,B --rate F   real time: sends the recorded samples of those
//       topics again (bytes unchanged) with the recorded spacing divided by F, for a live consumer.
// The last stdout line is a JSON summary.
#include <chrono>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastrtps/types/DynamicPubSubType.h>
#include <spdlog/spdlog.h>

#include "app/logging.hpp"
#include "app/shutdown.hpp"
#include "cosim/participant.hpp"
#include "dds/cli.hpp"
#include "dds/qos.hpp"
#include "dds/robot_filter.hpp"
#include "introspect/raw_type.hpp"
#include "introspect/type_description.hpp"
#include "record/recorder.hpp"
#include "replay/replay.hpp"

using namespace softloop;
namespace fdds = eprosima::fastdds::dds;

namespace {

int lockstep(const record::Store& store, softloop::dds::ServiceOptions service, const std::string& name) {
  const auto commands = replay::recorded_commands(store, service.robot_id);
  replay::StateCheck check(store, service.robot_id);
  cosim::ParticipantOptions p;
  p.name = name;
  p.stage = 2;
  p.robot_id = service.robot_id;
  p.inputs = {cosim::DataTopic::robot_state};
  p.outputs = {cosim::DataTopic::tendon_command};
  p.timeout = std::chrono::milliseconds(static_cast<long>(service.timeout_s * 1000));
  service.domain.participant_name = "softloop-replay";
  cosim::LockstepParticipant participant(softloop::dds::make_transport(service.domain), p);
  spdlog::info("{}: {} commands and {} states of {} to replay on domain {}", store.path(), commands.size(),
               check.recorded(), service.robot_id, service.domain.domain_id);
  std::size_t next = 0;
  const auto result = participant.run(
      [&](const cosim::StepInputs& in, cosim::StepOutputs& out) {
        for (const auto& s : in.robot_states) check.check(s);
        // every command stamped <= t_k: the step its participant published it in
        while (next < commands.size() && commands[next].sim_time_ns <= in.t) {
          cosim::TendonCommand c;
          c.tension = commands[next].tension;
          out.publish(std::move(c));
          ++next;
        }
      },
      [] { return app::stop_requested(); });
  const bool reproduced = check.different() == 0 && check.missing_reference() == 0 && check.identical() == check.recorded();
  if (!check.first_difference().empty()) spdlog::error("{}", check.first_difference());
  std::printf("{\"mode\":\"lockstep\",\"commands_published\":%zu,\"commands_recorded\":%zu,\"states_recorded\":%zu,"
              "\"states_identical\":%llu,\"states_different\":%llu,\"states_not_recorded\":%llu,\"reproduced\":%s}\n",
              next, commands.size(), check.recorded(), static_cast<unsigned long long>(check.identical()),
              static_cast<unsigned long long>(check.different()), static_cast<unsigned long long>(check.missing_reference()),
              reproduced ? "true" : "false");
  std::fflush(stdout);
  if (result.outcome != cosim::RunOutcome::finished) return cosim::exit_code(result);
  return reproduced ? 0 : 1;
}

int real_time(const record::Store& store, int domain, const std::vector<std::string>& filters, double rate, double wait_s) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pq = factory->get_default_participant_qos();
  pq.name("softloop-replay");
  pq.transport().use_builtin_transports = false;
  pq.transport().user_transports.push_back(softloop::dds::udp_transport());
  fdds::DomainParticipant* p = factory->create_participant(domain, pq);
  if (!p) throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain));
  fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
  pub_qos.partition().push_back(softloop::dds::kEveryRobot);  // the recorded samples of every robot reach its readers
  fdds::Publisher* pub = p->create_publisher(pub_qos);
  std::map<std::int64_t, fdds::DataWriter*> writers;
  std::vector<std::int64_t> ids;
  for (const auto& t : store.topics()) {
    if (!record::topic_matches(filters, t.name)) continue;
    const auto type = introspect::from_json(t.type_description, store.path() + ": " + t.name);
    bool keyed = false;
    for (const auto& m : type.members()) keyed = keyed || m.key();
    const auto dynamic = introspect::build(type);
    // The TypeObject of the recorded type, into Fast DDS's registry under its name (registering a DynamicPubSubType
    // does that), so that the raw writer announces it and softloop-topic or a recorder can decode the replay.
    {
      fdds::TypeSupport dyn(new eprosima::fastrtps::types::DynamicPubSubType(dynamic));
      dyn.register_type(p);
      p->unregister_type(t.type_name);
    }
    fdds::TypeSupport ts(new introspect::RawType(t.type_name, keyed, 0, dynamic, true));
    if (ts.register_type(p) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register the type " + t.type_name);
    }
    fdds::Topic* topic = p->create_topic(t.name, t.type_name, fdds::TOPIC_QOS_DEFAULT);
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = 1000;
    wq.data_sharing().off();
    fdds::DataWriter* w = topic ? pub->create_datawriter(topic, wq) : nullptr;
    if (!w) throw std::runtime_error("cannot create a DataWriter for " + t.name);
    writers[t.id] = w;
    ids.push_back(t.id);
  }
  if (ids.empty()) throw std::runtime_error(store.path() + ": --topics names no recorded topic");
  // wait for a consumer (at most wait_s), so a live reader started first gets the start of the replay
  const auto wait_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  for (bool matched = false; !matched && std::chrono::steady_clock::now() < wait_end && !app::stop_requested();) {
    for (auto& [id, w] : writers) {
      fdds::PublicationMatchedStatus st;
      w->get_publication_matched_status(st);
      matched = matched || st.current_count > 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::int64_t first = -1, sent = 0;
  const auto t0 = std::chrono::steady_clock::now();
  introspect::RawSample sample;
  store.for_each(ids, [&](const record::MessageRow& m) {
    if (app::stop_requested()) return;
    if (first < 0) first = m.reception_timestamp;
    const auto due = t0 + std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(m.reception_timestamp - first) / rate));
    std::this_thread::sleep_until(due);
    sample.bytes = m.data;
    if (writers.at(m.topic_id)->write(&sample)) ++sent;
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (auto& [id, w] : writers) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  p->delete_contained_entities();
  factory->delete_participant(p);
  std::printf("{\"mode\":\"real_time\",\"rate\":%g,\"messages_sent\":%lld,\"seconds\":%.6f}\n", rate,
              static_cast<long long>(sent), wall);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"softloop-replay: replay a softloop-record file in lockstep (bit-for-bit) or in real time"};
  std::string log_level = "info", file, name = "replay";
  softloop::dds::ServiceOptions service;
  std::vector<std::string> topics;
  double rate = 1.0, wait_s = 5.0;
  app::add_log_level_option(cli, log_level);
  softloop::dds::add_service_options(cli, service);
  cli.add_option("file", file, "recording (softloop-record --out)")->required()->check(CLI::ExistingFile);
  cli.add_option("--name", name, "lockstep participant name (physics --participants lists it)")->capture_default_str();
  auto* t = cli.add_option("--topics", topics, "real time: replay these topics")->delimiter(',');
  cli.add_option("--rate", rate, "real time: speed factor (2 = twice as fast)")->check(CLI::PositiveNumber)->needs(t)->capture_default_str();
  cli.add_option("--wait", wait_s, "[s] real time: wait this long at most for a consumer")->needs(t)->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  try {
    app::init_logging("replay", log_level);
    app::install_stop_handlers();
    const record::Store store(file, record::Store::Mode::read);
    if (t->count() > 0) return real_time(store, service.domain.domain_id, topics, rate, wait_s);
    return lockstep(store, service, name);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
