// cosim_bench: what the lockstep protocol costs per macro step, against the transport it runs on, in one run.
//
//  1. Floor: ping-pong between this process and a child over the Transport as the lockstep uses it (the same
//     QoS; the reply sent by the child's stepping thread after waiting on its Inbox, as every lockstep hop is):
//     one-way latency = round trip / 2, p50 over --pings round trips.
//  2. Lockstep: the demo's tracking process set as separate processes (children of this one) over the same
//     transport: planner (RobotState, PoseMeasurement -> Setpoint, as the demo's planner reads both), sensing
//     (RobotState -> PoseMeasurement), controller (PoseMeasurement, Setpoint -> TendonCommand), with the physics (ClockMaster) here on a plant that costs nothing, for
//     --steps macro steps of 10 ms. Overhead per step = (wall - plant) / steps. Sensing and the controller
//     declare their output cadence, as softloop-sensing and softloop-controller do (cosim/lockstep.hpp, rule 5):
//     neither sends a StepAck. Then the same run with nothing declared (every participant acks every step, the
//     protocol without rule 5): undeclared_overhead_per_step_us.
//  3. Ratio = overhead per step / (hops per step x one-way latency), where hops per step is the length of the
//     longest chain of messages a macro step waits for (cosim::critical_path_hops).
//  4. Data only: the same process set and data flows (the state to sensing and the planner, the pose to the
//     controller and the planner, the setpoint and the command) with no protocol beyond the data: each process
//     waits on its Inbox for the step-k sample of what it needs and publishes its own, no Clock and no StepAck;
//     what any lockstep of this process set would cost if every Clock and StepAck were folded into the data.
//     Per step = wall / steps; its ratio to (hops x one-way latency) the same way. Then the same chain with the
//     lockstep's other messages added, each waited for as the lockstep waits for it: a Clock(k) from this
//     process to the three before the state (each waits for it), and then also a StepAck(k) from each of the
//     three after its output (the controller waits for the planner's and sensing's, this process for all three).
//     What the lockstep costs beyond the last of these is the participants' and the master's own work.
// Every reader filters on robot_id (a DDS content-filtered topic) as the services' --robot-id makes them do;
// --no-robot-filter measures both the floor and the lockstep without the filter.
// The last stdout line is JSON: one_way_latency_us, hops_per_step, overhead_per_step_us, overhead_ratio, ...
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <variant>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/shutdown.hpp"
#include "cosim/clock_master.hpp"
#include "cosim/lockstep.hpp"
#include "cosim/participant.hpp"
#include "dds/dds_transport.hpp"
#include "dds/ping.hpp"

using namespace softloop;
using std::chrono::steady_clock;

namespace {

struct Options {
  std::string role = "main";   // main | echo | planner | sensing | controller | data-planner | data-sensing | data-controller
  int domain = 0;              // 0: derived from the pid
  int pings = 2000;
  int steps = 2000;
  std::string profiles;
  bool robot_filter = true;    // readers filter on robot_id (DDS content filter), as the services' --robot-id does
  int chain = 0;               // part 4: 0 data only, 1 with Clocks, 2 with Clocks and StepAcks
  bool declare = true;         // part 2: sensing and the controller declare their output cadence (rule 5)
};

dds::DomainOptions domain_options(const Options& o, const std::string& name) {
  dds::DomainOptions d;
  d.domain_id = o.domain;
  d.profiles_file = o.profiles;
  d.participant_name = name;
  if (o.robot_filter) d.robot_filter = "arm0";
  return d;
}

std::unique_ptr<cosim::Transport> transport(const Options& o, const std::string& name) {
  return dds::make_transport(domain_options(o, name));
}

// A plant that costs nothing: 6 DoF, 3 tendons, at rest.
class NullPlant final : public cosim::Plant {
 public:
  cosim::TensionRange tension_range() const override { return {{0, 0, 0}, {3, 3, 3}}; }
  void set_tensions(std::span<const double> tension) override { tension_.assign(tension.begin(), tension.end()); }
  cosim::PlantStep advance_to(cosim::SimTime, double) override { return {}; }
  void read_state(cosim::RobotState& s) const override {
    s.q.assign(6, 0.0);
    s.q_dot.assign(6, 0.0);
    s.tension = tension_;
  }
  void reset(cosim::SimTime) override {}

