// softloop-topic: what is on a DDS domain, from discovery alone (README "Introspection and recording").
//   list                every topic with its type name, writers and readers
//   info TOPIC          its writers and readers with their QoS, and its type's fields as discovered
//   echo TOPIC          every sample with field names (text, --json or --csv), decoded from the discovered type
//   hz / delay / bw     rate and period statistics (a best-effort volatile reader: live_only) / source ->
//                       reception latency / bandwidth
// The last stdout line is a JSON summary (introspect.TopicSummary of idl/introspect.proto).
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <CLI/CLI.hpp>
#include <google/protobuf/util/json_util.h>
#include <spdlog/spdlog.h>

#include "app/logging.hpp"
#include "app/shutdown.hpp"
#include "introspect/observer.hpp"
#include "introspect/sample_decoder.hpp"
#include "introspect/stats.hpp"
#include "introspect/type_description.hpp"
#include "record/gaps.hpp"

// From the generated <dds/softloopTypeObject.h>, which is not included: it says `using namespace
// eprosima::fastrtps::types`, whose operator== templates make Protobuf's headers ambiguous.
void registersoftloopTypes();

using namespace softloop;
using namespace softloop::introspect;
using SteadyClock = std::chrono::steady_clock;

namespace {

struct Options {
  int domain = 0;
  std::string robot_id;
  std::string security_dir;  // DDS Security identity folder; empty: unsecured
  double duration_s = 0.0;  // 0: verb default (list/info: 2 s of discovery; others: until --count or SIGINT)
  long count = 0;
  std::string topic;
  bool json = false, csv = false;
  std::size_t window = 0;
  double wait_s = 10.0;
  bool reliable = false;  // hz: read with the QoS that matches the writers instead of live_only
};

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string full_name(const std::string& topic, const std::vector<Endpoint>& endpoints) {
  for (const auto& e : endpoints) {
    if (e.topic == topic) return topic;
  }
  for (const auto& e : endpoints) {
    if (e.topic == "softloop/" + topic) return e.topic;
  }
  return topic;
}

const char* durability_name(Durability d) {
  switch (d) {
    case Durability::transient_local: return "TRANSIENT_LOCAL";
    case Durability::transient: return "TRANSIENT";
    case Durability::persistent: return "PERSISTENT";
    default: return "VOLATILE";
  }
}

void print_summary(const TopicSummary& s) {
  std::string out;
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  (void)google::protobuf::util::MessageToJsonString(s, &out, o);
  std::printf("%s\n", out.c_str());
  std::fflush(stdout);
}

bool stop_now() { return app::stop_requested(); }

void sleep_discovery(double seconds) {
  const auto end = SteadyClock::now() + std::chrono::duration<double>(seconds);
  while (SteadyClock::now() < end && !stop_now()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

int list(Observer& obs, const Options& o, TopicSummary& s) {
  sleep_discovery(o.duration_s > 0 ? o.duration_s : 2.0);
  std::map<std::string, std::pair<std::string, std::pair<int, int>>> topics;
  for (const auto& e : obs.endpoints()) {
    auto& t = topics[e.topic];
    t.first = e.type_name;
    (e.writer ? t.second.first : t.second.second)++;
    s.set_writers(s.writers() + (e.writer ? 1 : 0));
    s.set_readers(s.readers() + (e.writer ? 0 : 1));
  }
  for (const auto& [name, t] : topics) {
    std::printf("%-40s %-40s %d writers %d readers\n", name.c_str(), t.first.c_str(), t.second.first, t.second.second);
  }
  s.set_topics(static_cast<std::int64_t>(topics.size()));
  return 0;
}

int info(Observer& obs, const Options& o, TopicSummary& s) {
  const auto end = SteadyClock::now() + std::chrono::duration<double>(o.duration_s > 0 ? o.duration_s : 2.0);
  std::string topic;
  std::optional<TypeDescription> type;
  while (SteadyClock::now() < end && !stop_now()) {
    const auto eps = obs.endpoints();
    topic = full_name(o.topic, eps);
    for (const auto& e : eps) {
      if (e.topic == topic && !type) type = obs.type(e.type_name);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::vector<WriterQos> writers;
  for (const auto& e : obs.endpoints()) {
    if (e.topic != topic) continue;
    s.set_type_name(e.type_name);
    std::string parts;
    for (const auto& p : e.qos.partitions) parts += " partition=" + p;
    std::printf("%s %s %s %s %s%s%s\n", e.writer ? "writer" : "reader", e.guid.c_str(), e.qos.reliable ? "RELIABLE" : "BEST_EFFORT",
                durability_name(e.qos.durability), e.keyed ? "keyed" : "unkeyed", parts.c_str(),
                e.has_type_object ? " type_object" : "");
    if (e.writer) {
      writers.push_back(e.qos);
      s.set_writers(s.writers() + 1);
    } else {
      s.set_readers(s.readers() + 1);
    }
  }
  s.set_topic(topic);
  if (s.writers() + s.readers() == 0) {
    std::fprintf(stderr, "softloop-topic: no writer or reader of %s on domain %d\n", o.topic.c_str(), o.domain);
    return 1;
  }
  const ReaderChoice c = choose_reader_qos(writers);
  s.set_reader_qos(c.text());
  std::printf("reader QoS: %s\n", c.text().c_str());
  for (const auto& n : c.notes) std::printf("  %s\n", n.c_str());
  if (!type) {
    std::printf("type %s: no TypeObject announced; fields unknown\n", s.type_name().c_str());
    return 0;
  }
  std::printf("%s", to_idl(*type).c_str());
  return 0;
}

// echo, hz, delay, bw: subscribe, then process samples until --count, --duration or SIGINT.
int listen(Observer& obs, const std::string& verb, const Options& o, TopicSummary& s) {
  std::mutex m;
  std::vector<Received> queue, batch;
  // The subscription's callback uses m and queue: the observer is closed (no callback runs after that) before they
  // go out of scope, on every return. Left open, a sample arriving after the return locked a dead mutex in a Fast
  // DDS thread holding the reader's lock, and main's close() then waited on that lock forever.
  struct CloseOnReturn {
    Observer& obs;
    ~CloseOnReturn() { obs.close(); }
  } close_on_return{obs};
  std::optional<Subscription> sub;
  const auto wait_end = SteadyClock::now() + std::chrono::duration<double>(o.wait_s);
  std::string topic;
  while (!sub && !stop_now()) {
    topic = full_name(o.topic, obs.endpoints());
    sub = obs.subscribe(topic, [&](Received&& r) {
      std::lock_guard lock(m);
      queue.push_back(std::move(r));
    }, verb == "hz" && !o.reliable);
    if (sub) break;
    if (SteadyClock::now() > wait_end) {
      std::fprintf(stderr, "softloop-topic: no writer or reader of %s with a known type on domain %d within %g s\n", o.topic.c_str(),
                   o.domain, o.wait_s);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!sub) return 130;
  s.set_topic(topic);
  s.set_type_name(sub->type_name);
  s.set_reader_qos(sub->qos.text());
  for (const auto& n : sub->qos.notes) std::fprintf(stderr, "softloop-topic: %s\n", n.c_str());
  std::fprintf(stderr, "softloop-topic: %s (%s), reader %s\n", topic.c_str(), sub->type_name.c_str(), sub->qos.text().c_str());
  SampleDecoder decoder(sub->type);
  const bool need_decode = verb == "echo" || verb == "delay" || !o.robot_id.empty();

  std::vector<std::int64_t> source, reception;
  std::vector<std::uint64_t> bytes;
  std::vector<double> delay_us, sim_delay_s;
  record::GapDetector gaps;  // lost samples: gaps in each writer's sequence numbers
  bool csv_header = false;
  long n = 0;
  const auto t0 = SteadyClock::now();
  const double cpu0 = cpu_seconds();
  auto last_print = t0;
  auto report = [&](bool final) {
    auto tail = [&](const auto& v) {
      using V = std::decay_t<decltype(v)>;
      if (o.window == 0 || v.size() <= o.window) return v;
      return V(v.end() - static_cast<std::ptrdiff_t>(o.window), v.end());
    };
    if (verb == "hz") {
      const PeriodStats ps = period_stats(tail(source));
      const PeriodStats pr = period_stats(tail(reception));
      s.set_rate_hz(ps.rate_hz);
      s.set_period_mean_s(ps.mean_s);
      s.set_period_min_s(ps.min_s);
      s.set_period_max_s(ps.max_s);
      s.set_period_std_s(ps.std_s);
      s.set_reception_rate_hz(pr.rate_hz);
      s.set_reception_period_std_s(pr.std_s);
      if (!final) {
        std::fprintf(stderr, "rate %.3f Hz (reception %.3f Hz)  period mean %.6f s min %.6f max %.6f std %.6f  n=%zu\n",
                     ps.rate_hz, pr.rate_hz, ps.mean_s, ps.min_s, ps.max_s, ps.std_s, ps.periods);
      }
    } else if (verb == "delay") {
      const Percentiles p = percentiles(tail(delay_us));
      s.set_delay_p50_us(p.p50);
      s.set_delay_p90_us(p.p90);
      s.set_delay_p99_us(p.p99);
      s.set_delay_max_us(p.max);
      const Percentiles sp = percentiles(tail(sim_delay_s));
      s.set_sim_delay_p50_s(sp.p50);
      s.set_sim_delay_max_s(sp.max);
      if (!final) std::fprintf(stderr, "delay p50 %.1f us p90 %.1f p99 %.1f max %.1f  n=%zu\n", p.p50, p.p90, p.p99, p.max, p.count);
    } else if (verb == "bw") {
      // over the writers' source timestamps: the stream's own spacing, not the bursts of a reader catching up
      const Bandwidth b = bandwidth(tail(bytes), tail(source));
      s.set_bytes_per_second(b.bytes_per_second);
      s.set_bytes_per_message(b.bytes_per_message);
      s.set_bytes(static_cast<std::int64_t>(b.bytes));
      if (!final) std::fprintf(stderr, "%.1f B/s, %.1f B per message, n=%zu\n", b.bytes_per_second, b.bytes_per_message, bytes.size());
    }
  };

  bool done = false;
  while (!done && !stop_now()) {
    {
      std::lock_guard lock(m);
      batch.swap(queue);
    }
    for (auto& r : batch) {
      // every sample received counts, before the robot filter: sequence numbers are per writer, not per robot
      (void)gaps.observe(*r.writer_guid, r.sequence);
      std::optional<DecodedSample> d;
      if (need_decode) {
        try {
          d = decoder.decode(r.bytes);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "softloop-topic: undecodable sample from %s: %s\n", r.writer_guid->c_str(), e.what());
          continue;
        }
        if (!o.robot_id.empty()) {
          const auto it = std::find_if(d->fields.begin(), d->fields.end(), [](const Field& f) { return f.name == "robot_id"; });
          if (it == d->fields.end() || it->text != o.robot_id) continue;
        }
      }
      ++n;
      source.push_back(r.source_ns);
      reception.push_back(r.reception_ns);
      bytes.push_back(r.bytes.size());
      delay_us.push_back(static_cast<double>(r.reception_ns - r.source_ns) * 1e-3);
      if (verb == "delay" && d) {
        std::optional<std::int64_t> sample_t, delivery_t;
        for (const auto& f : d->fields) {
          if (f.name == "sample_time_ns") sample_t = std::stoll(f.text);
          if (f.name == "delivery_time_ns") delivery_t = std::stoll(f.text);
        }
        if (sample_t && delivery_t) sim_delay_s.push_back(static_cast<double>(*delivery_t - *sample_t) * 1e-9);
      }
      if (verb == "echo") {
        if (o.json) {
          std::printf("%s\n", d->json.c_str());
        } else if (o.csv) {
          if (!csv_header) {
            std::string h;
            for (const auto& f : d->fields) h += (h.empty() ? "" : ",") + csv_cell(f.name);
            std::printf("%s\n", h.c_str());
            csv_header = true;
          }
          std::string row;
          for (std::size_t i = 0; i < d->fields.size(); ++i) row += (i ? "," : "") + csv_cell(d->fields[i].text);
          std::printf("%s\n", row.c_str());
        } else {
          std::printf("--- %s writer %s seq %lld\n", topic.c_str(), r.writer_guid->c_str(), static_cast<long long>(r.sequence));
          for (const auto& f : d->fields) std::printf("%s: %s\n", f.name.c_str(), f.text.c_str());
        }
      }
      if (o.count > 0 && n >= o.count) {
        done = true;
        break;
      }
    }
    batch.clear();
    if (verb == "echo") std::fflush(stdout);
    const auto now = SteadyClock::now();
    if (o.duration_s > 0 && std::chrono::duration<double>(now - t0).count() >= o.duration_s) done = true;
    if (verb != "echo" && now - last_print >= std::chrono::seconds(1)) {
      last_print = now;
      report(false);
    }
    if (!done) std::this_thread::sleep_for(std::chrono::milliseconds(verb == "echo" ? 2 : 20));
  }
  const double wall = std::chrono::duration<double>(SteadyClock::now() - t0).count();
  s.set_seconds(wall);
  s.set_cpu_fraction(wall > 0 ? (cpu_seconds() - cpu0) / wall : 0.0);
  s.set_samples(n);
  s.set_lost_samples(static_cast<std::int64_t>(gaps.lost()));
  s.set_matched(obs.matched_writers() > 0 || n > 0);
  s.set_incompatible_qos(static_cast<std::int64_t>(obs.incompatible_qos()));
  report(true);
  if (gaps.lost() > 0) {
    std::fprintf(stderr, "softloop-topic: %llu samples of %s lost (gaps in the writers' sequence numbers)%s\n",
                 static_cast<unsigned long long>(gaps.lost()), topic.c_str(),
                 sub->qos.reliable ? "" : ": the periods span them; --reliable reads every sample");
  }
  if (obs.incompatible_qos() > 0) {
    std::fprintf(stderr, "softloop-topic: %llu writers of %s have a QoS this reader cannot match (%s)\n",
                 static_cast<unsigned long long>(obs.incompatible_qos()), topic.c_str(), sub->qos.text().c_str());
  }
  if (!s.matched()) {  // subscribed from the topic's readers, but no writer ever matched
    std::fprintf(stderr, "softloop-topic: no writer of %s matched on domain %d in %.3g s\n", topic.c_str(), o.domain, wall);
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"softloop-topic: list, inspect, echo and measure the topics of a DDS domain, from discovery alone"};
  cli.require_subcommand(1);
  std::string log_level = "warn";
  Options o;
  app::add_log_level_option(cli, log_level);
  auto common = [&](CLI::App* c, bool needs_topic) {
    c->add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
    c->add_option("--robot-id", o.robot_id, "only samples whose robot_id is this");
    c->add_option("--security", o.security_dir, "DDS Security identity folder (deploy/security/make-security.sh), e.g. SEC/topic")
        ->check(CLI::ExistingDirectory);
    c->add_option("--duration", o.duration_s, "[s] listen this long (list/info: discovery time, default 2 s)")
        ->check(CLI::NonNegativeNumber);
    c->add_option("--count", o.count, "stop after this many samples")->check(CLI::NonNegativeNumber);
    c->add_option("--wait", o.wait_s, "[s] how long to wait for a writer of the topic")->check(CLI::PositiveNumber)->capture_default_str();
    if (needs_topic) c->add_option("topic", o.topic, "topic name, e.g. softloop/PoseMeasurement (or PoseMeasurement)")->required();
  };
  std::map<std::string, CLI::App*> verbs;
  for (const auto& [name, help] : std::vector<std::pair<std::string, std::string>>{
           {"list", "every topic with its type name, writers and readers"},
           {"info", "a topic's endpoints with their QoS, and its type's fields"},
           {"echo", "print every sample with field names"},
           {"hz", "rate: mean, min, max and standard deviation of the period"},
           {"delay", "source timestamp -> reception latency p50/p90/p99/max [us]"},
           {"bw", "bytes per second and per message"}}) {
    verbs[name] = cli.add_subcommand(name, help);
    common(verbs[name], name != "list");
  }
  auto* json = verbs["echo"]->add_flag("--json", o.json, "one JSON object per sample");
  verbs["echo"]->add_flag("--csv", o.csv, "CSV, a header line then one row per sample")->excludes(json);
  verbs["hz"]->add_flag("--reliable", o.reliable,
                        "read with the writers' QoS (every sample, repaired) instead of BEST_EFFORT VOLATILE");
  for (const char* v : {"hz", "delay", "bw"}) {
    verbs[v]->add_option("--window", o.window, "statistics over the last N samples (0: all)")->capture_default_str();
  }
  CLI11_PARSE(cli, argc, argv);

  std::string verb;
  for (const auto& [name, c] : verbs) {
    if (c->parsed()) verb = name;
  }
  try {
    app::init_logging("topic", log_level);
    app::install_stop_handlers();
    // The nested types of softloop's own messages (enums, RosterEntry): a writer announces only the TypeObject of
    // its topic's type, and Fast DDS 2.9 resolves the members' types from this process's registry.
    registersoftloopTypes();
    Observer obs(o.domain, "softloop-topic", o.security_dir);
    TopicSummary s;
    s.set_verb(verb);
    int rc = 0;
    if (verb == "list") rc = list(obs, o, s);
    else if (verb == "info") rc = info(obs, o, s);
    else rc = listen(obs, verb, o, s);
    obs.close();
    print_summary(s);
    return app::stop_requested() && rc == 0 ? 0 : rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "softloop-topic: %s\n", e.what());
    return 2;
  }
}
