// traffic_bench: the DDS traffic of R robots at 100 Hz without their physics. Two processes (this one forks):
//  - the publisher: per robot one participant (softloop::dds transport with the robot's id, so in its partition,
//    as a service's; a service's writer holds one robot's instance, and Fast DDS's default resource limits allow a
//    writer 10 instances) that publishes, at every tick
//    of a 1/rate wall-clock grid, one PoseMeasurement and one TendonCommand (robot_id "robotK"), with the
//    deadline the services offer in real time (kDeadlineSlack periods = 20 ms at 100 Hz, cosim/pacer.hpp);
//  - the subscriber: per robot one participant with DomainOptions::robot_filter = "robotK" (the content-filtered
//    readers of the services), reading both streams and requesting the same deadline.
// After --warmup seconds (discovery and matching), the measured window is --duration seconds: n = duration x rate
// ticks with seq in [warm, warm + n). Counted per robot and stream: samples of the window received (expected n;
// reliable QoS, so a shortfall is a loss), samples of another robot (cross-talk: the filter failed), the
// offered and requested deadline misses within the window, the ticks begun more than one period late,
// the one-way latency (steady clock, the same on both processes of one host: received - stamped at publish;
// PoseMeasurement.sample_time_ns and TendonCommand.sim_time_ns carry the stamp), and each process's CPU time
// within the window (getrusage). 2R participants on one domain: participant ids above ~120 take ports of the next
// domain (7400 + 250 d + 10 + 2 id), so reserve two adjacent domains and give the first for R > 55.
// Discovery: simple (multicast) by default; with --discovery-server HOST:PORT (softloop-discovery, started beforehand
// with --domain the same) the option sets ROS_DISCOVERY_SERVER, as the compose bridge profile does, and Fast DDS makes
// every participant of both processes a client of that server (dds/discovery_server.hpp), announcing itself to the
// server instead of to every other participant. An inherited ROS_DISCOVERY_SERVER acts the same way; the JSON's
// "discovery" names the one used. Matching is measured too: from the fork, when both processes had created their
// participants (created_s) and when the last robot's stream delivered its first sample, any seq (all_matched_s).
// Last stdout line: JSON. --check: exit 1 unless every sample of the window
// arrived and none crossed over (the smoke test; deadlines are counted, not checked, on a shared machine).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "app/percentiles.hpp"
#include "cosim/pacer.hpp"
#include "dds/dds_transport.hpp"

using namespace softloop;
using Steady = std::chrono::steady_clock;

namespace {

struct Options {
  int domain = -1;
  int robots = 100;
  double rate_hz = 100.0;      // [Hz] per stream per robot
  double duration_s = 60.0;    // [s] measured window
  double warmup_s = 5.0;       // [s] before the window: discovery and matching
  double tail_s = 1.0;         // [s] published after the window, so that its last samples are not the last
  bool check = false;
  std::string discovery_server;  // HOST:PORT of a discovery server; empty: simple discovery (or the environment's)
  std::int64_t start_ns = 0;     // [ns] steady clock at the fork: the reference of the matching times
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Steady::now().time_since_epoch()).count();
}

// [s] user + system CPU time of this process
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string robot_name(int k) { return "robot" + std::to_string(k); }

// One byte over a pipe: the processes' handshake ('R' ready, 'S' window starts, 'E' window ended).
void send_byte(int fd, char c) {
  if (write(fd, &c, 1) != 1) std::perror("traffic_bench: write");
}
char read_byte(int fd) {
  char c = 0;
  return read(fd, &c, 1) == 1 ? c : '\0';
}

struct RobotCounts {
  std::mutex m;
  std::array<std::uint64_t, 2> received{};  // [-] window samples: pose, command
  std::uint64_t cross_talk = 0;             // [-] samples of another robot
  std::vector<double> latency_us;           // [us] one way, window samples
  std::array<std::int64_t, 2> first_ns{};   // [ns] steady clock of the stream's first sample (any seq); 0: none
};