 private:
  std::vector<double> tension_;
};

// Child: one lockstep participant of the demo's tracking phase.
int run_participant(const Options& o) {
  cosim::ParticipantOptions p;
  p.robot_id = "arm0";
  p.name = o.role;
  if (o.role == "planner") {
    p.stage = 0;
    p.inputs = {cosim::DataTopic::robot_state, cosim::DataTopic::pose_measurement};
    p.outputs = {cosim::DataTopic::setpoint};
  } else if (o.role == "sensing") {
    p.stage = 1;
    p.inputs = {cosim::DataTopic::robot_state};
    p.outputs = {cosim::DataTopic::pose_measurement};
  } else {
    p.stage = 2;
    p.inputs = {cosim::DataTopic::pose_measurement, cosim::DataTopic::setpoint};
    p.outputs = {cosim::DataTopic::tendon_command};
  }
  // one sample per 10 ms step each, as the demo's sensing and controller at 100 Hz
  const cosim::RateGrid every_step(100);
  if (o.declare && o.role == "sensing") p.cadence = cosim::output_cadence(cosim::CadenceKind::every_instant, every_step, 0);
  if (o.declare && o.role == "controller") {
    p.cadence = cosim::output_cadence(cosim::CadenceKind::newest_per_step, every_step, 0);
  }
  cosim::LockstepParticipant participant(transport(o, "cosim_bench-" + o.role), p);
  const auto r = participant.run(
      [&](const cosim::StepInputs& in, cosim::StepOutputs& out) {
        if (o.role == "planner") {
          out.publish(cosim::Setpoint{});
        } else if (o.role == "sensing") {
          for (const auto& s : in.robot_states) {
            cosim::PoseMeasurement m;
            m.seq = s.seq;
            m.sample_time_ns = s.sim_time_ns;
            m.delivery_time_ns = s.sim_time_ns;
            m.position = s.tip_position;
            out.publish(m);
          }
        } else {
          cosim::TendonCommand c;
          c.tension = {1.0, 0.5, 0.25};
          out.publish(std::move(c));
        }
      },
      [] { return app::stop_requested(); });
  return cosim::exit_code(r);
}

// Part 4: the newest seq received of each data topic, taking (and dropping) what arrived; -1: nothing yet.
// Call with inbox.mutex held.
struct NewestSeq {
  std::array<std::int64_t, cosim::kDataTopicCount> seq;
  NewestSeq() { seq.fill(-1); }
  std::int64_t of(cosim::Inbox& inbox, cosim::DataTopic x) {
    auto& q = inbox.data[static_cast<std::size_t>(x)];
    auto& newest = seq[static_cast<std::size_t>(x)];
    for (const cosim::Received& r : q) {
      std::visit([&](const auto& m) {
        if constexpr (requires { m.seq; }) newest = std::max(newest, static_cast<std::int64_t>(m.seq));
      }, r.message);
    }
    q.clear();
    return newest;
  }
};

// Part 4: `who` has acknowledged step k. Call with inbox.mutex held.
bool acked(const cosim::Inbox& inbox, const char* who, std::int64_t k) {
  const auto it = inbox.acks.find(who);
  return it != inbox.acks.end() && static_cast<std::int64_t>(it->second.step) >= k;
}

// Child of part 4: waits for sample k of what it needs, publishes its own sample k.
int run_data_only(const Options& o) {
  using cosim::DataTopic;
  using cosim::Topic;
  cosim::Inbox inbox("arm0");  // declared first: it outlives the transport, whose destructor closes it
  auto t = transport(o, "cosim_bench-" + o.role);
  std::vector<Topic> subs;
  std::vector<DataTopic> needs;
  Topic output;
  if (o.role == "data-planner") {
    subs = {Topic::robot_state, Topic::pose_measurement};
    needs = {DataTopic::robot_state};
    output = Topic::setpoint;
  } else if (o.role == "data-sensing") {
    subs = {Topic::robot_state};
    needs = {DataTopic::robot_state};
    output = Topic::pose_measurement;
  } else {
    subs = {Topic::pose_measurement, Topic::setpoint};
    needs = {DataTopic::pose_measurement, DataTopic::setpoint};
    output = Topic::tendon_command;
  }
  const std::string name = o.role.substr(5);  // "planner", "sensing", "controller"
  t->advertise(output);
  if (o.chain >= 1) subs.push_back(Topic::clock);
  if (o.chain >= 2) {
    t->advertise(Topic::step_ack);
    if (name == "controller") subs.push_back(Topic::step_ack);
  }
  inbox.attach(*t, subs);
  NewestSeq newest;
  for (std::int64_t k = 0; k < o.steps; ++k) {
    const auto ready = [&] {
      bool all = true;
      for (DataTopic x : needs) all = newest.of(inbox, x) >= k && all;
      if (o.chain >= 1) all = all && inbox.clock && static_cast<std::int64_t>(inbox.clock->step) >= k;
      if (o.chain >= 2 && name == "controller") all = all && acked(inbox, "planner", k) && acked(inbox, "sensing", k);
      return all;
    };
    if (cosim::wait_on(inbox, ready, steady_clock::now() + std::chrono::seconds(30), std::chrono::seconds(1), nullptr,
                       [] { return app::stop_requested(); }) != cosim::WaitEnd::ready)
      return 1;
    {
      std::lock_guard lock(inbox.mutex);
      for (auto& d : inbox.data) d.clear();  // what is not needed (the planner's poses)
    }
    if (output == Topic::setpoint) {
      cosim::Setpoint m;
      m.robot_id = "arm0";
      m.seq = static_cast<std::uint64_t>(k);
      t->publish(cosim::Message(m));
    } else if (output == Topic::pose_measurement) {
      cosim::PoseMeasurement m;
      m.robot_id = "arm0";
      m.seq = static_cast<std::uint64_t>(k);
      t->publish(cosim::Message(m));
    } else {
      cosim::TendonCommand m;
      m.robot_id = "arm0";
      m.seq = static_cast<std::uint64_t>(k);
      m.source = "controller";
      m.tension = {1.0, 0.5, 0.25};
      t->publish(cosim::Message(m));
    }
    if (o.chain >= 2) {
      cosim::StepAck a;
      a.robot_id = "arm0";
      a.participant = name;
      a.step = static_cast<std::uint64_t>(k);
      t->publish(cosim::Message(a));
    }
  }
  t->flush(std::chrono::milliseconds(500));
  t->close();
  return 0;
}

class Child {
 public:
  Child(const Options& o, const std::string& role) {
    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      const std::string d = std::to_string(o.domain), n = std::to_string(o.pings);
      const std::string steps = std::to_string(o.steps), chain = std::to_string(o.chain);
      std::vector<std::string> args{"/proc/self/exe", "--role", role, "--domain", d, "--pings", n, "--steps", steps,
                                    "--chain", chain};
      if (!o.profiles.empty()) args.insert(args.end(), {"--dds-profiles", o.profiles});
      if (!o.robot_filter) args.emplace_back("--no-robot-filter");
      if (!o.declare) args.emplace_back("--undeclared");
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
};

// Ping-pong with a child echo (dds/ping.hpp).
dds::PingResult measure_floor(const Options& o) {
  Child echo(o, "echo");
  const dds::PingResult r = dds::ping(domain_options(o, "cosim_bench-ping"), o.pings);
  echo.wait();
  return r;
}

struct Lockstep {
  std::uint64_t steps = 0;
  double wall_s = 0, plant_s = 0, wait_s = 0;
  int hops = 0;
};

Lockstep measure_lockstep(const Options& o) {
  cosim::MasterOptions m;
  m.robot_id = "arm0";
  m.participants = {"planner", "sensing", "controller"};
  m.step_ns = 10'000'000;
  m.duration_ns = static_cast<cosim::SimTime>(o.steps) * m.step_ns;
  m.state_rate_hz = 100.0;
  m.timeout = std::chrono::milliseconds(30'000);
  cosim::ClockMaster master(transport(o, "cosim_bench-physics"), m);
  std::vector<std::unique_ptr<Child>> children;
  for (const char* role : {"planner", "sensing", "controller"}) children.push_back(std::make_unique<Child>(o, role));
  NullPlant plant;
  const auto r = master.run(plant, [] { return app::stop_requested(); });
  if (r.outcome != cosim::RunOutcome::finished) throw std::runtime_error("lockstep run: " + r.message);
  for (auto& c : children) {
    if (const int code = c->wait(); code != 0) throw std::runtime_error("a participant exited with " + std::to_string(code));
  }
  Lockstep l;
  l.steps = master.counters().steps;
  l.wall_s = master.counters().loop_seconds;
  l.plant_s = master.counters().plant_seconds;
  l.wait_s = master.counters().wait_seconds;
  l.hops = cosim::critical_path_hops(master.roster());
  return l;
}

// Part 4: this process publishes RobotState k (after Clock k, with o.chain >= 1) and waits for TendonCommand k
// (and the three StepAcks k, with o.chain 2); the first step's messages are repeated every 100 ms until the chain
// answers (discovery). Returns the wall time per step [us] after 50 warm-up steps.
double measure_data_only(const Options& o) {
  cosim::Inbox inbox("arm0");  // declared first: it outlives the transport, whose destructor closes it
  auto t = transport(o, "cosim_bench-data-physics");
  t->advertise(cosim::Topic::robot_state);
  if (o.chain >= 1) t->advertise(cosim::Topic::clock);
  std::vector<cosim::Topic> subs{cosim::Topic::tendon_command};
  if (o.chain >= 2) subs.push_back(cosim::Topic::step_ack);
  inbox.attach(*t, subs);
  std::vector<std::unique_ptr<Child>> children;
  for (const char* role : {"data-planner", "data-sensing", "data-controller"}) children.push_back(std::make_unique<Child>(o, role));
  constexpr std::int64_t kWarmup = 50;
  steady_clock::time_point start;
  NewestSeq newest;
  for (std::int64_t k = 0; k < o.steps; ++k) {
    if (k == kWarmup) start = steady_clock::now();
    cosim::RobotState s;
    s.robot_id = "arm0";
    s.seq = static_cast<std::uint64_t>(k);
    s.q.assign(6, 0.0);
    s.q_dot.assign(6, 0.0);
    s.tension = {0.0, 0.0, 0.0};
    cosim::Clock c;
    c.robot_id = "arm0";
    c.step = static_cast<std::uint64_t>(k);
    const auto send = [&] {
      if (o.chain >= 1) t->publish(cosim::Message(c));
      t->publish(cosim::Message(s));
    };
    send();
    const auto answered = [&] {
      bool all = newest.of(inbox, cosim::DataTopic::tendon_command) >= k;
      if (o.chain >= 2) {
        for (const char* who : {"planner", "sensing", "controller"}) all = all && acked(inbox, who, k);
      }
      return all;
    };
    const auto end = cosim::wait_on(inbox, answered, steady_clock::now() + std::chrono::seconds(k == 0 ? 30 : 5),
                                    std::chrono::milliseconds(100), k == 0 ? std::function<void()>(send) : nullptr,
                                    [] { return app::stop_requested(); });
    if (end != cosim::WaitEnd::ready) throw std::runtime_error("data-only chain: no command " + std::to_string(k));
  }
  const double wall_us = std::chrono::duration<double, std::micro>(steady_clock::now() - start).count();
  for (auto& c : children) {
    if (const int code = c->wait(); code != 0) throw std::runtime_error("a data-only child exited with " + std::to_string(code));
  }
  t->close();
  return wall_us / static_cast<double>(o.steps - kWarmup);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"cosim_bench: lockstep overhead per macro step against the transport's one-way latency"};
  Options o;
  cli.add_option("--role", o.role, "internal: the role of a child process");
  cli.add_option("--chain", o.chain, "internal: a data-only child's messages (0 data, 1 with Clocks, 2 with StepAcks)")
      ->check(CLI::Range(0, 2));
  cli.add_option("--domain", o.domain, "DDS domain (default: from the pid, 1..232)")->check(CLI::Range(0, 232));
  cli.add_option("--pings", o.pings, "round trips measured for the floor")->check(CLI::Range(200, 1'000'000));
  cli.add_option("--steps", o.steps, "macro steps of the lockstep run")->check(CLI::Range(100, 10'000'000));
  cli.add_option("--dds-profiles", o.profiles, "Fast DDS XML profiles (e.g. to change the transport)");
  cli.add_flag("!--undeclared", o.declare, "internal: a lockstep child declares no output cadence");
  cli.add_flag("!--no-robot-filter", o.robot_filter,
               "readers take every robot's samples (default: a content filter on robot_id, as the services use)");
  CLI11_PARSE(cli, argc, argv);
  app::install_stop_handlers();
  spdlog::set_level(spdlog::level::warn);
  try {
    if (o.role == "echo") return dds::run_echo(domain_options(o, "cosim_bench-echo"), o.pings, [] { return app::stop_requested(); });
    if (o.role.rfind("data-", 0) == 0) return run_data_only(o);
    if (o.role != "main") return run_participant(o);
    if (o.domain == 0) o.domain = 1 + static_cast<int>(getpid() % 232);
    const dds::PingResult ping = measure_floor(o);
    const Lockstep l = measure_lockstep(o);
    Options undeclared = o;
    undeclared.declare = false;
    const Lockstep u = measure_lockstep(undeclared);
    double chain_us[3];
    for (int chain = 0; chain < 3; ++chain) {
      Options c = o;
      c.chain = chain;
      chain_us[chain] = measure_data_only(c);
    }
    const double data_only_us = chain_us[0];
    const double data_only_ratio = data_only_us / (l.hops * ping.one_way_p50_us);
    const double overhead_us = (l.wall_s - l.plant_s) / static_cast<double>(l.steps) * 1e6;
    const double ratio = overhead_us / (l.hops * ping.one_way_p50_us);
    const double undeclared_us = (u.wall_s - u.plant_s) / static_cast<double>(u.steps) * 1e6;
    const double undeclared_ratio = undeclared_us / (u.hops * ping.one_way_p50_us);
    std::printf("transport floor: one way p50 %.1f us, p99 %.1f us (%d round trips)\n", ping.one_way_p50_us, ping.one_way_p99_us, o.pings);
    std::printf("lockstep: %llu steps in %.3f s (plant %.3f s, waiting %.3f s), %d hops per step\n",
                static_cast<unsigned long long>(l.steps), l.wall_s, l.plant_s, l.wait_s, l.hops);
    std::printf("overhead %.1f us per step = %.2f x (hops x one-way latency); %.1f x real time without physics\n",
                overhead_us, ratio, 0.01 * static_cast<double>(l.steps) / l.wall_s);
    std::printf("without declared cadences (every participant acks): %.1f us per step = %.2f x\n", undeclared_us,
                undeclared_ratio);
    std::printf("data only (no Clock, no StepAck): %.1f us per step = %.2f x (hops x one-way latency); with the Clocks "
                "%.1f us, with the Clocks and StepAcks %.1f us\n",
                data_only_us, data_only_ratio, chain_us[1], chain_us[2]);
    std::printf(
        "{\"one_way_latency_us\": %.2f, \"one_way_latency_p99_us\": %.2f, \"hops_per_step\": %d, "
        "\"overhead_per_step_us\": %.2f, \"overhead_ratio\": %.3f, \"steps\": %llu, \"wall_s\": %.4f, "
        "\"plant_s\": %.4f, \"data_only_per_step_us\": %.2f, \"data_only_ratio\": %.3f, "
        "\"with_clocks_per_step_us\": %.2f, \"with_clocks_and_acks_per_step_us\": %.2f, "
        "\"undeclared_overhead_per_step_us\": %.2f, \"undeclared_overhead_ratio\": %.3f, \"robot_filter\": %s}\n",
        ping.one_way_p50_us, ping.one_way_p99_us, l.hops, overhead_us, ratio, static_cast<unsigned long long>(l.steps), l.wall_s,
        l.plant_s, data_only_us, data_only_ratio, chain_us[1], chain_us[2], undeclared_us, undeclared_ratio,
        o.robot_filter ? "true" : "false");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosim_bench: %s\n", e.what());
    return 1;
  }
}