// "" if `s` is HOST:PORT (one server: a host name or IPv4 address, a port in 1..65535), else why not.
std::string check_server(const std::string& s) {
  const auto colon = s.rfind(':');
  if (s.find(';') != std::string::npos) return "one server only (HOST:PORT), not a list";
  if (colon == std::string::npos || colon == 0) return "expected HOST:PORT, e.g. 127.0.0.1:11811";
  const std::string port = s.substr(colon + 1);
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(port) < 1 || std::stoi(port) > 65535) {
    return "the port \"" + port + "\" must be a number in 1..65535";
  }
  if (s.substr(0, colon).find_first_of(" []/") != std::string::npos) return "the host must be an IPv4 address or name";
  return "";
}

// The subscriber process: writes its JSON result line to `out`.
int subscriber(const Options& o, int in, int out) {
  const auto warm = static_cast<std::uint64_t>(std::llround(o.warmup_s * o.rate_hz));
  const auto n = static_cast<std::uint64_t>(std::llround(o.duration_s * o.rate_hz));
  const auto deadline = cosim::deadline_period(cosim::from_seconds(1.0 / o.rate_hz, "--rate"), 1.0);
  std::vector<RobotCounts> counts(static_cast<std::size_t>(o.robots));
  // robot streams that delivered a first sample: progress on stderr when all 2R have (minutes at large R)
  std::atomic<int> matched{0};
  const int streams = 2 * o.robots;
  const std::int64_t start_ns = o.start_ns;
  std::vector<std::unique_ptr<cosim::Transport>> transports;
  for (int k = 0; k < o.robots; ++k) {
    dds::DomainOptions d;
    d.domain_id = o.domain;
    d.participant_name = "traffic-bench-" + robot_name(k);
    d.robot_filter = robot_name(k);
    auto t = dds::make_transport(d);
    RobotCounts& c = counts[static_cast<std::size_t>(k)];
    const std::string id = robot_name(k);
    auto on_sample = [&c, &matched, streams, start_ns, id, warm, n](std::size_t stream, const std::string& robot,
                                                                   std::uint64_t seq, std::int64_t stamp_ns) {
      const double us = 1e-3 * static_cast<double>(now_ns() - stamp_ns);
      std::lock_guard<std::mutex> lock(c.m);
      if (robot != id) {
        ++c.cross_talk;
        return;
      }
      if (c.first_ns[stream] == 0) {
        c.first_ns[stream] = now_ns();
        if (++matched == streams) {
          std::fprintf(stderr, "traffic_bench: all %d robot streams delivered after %.1f s\n", streams,
                       1e-9 * static_cast<double>(c.first_ns[stream] - start_ns));
        }
      }
      if (seq < warm || seq >= warm + n) return;
      ++c.received[stream];
      c.latency_us.push_back(us);
    };
    t->subscribe(cosim::Topic::pose_measurement, [on_sample](cosim::Message&& m) {
      const auto& p = std::get<cosim::PoseMeasurement>(m);
      on_sample(0, p.robot_id, p.seq, p.sample_time_ns);
    });
    t->subscribe(cosim::Topic::tendon_command, [on_sample](cosim::Message&& m) {
      const auto& p = std::get<cosim::TendonCommand>(m);
      on_sample(1, p.robot_id, p.seq, p.sim_time_ns);
    });
    t->set_deadline(cosim::Topic::pose_measurement, deadline);
    t->set_deadline(cosim::Topic::tendon_command, deadline);
    transports.push_back(std::move(t));
  }
  auto misses = [&] {
    std::uint64_t s = 0;
    for (const auto& t : transports) s += t->deadline_misses();
    return s;
  };
  send_byte(out, 'R');
  if (read_byte(in) != 'S') return 1;
  const std::uint64_t misses0 = misses();
  const double cpu0 = cpu_seconds();
  if (read_byte(in) != 'E') return 1;
  const std::uint64_t misses1 = misses();
  const double cpu1 = cpu_seconds();
  // the window's last samples are in flight: up to 2 s for them (reliable: a retransmission may be among them)
  const auto give_up = Steady::now() + std::chrono::seconds(2);
  auto complete = [&] {
    for (auto& c : counts) {
      std::lock_guard<std::mutex> lock(c.m);
      if (c.received[0] < n || c.received[1] < n) return false;
    }
    return true;
  };
  while (!complete() && Steady::now() < give_up) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  for (auto& t : transports) t->close();
  std::array<std::uint64_t, 2> total{};
  std::uint64_t cross = 0, min_received = n, short_robots = 0, unmatched = 0;
  std::int64_t last_first_ns = 0;
  std::vector<double> latency;
  for (auto& c : counts) {
    for (const std::int64_t f : c.first_ns) {
      if (f == 0) ++unmatched;
      last_first_ns = std::max(last_first_ns, f);
    }
    total[0] += c.received[0];
    total[1] += c.received[1];
    cross += c.cross_talk;
    min_received = std::min({min_received, c.received[0], c.received[1]});
    if (c.received[0] < n || c.received[1] < n) ++short_robots;
    latency.insert(latency.end(), c.latency_us.begin(), c.latency_us.end());
  }
  const app::Percentiles p = app::percentiles(std::move(latency));
  // [s] from the fork to the last stream's first sample; -1 if a robot's stream delivered none
  const double matched_s = unmatched > 0 ? -1.0 : 1e-9 * static_cast<double>(last_first_ns - o.start_ns);
  // first character: 1 if every robot received all n of both streams and nothing crossed over, else 0
  char line[1024];
  std::snprintf(line, sizeof line,
                "%d{\"poses_received\": %llu, \"commands_received\": %llu, \"min_received_per_robot_stream\": %llu, "
                "\"robots_short\": %llu, \"cross_talk\": %llu, \"requested_deadline_missed\": %llu, "
                "\"latency_us\": {\"p50\": %.0f, \"p99\": %.0f, \"max\": %.0f}, \"subscriber_cpu_s\": %.2f, "
                "\"subscriber_cpu_total_s\": %.2f, \"robot_streams_unmatched\": %llu, \"all_matched_s\": %.2f}\n",
                short_robots == 0 && cross == 0 ? 1 : 0,
                static_cast<unsigned long long>(total[0]), static_cast<unsigned long long>(total[1]),
                static_cast<unsigned long long>(min_received), static_cast<unsigned long long>(short_robots),
                static_cast<unsigned long long>(cross), static_cast<unsigned long long>(misses1 - misses0), p.p50,
                p.p99, p.max, cpu1 - cpu0, cpu_seconds(), static_cast<unsigned long long>(unmatched), matched_s);
  const std::string s(line);
  if (write(out, s.data(), s.size()) != static_cast<ssize_t>(s.size())) std::perror("traffic_bench: write");
  return 0;
}

std::string read_all(int fd) {
  std::string s;
  char buf[512];
  for (ssize_t k; (k = read(fd, buf, sizeof buf)) > 0;) s.append(buf, static_cast<std::size_t>(k));
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"traffic_bench: PoseMeasurement and TendonCommand of R robots at 100 Hz, filtered readers per robot"};
  Options o;
  cli.add_option("--domain", o.domain, "DDS domain (reserve one: softloop-run --reserve-domain-for PID)")
      ->required()->check(CLI::Range(0, 232));
  cli.add_option("--robots", o.robots, "[-] robots R")->check(CLI::Range(1, 110))->capture_default_str();
  cli.add_option("--rate", o.rate_hz, "[Hz] samples per stream per robot")->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cli.add_option("--duration", o.duration_s, "[s] measured window")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--warmup", o.warmup_s, "[s] published before the window (discovery, matching)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--discovery-server", o.discovery_server,
                 "HOST:PORT of softloop-discovery (started beforehand on --domain): every participant is its client "
                 "(sets ROS_DISCOVERY_SERVER); default: simple multicast discovery")
      ->check(CLI::Validator([](const std::string& s) { return check_server(s); }, "HOST:PORT"));
  cli.add_flag("--check", o.check, "exit 1 unless every sample of the window arrived and none crossed over");
  CLI11_PARSE(cli, argc, argv);
  // read by Fast DDS at every participant's creation (it turns the SIMPLE participants into clients)
  if (!o.discovery_server.empty()) setenv("ROS_DISCOVERY_SERVER", o.discovery_server.c_str(), 1);
  const char* env_server = std::getenv("ROS_DISCOVERY_SERVER");
  const std::string server = env_server ? env_server : "";
  if (!server.empty()) {
    const std::string why = check_server(server);
    if (!why.empty()) {
      std::fprintf(stderr, "traffic_bench: ROS_DISCOVERY_SERVER = %s: %s\n", server.c_str(), why.c_str());
      return 2;
    }
  }
  const std::string discovery = server.empty() ? "simple" : "server " + server;
  std::fprintf(stderr, "traffic_bench: %d robots, discovery: %s\n", o.robots, discovery.c_str());
  o.start_ns = now_ns();
  // The participants of one process talk over UDP, as the robots' separate processes do: with Fast DDS 2.9's
  // intraprocess delivery, creating 20 robots' participants deadlocked here (EDP matching a reader against a
  // writer whose timer was sending it an intraprocess heartbeat, each holding the lock the other waited for).
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);

  // fork before any DDS entity exists (no threads yet)
  int to_sub[2], to_pub[2];
  if (pipe(to_sub) != 0 || pipe(to_pub) != 0) {
    std::perror("traffic_bench: pipe");
    return 2;
  }
  const pid_t child = fork();
  if (child < 0) {
    std::perror("traffic_bench: fork");
    return 2;
  }
  if (child == 0) {
    close(to_sub[1]);
    close(to_pub[0]);
    int rc = 2;
    try {
      rc = subscriber(o, to_sub[0], to_pub[1]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "traffic_bench (subscriber): %s\n", e.what());
    }
    std::fflush(nullptr);
    _exit(rc);
  }
  close(to_sub[0]);
  close(to_pub[1]);

  const auto warm = static_cast<std::uint64_t>(std::llround(o.warmup_s * o.rate_hz));
  const auto n = static_cast<std::uint64_t>(std::llround(o.duration_s * o.rate_hz));
  const auto tail = static_cast<std::uint64_t>(std::llround(o.tail_s * o.rate_hz));
  const auto period = std::chrono::nanoseconds(cosim::from_seconds(1.0 / o.rate_hz, "--rate"));
  std::vector<std::unique_ptr<cosim::Transport>> pubs;  // one participant per robot, as each service has its own
  auto offered = [&] {
    std::uint64_t m = 0;
    for (const auto& t : pubs) m += t->deadline_misses();
    return m;
  };
  std::uint64_t late_ticks = 0, late_window = 0, offered0 = 0, offered1 = 0;
  double cpu0 = 0, cpu1 = 0, wall_s = 0, created_s = 0;
  std::string sub_line;
  int rc = 0;
  try {
    const auto created0 = Steady::now();
    const auto deadline = cosim::deadline_period(period.count(), 1.0);
    for (int r = 0; r < o.robots; ++r) {
      dds::DomainOptions d;
      d.domain_id = o.domain;
      d.participant_name = "traffic-bench-publisher-" + robot_name(r);
      d.robot_filter = robot_name(r);
      auto t = dds::make_transport(d);
      t->advertise(cosim::Topic::pose_measurement);
      t->advertise(cosim::Topic::tendon_command);
      t->set_deadline(cosim::Topic::pose_measurement, deadline);
      t->set_deadline(cosim::Topic::tendon_command, deadline);
      pubs.push_back(std::move(t));
    }
    if (read_byte(to_pub[0]) != 'R') throw std::runtime_error("the subscriber process failed before it was ready");
    // progress on stderr: at R = 100 on a loaded machine creating the participants alone takes minutes
    created_s = std::chrono::duration<double>(Steady::now() - created0).count();
    std::fprintf(stderr, "traffic_bench: %d participants created in %.1f s\n", 2 * o.robots, created_s);
    // tick k at t0 + k period: every robot's pose and command, stamped with the steady clock
    const auto t0 = Steady::now();
    const auto w0 = t0 + warm * period;
    for (std::uint64_t k = 0; k < warm + n + tail; ++k) {
      const auto due = t0 + k * period;
      std::this_thread::sleep_until(due);
      if (Steady::now() - due > period) ++late_ticks;
      if (k == warm) {
        offered0 = offered();
        cpu0 = cpu_seconds();
        late_ticks = 0;
        send_byte(to_sub[1], 'S');
        std::fprintf(stderr, "traffic_bench: window of %g s starts (warm-up ended %.1f s late)\n", o.duration_s,
                     std::chrono::duration<double>(Steady::now() - w0).count());
      }
      if (k == warm + n) {
        offered1 = offered();
        cpu1 = cpu_seconds();
        late_window = late_ticks;
        wall_s = std::chrono::duration<double>(Steady::now() - w0).count();
        send_byte(to_sub[1], 'E');
        std::fprintf(stderr, "traffic_bench: window ended after %.1f s\n", wall_s);
      }
      for (int r = 0; r < o.robots; ++r) {
        cosim::PoseMeasurement p;
        p.robot_id = robot_name(r);
        p.seq = k;
        p.position = {0.1, 0.0, -0.2};
        p.sample_time_ns = now_ns();
        p.delivery_time_ns = p.sample_time_ns;
        const auto& t = pubs[static_cast<std::size_t>(r)];
        t->publish(p);
        cosim::TendonCommand c;
        c.robot_id = p.robot_id;
        c.seq = k;
        c.source = "traffic-bench";
        c.tension = {0.5, 1.0, 1.5};
        c.sim_time_ns = now_ns();
        t->publish(c);
      }
    }
    // closed at once after the last sample: deleting a DataWriter whose deadline has been firing for seconds
    // (while the subscriber finishes) hangs in Fast DDS 2.9 (ResourceEvent::unregister_timer); closing here
    // does not always avoid it (seen at R = 10 after a 60 s window; never in the 2 s smoke runs)
    for (auto& t : pubs) t->close();
    sub_line = read_all(to_pub[0]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "traffic_bench: %s\n", e.what());
    rc = 2;
  }
  close(to_sub[1]);
  for (auto& t : pubs) t->close();
  int status = 0;
  waitpid(child, &status, 0);
  if (rc == 0 && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
    std::fprintf(stderr, "traffic_bench: the subscriber process failed (status %d)\n", status);
    rc = 2;
  }
  while (!sub_line.empty() && sub_line.back() == '\n') sub_line.pop_back();
  if (rc != 0 || sub_line.size() < 3) return rc ? rc : 2;
  const bool complete = sub_line[0] == '1';
  // the subscriber's object, merged with the publisher's counts
  const unsigned long long expected = static_cast<unsigned long long>(n) * static_cast<unsigned long long>(o.robots);
  std::printf("{\"robots\": %d, \"rate_hz\": %g, \"duration_s\": %g, \"discovery\": \"%s\", "
              "\"expected_per_stream\": %llu, \"created_s\": %.2f, "
              "\"offered_deadline_missed\": %llu, \"late_ticks\": %llu, \"publisher_cpu_s\": %.2f, "
              "\"publisher_cpu_total_s\": %.2f, \"wall_s\": %.3f, %s\n",
              o.robots, o.rate_hz, o.duration_s, discovery.c_str(), expected, created_s,
              static_cast<unsigned long long>(offered1 - offered0), static_cast<unsigned long long>(late_window),
              cpu1 - cpu0, cpu_seconds(), wall_s, sub_line.c_str() + 2);
  if (o.check) {
    if (!complete) {
      std::fprintf(stderr, "traffic_bench: samples of the window missing or crossed over\n");
      return 1;
    }
  }
  return 0;
}
