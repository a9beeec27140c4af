// Faults in real time with the real processes on a private DDS domain (issue 14): every process of a real-time
// run killed with SIGKILL and restarted (the others notice within the liveliness lease, the physics' tensions
// during the gap follow the policy, the tracking error after the restart is back to the no-fault run's), the
// physics killed (the others end their run), signals served promptly at any pacing, bad pacing factors refused,
// and duplicate participants and physics refused naming both processes.
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "process.hpp"

namespace softloop::testing {
namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

const std::string kBin = SOFTLOOP_BIN_DIR;
const std::string kModel = std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/configs/octopus-1section.pbtxt";
// The liveliness lease of every softloop Status writer (common/dds/qos.hpp kLivelinessLease).
constexpr auto kLease = 1000ms;

double seconds(SteadyClock::duration d) { return std::chrono::duration<double>(d).count(); }

// Rows of a CSV of numbers with a header line.
std::vector<std::vector<double>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(std::move(row));
  }
  return rows;
}

// "... at t = 2.340000 s" after the first occurrence of `what` in `log`, or NaN.
double sim_time_after(const std::string& log, const std::string& what) {
  const auto at = log.find(what);
  if (at == std::string::npos) return std::nan("");
  std::smatch m;
  const std::string rest = log.substr(at);
  if (!std::regex_search(rest, m, std::regex("at t = ([0-9.]+) s"))) return std::nan("");
  return std::stod(m[1]);
}

class RealTimeFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    before_ = shm_entries();
    dir_ = scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    domain_ = std::to_string(private_domain());
    robot_ = "f" + std::to_string(getpid());
  }

  void TearDown() override {
    if (killed_) {
      remove_shm_leftovers(before_);  // a SIGKILLed process cannot clean up after itself
    } else {
      const auto left = shm_leftovers(before_);
      std::string names;
      for (const auto& e : left) names += e + " ";
      EXPECT_TRUE(left.empty()) << "left in /dev/shm: " << names;
    }
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }

  std::unique_ptr<Process> start(const std::string& exe, std::vector<std::string> extra, const std::string& tag) {
    std::vector<std::string> argv{kBin + "/" + exe, "--domain", domain_, "--robot-id", robot_, "--log-level", "debug"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(argv, dir_ + "/" + tag + ".log");
  }

  // Polls `p`'s log until it holds `what`; false after `timeout`.
  static bool await_log(const Process& p, const std::string& what, std::chrono::milliseconds timeout) {
    const auto end = SteadyClock::now() + timeout;
    while (SteadyClock::now() < end) {
      if (p.log().find(what) != std::string::npos) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  std::set<std::string> before_;
  std::string dir_, domain_, robot_;
  bool killed_ = false;
};

// ---- signals and pacing factors --------------------------------------------------------------------------------

TEST_F(RealTimeFaults, SignalsStopEveryServicePromptlyAtTheSlowestPacing) {
  // --real-time 0.001: a 10 ms macro step lasts 10 s of wall time
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig == SIGINT ? "SIGINT" : "SIGTERM");
    const std::string tag = sig == SIGINT ? "int" : "term";
    auto physics = start("softloop-physics", {"--model", kModel, "--participants", "sensing", "--real-time", "0.001",
                                              "--timeout", "30"}, tag + "-physics");
    auto sensing = start("softloop-sensing", {"--timeout", "30"}, tag + "-sensing");
    ASSERT_TRUE(await_log(*physics, "roster:", 20s)) << physics->log();
    std::this_thread::sleep_for(300ms);  // both inside a pacing wait now
    // the participant first: it waits for a Clock that comes every 10 s
    auto t0 = SteadyClock::now();
    sensing->signal(sig);
    EXPECT_EQ(sensing->wait(5s), 0) << sensing->log();
    const double sensing_s = seconds(SteadyClock::now() - t0);
    EXPECT_LT(sensing_s, 0.5) << sensing->log();
    // then the physics, inside its pacing sleep
    t0 = SteadyClock::now();
    physics->signal(sig);
    EXPECT_EQ(physics->wait(5s), 0) << physics->log();
    const double physics_s = seconds(SteadyClock::now() - t0);
    EXPECT_LT(physics_s, 0.5) << physics->log();
    std::printf("[ measured ] %s at --real-time 0.001: sensing stopped in %.3f s, physics in %.3f s\n",
                tag.c_str(), sensing_s, physics_s);
  }
}

TEST_F(RealTimeFaults, PacingFactorsThatAreNotFiniteOrTooSlowAreRefusedNamingFlagAndValue) {
  for (const std::string bad : {"nan", "inf", "-1", "1e-9", "0.0009", "fast"}) {
    SCOPED_TRACE(bad);
    auto p = start("softloop-physics", {"--model", kModel, "--real-time", bad}, "physics-" + bad);
    const int code = p->wait(10s);
    EXPECT_NE(code, 0);
    EXPECT_NE(code, -1);
    const std::string log = p->log();
    EXPECT_NE(log.find("--real-time = " + bad + ":"), std::string::npos) << log;
  }
}

// In real time a participant's clean stop ends nothing: cmd goes on with its schedule, the physics integrates on,
// both log it; a sensing started again delivers poses again (lockstep: the same SIGTERM ends the run for all).
TEST_F(RealTimeFaults, ASigtermOfSensingInRealTimeLeavesCmdAndPhysicsRunningUntilTheEnd) {
  std::ofstream(dir_ + "/inputs.csv") << "t,T0,T1,T2\n0,0.5,0,0\n2,0,0.5,0\n";
  const std::string record = dir_ + "/poses.csv";
  auto physics = start("softloop-physics", {"--model", kModel, "--participants", "sensing,cmd", "--real-time", "1",
                                            "--duration", "4", "--timeout", "20"}, "physics");
  auto sensing = start("softloop-sensing", {"--timeout", "20"}, "sensing-1");
  auto cmd = start("softloop-cmd", {"--inputs", dir_ + "/inputs.csv", "--record", record, "--timeout", "20"}, "cmd");
  ASSERT_TRUE(await_log(*physics, "roster:", 20s)) << physics->log();
  std::this_thread::sleep_for(1000ms);
  sensing->signal(SIGTERM);
  EXPECT_EQ(sensing->wait(5s), 0) << sensing->log();
  const std::string stopped = "sensing (pid " + std::to_string(sensing->pid()) + " on host";
  EXPECT_TRUE(await_log(*physics, stopped, 3s)) << physics->log();
  EXPECT_TRUE(await_log(*cmd, stopped, 3s)) << cmd->log();
  EXPECT_TRUE(cmd->running()) << cmd->log();
  auto again = start("softloop-sensing", {"--timeout", "20"}, "sensing-2");
  EXPECT_EQ(physics->wait(20s), 0) << physics->log();
  EXPECT_EQ(cmd->wait(10s), 0) << cmd->log();  // finished with the run, its record complete
  EXPECT_EQ(again->wait(10s), 0) << again->log();
  EXPECT_NE(physics->log().find("stopped: stopped at step"), std::string::npos) << physics->log();
  EXPECT_NE(physics->log().find("is back"), std::string::npos) << physics->log();
  // poses before the stop and from the second sensing after it
  std::ifstream in(record);
  std::string line;
  std::getline(in, line);
  double last_sample = 0;
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string received, seq, sample;
    std::getline(row, received, ',');
    std::getline(row, seq, ',');
    std::getline(row, sample, ',');
    last_sample = std::stod(sample) * 1e-9;
    ++rows;
  }
  EXPECT_GT(rows, 100);
  EXPECT_GT(last_sample, 3.0);
}

// ---- duplicates ---------------------------------------------------------------------------------------------------

TEST_F(RealTimeFaults, OfTwoSensingWithOneNameOneIsRefusedNamingBothAndTheRunIsExact) {
  std::ofstream(dir_ + "/inputs.csv") << "t,T0,T1,T2\n0,0,0,0\n0.2,1,0,0\n";
  const std::string record = dir_ + "/poses.csv";
  auto a = start("softloop-sensing", {"--timeout", "10"}, "sensing-a");
  auto b = start("softloop-sensing", {"--timeout", "10"}, "sensing-b");
  auto cmd = start("softloop-cmd", {"--inputs", dir_ + "/inputs.csv", "--record", record, "--timeout", "10"}, "cmd");
  auto physics = start("softloop-physics", {"--model", kModel, "--participants", "sensing,cmd", "--duration", "1",
                                            "--timeout", "10"}, "physics");
  const int ra = a->wait(20s), rb = b->wait(20s);
  EXPECT_EQ(physics->wait(20s), 0) << physics->log();
  EXPECT_EQ(cmd->wait(10s), 0) << cmd->log();
  // exactly one of them was refused, and its message names both processes
  ASSERT_TRUE((ra == 0 && rb == 1) || (ra == 1 && rb == 0)) << a->log() << "\n---\n" << b->log();
  const Process& refused = ra == 1 ? *a : *b;
  const Process& kept = ra == 1 ? *b : *a;
  const std::string log = refused.log();
  EXPECT_NE(log.find("another sensing for robot " + robot_ + " is already running (pid " + std::to_string(kept.pid())),
            std::string::npos) << log;
  EXPECT_NE(log.find("this one (pid " + std::to_string(refused.pid())), std::string::npos) << log;
  // one pose per 100 Hz instant of the 1 s run, each once
  std::ifstream in(record);
  std::string line;
  std::getline(in, line);
  std::set<std::string> seqs;
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::stringstream s(line);
    std::string received, seq;
    std::getline(s, received, ',');
    std::getline(s, seq, ',');
    seqs.insert(seq);
  }
  EXPECT_EQ(rows, 100);
  EXPECT_EQ(seqs.size(), 100u);
}

TEST_F(RealTimeFaults, ASecondPhysicsForTheSameRobotIsRefusedNamingBothAndTheFirstRunGoesOn) {
  auto first = start("softloop-physics", {"--model", kModel, "--participants", "sensing", "--duration", "3",
                                          "--real-time", "1", "--timeout", "10"}, "physics-a");
  auto sensing = start("softloop-sensing", {"--timeout", "10"}, "sensing");
  ASSERT_TRUE(await_log(*first, "roster:", 20s)) << first->log() << "\n--- sensing:\n" << sensing->log();
  auto second = start("softloop-physics", {"--model", kModel, "--participants", "sensing", "--duration", "3",
                                           "--timeout", "10"}, "physics-b");
  EXPECT_EQ(second->wait(15s), 1) << second->log();
  const std::string log = second->log();
  EXPECT_NE(log.find("another physics for robot " + robot_ + " is already running (pid " +
                     std::to_string(first->pid())),
            std::string::npos) << log;
  EXPECT_NE(log.find("this one (pid " + std::to_string(second->pid())), std::string::npos) << log;
  EXPECT_EQ(first->wait(20s), 0) << first->log();
  EXPECT_EQ(sensing->wait(10s), 0) << sensing->log();
  EXPECT_NE(first->log().find("a second physics (pid " + std::to_string(second->pid())), std::string::npos)
      << first->log();
}

// ---- kill -9 and restart, in real time ------------------------------------------------------------------------

// The learned models of the loop, made once per test in seconds: 20 s of offline babbling, a small inverse model.
struct Models {
  std::string babble, inverse;
};

Models make_models(const std::string& dir) {
  Models m{dir + "/babble.pb", dir + "/inverse.pb"};
  Process babble({kBin + "/softloop-learn", "babble", "--model", kModel, "--duration", "20", "--rate", "100", "--seed",
                  "1", "--out", m.babble}, dir + "/babble.log");
  EXPECT_EQ(babble.wait(120s), 0) << babble.log();
  Process train({kBin + "/softloop-learn", "train", "--data", m.babble, "--kind", "inverse", "--seed", "1", "--hidden",
                 "10", "--epochs", "20", "--out", m.inverse}, dir + "/train.log");
  EXPECT_EQ(train.wait(120s), 0) << train.log();
  return m;
}

// One real-time run of physics, sensing, controller and planner (100 Hz, D = 8 s); `victim` is killed at 1.5 s of
// wall time after the run began and restarted `restart_after` after the physics noticed it.
struct FaultRun {
  std::string physics_log;
  std::vector<std::vector<double>> states;    // physics --out: t, x, y, z, qw..qz, T0, T1, T2, q...
  std::vector<std::vector<double>> tracking;  // the (last) planner's: t, xd, yd, zd, x, y, z, T0, T1, T2
  double noticed_s = std::nan("");            // [s] wall time from the kill to the physics' log line
  double lost_t = std::nan(""), back_t = std::nan(""), relaxed_t = std::nan("");  // [s] sim time in the physics' log
  int physics_exit = -1;
};

constexpr double kDuration = 8.0;  // [s]

class KillAndRestart : public RealTimeFaults {
 protected:
  std::vector<std::string> physics_args(const std::string& tag, const std::string& policy) {
    return {"--model", kModel, "--participants", "sensing,controller,planner", "--real-time", "1", "--duration",
            std::to_string(kDuration), "--timeout", "20", "--on-command-loss", policy, "--relax-after", "0.3",
            "--out", dir_ + "/" + tag + "-states.csv", "--report", dir_ + "/" + tag + "-physics.json"};
  }
  std::vector<std::string> args_of(const std::string& who, const std::string& tag, int incarnation) {
    const std::string n = std::to_string(incarnation);
    if (who == "sensing") return {"--rate", "100", "--timeout", "20"};
    if (who == "controller") {
      return {"--robot-model", kModel, "--law", "paper", "--model", models_.inverse, "--rate", "100",
              "--max-target-step", "0.0005", "--timeout", "20"};
    }
    return {"--workspace", models_.babble, "--rate", "100", "--paths", "1", "--segment", "1", "--dwell", "0.3",
            "--max-step", "0.0005", "--min-segment", "0.01", "--snap", "true", "--seed", "3", "--timeout", "20",
            "--tracking-csv", dir_ + "/" + tag + "-tracking-" + n + ".csv"};
  }

  FaultRun run(const std::string& tag, const std::string& victim, const std::string& policy = "hold",
               std::chrono::milliseconds restart_after = 200ms) {
    std::map<std::string, std::unique_ptr<Process>> procs;
    std::map<std::string, int> incarnation;
    for (const std::string who : {"sensing", "controller", "planner"}) {
      incarnation[who] = 1;
      procs[who] = start("softloop-" + who, args_of(who, tag, 1), tag + "-" + who + "-1");
    }
    auto physics = start("softloop-physics", physics_args(tag, policy), tag + "-physics");
    FaultRun r;
    EXPECT_TRUE(await_log(*physics, "roster:", 20s)) << physics->log();
    if (!victim.empty()) {
      killed_ = true;
      std::this_thread::sleep_for(1500ms);
      procs[victim]->signal(SIGKILL);
      const auto killed = SteadyClock::now();
      EXPECT_EQ(procs[victim]->wait(5s), 128 + SIGKILL);
      if (await_log(*physics, victim + " (pid " + std::to_string(procs[victim]->pid()) + " on host", 5s)) {
        r.noticed_s = seconds(SteadyClock::now() - killed);
      }
      std::this_thread::sleep_for(restart_after);
      incarnation[victim] = 2;
      procs[victim] = start("softloop-" + victim, args_of(victim, tag, 2), tag + "-" + victim + "-2");
    }
    r.physics_exit = physics->wait(30s);
    for (auto& [who, p] : procs) {
      const int code = p->wait(10s);
      EXPECT_NE(code, -1) << who << " still running";
      EXPECT_EQ(code, 0) << who << ": " << p->log();
    }
    r.physics_log = physics->log();
    r.states = read_csv(dir_ + "/" + tag + "-states.csv");
    r.tracking = read_csv(dir_ + "/" + tag + "-tracking-" + std::to_string(incarnation["planner"]) + ".csv");
    if (!victim.empty()) {
      r.lost_t = sim_time_after(r.physics_log, "lost: its liveliness lease expired");
      r.back_t = sim_time_after(r.physics_log, "is back");
      r.relaxed_t = sim_time_after(r.physics_log, "tensions relaxed");
    }
    return r;
  }

  // [m] RMS of |x - x_d| over the tracking rows with t in [from, to]
  static double rms_error(const FaultRun& r, double from, double to) {
    double sum = 0;
    int n = 0;
    for (const auto& row : r.tracking) {
      if (row.size() < 7 || row[0] < from || row[0] > to) continue;
      const double dx = row[4] - row[1], dy = row[5] - row[2], dz = row[6] - row[3];
      sum += dx * dx + dy * dy + dz * dz;
      ++n;
    }
    return n ? std::sqrt(sum / n) : std::nan("");
  }

  // The physics' applied tensions of the states with t in (from, to)
  static std::vector<std::vector<double>> tensions(const FaultRun& r, double from, double to) {
    std::vector<std::vector<double>> out;
    for (const auto& row : r.states) {
      if (row[0] > from && row[0] < to) out.push_back({row[8], row[9], row[10]});
    }
    return out;
  }

  void expect_noticed(const FaultRun& r, const std::string& victim) {
    EXPECT_EQ(r.physics_exit, 0) << r.physics_log;
    // noticed within the lease (its last assertion came at most kLease before), plus the log poll and a loaded machine
    EXPECT_LT(r.noticed_s, seconds(kLease) + 0.5) << r.physics_log;
    EXPECT_FALSE(std::isnan(r.lost_t)) << r.physics_log;
    EXPECT_FALSE(std::isnan(r.back_t)) << r.physics_log;
    EXPECT_LT(r.lost_t, r.back_t);
    EXPECT_NE(r.physics_log.find(victim + " (pid"), std::string::npos);
    std::printf("[ measured ] %s killed: noticed by the physics after %.3f s (lease %.1f s), lost at t = %.2f s, back at "
                "t = %.2f s\n", victim.c_str(), r.noticed_s, seconds(kLease), r.lost_t, r.back_t);
  }

  void expect_held(const FaultRun& r) {
    const auto gap = tensions(r, r.lost_t, r.back_t);
    ASSERT_GT(gap.size(), 20u);
    for (const auto& T : gap) EXPECT_EQ(T, gap.front()) << "the tensions changed during the gap";
  }

  // after the restart the tracking error over the last 1.5 s is back to the no-fault run's
  void expect_recovered(const FaultRun& r, const std::string& victim) {
    EXPECT_LT(r.back_t, kDuration - 2.0) << "back too late to measure the recovery";
    const double e = rms_error(r, kDuration - 1.5, kDuration);
    const double bound = 1.5 * reference_error_ + 0.5e-3;
    EXPECT_LT(e, bound) << victim << ": no-fault " << reference_error_ << " m";
    std::printf("[ measured ] %s restarted: RMS tracking error over the last 1.5 s %.3f mm (no-fault %.3f mm, bound "
                "%.3f mm)\n", victim.c_str(), e * 1e3, reference_error_ * 1e3, bound * 1e3);
  }

  Models models_;
  double reference_error_ = 0;  // [m] the no-fault run's, max of the last 1.5 s and all of t >= 0.5 s
};

TEST_F(KillAndRestart, EveryProcessOfARealTimeRunKilledAndRestarted) {
  models_ = make_models(dir_);
  // the no-fault run: the bound of every fault run's tracking error
  const FaultRun ok = run("nofault", "");
  ASSERT_EQ(ok.physics_exit, 0) << ok.physics_log;
  reference_error_ = std::max(rms_error(ok, kDuration - 1.5, kDuration), rms_error(ok, 0.5, kDuration));
  ASSERT_FALSE(std::isnan(reference_error_));
  std::printf("[ measured ] no-fault run: RMS tracking error %.3f mm (t >= 0.5 s), %.3f mm (last 1.5 s)\n",
              rms_error(ok, 0.5, kDuration) * 1e3, rms_error(ok, kDuration - 1.5, kDuration) * 1e3);
  {
    SCOPED_TRACE("controller, relax");
    const FaultRun r = run("controller", "controller", "relax", 800ms);
    expect_noticed(r, "controller");
    // held from the loss until the relaxation 0.3 s later, then the minimum (0 N) until the restart
    ASSERT_FALSE(std::isnan(r.relaxed_t)) << r.physics_log;
    EXPECT_NEAR(r.relaxed_t - r.lost_t, 0.3, 0.1);
    const auto held = tensions(r, r.lost_t, r.relaxed_t - 0.02);
    for (const auto& T : held) EXPECT_EQ(T, held.front());
    const auto relaxed = tensions(r, r.relaxed_t + 0.02, r.back_t);
    ASSERT_GT(relaxed.size(), 20u);
    for (const auto& T : relaxed) EXPECT_EQ(T, (std::vector<double>{0, 0, 0}));
    expect_recovered(r, "controller");
  }
  {
    SCOPED_TRACE("sensing");
    const FaultRun r = run("sensing", "sensing");
    expect_noticed(r, "sensing");
    expect_held(r);  // the controller's own policy: measurements lost => hold
    expect_recovered(r, "sensing");
  }
  {
    SCOPED_TRACE("planner");
    const FaultRun r = run("planner", "planner");
    expect_noticed(r, "planner");
    expect_recovered(r, "planner");
  }
}

// The trainer's babbling in real time: killed, the physics holds its last command; restarted, babbling goes on.
TEST_F(KillAndRestart, TheBabblingTrainerKilledAndRestarted) {
  killed_ = true;
  const std::string states = dir_ + "/states.csv";
  auto physics = start("softloop-physics", {"--model", kModel, "--participants", "sensing,trainer", "--real-time", "1",
                                            "--duration", "5.5", "--timeout", "20", "--out", states}, "physics");
  auto sensing = start("softloop-sensing", {"--rate", "100", "--timeout", "20"}, "sensing");
  const auto trainer_args = [&](int n) {
    return std::vector<std::string>{"--robot-model", kModel, "--rate", "100", "--duration", "4.5", "--epochs", "2",
                                    "--hidden-forward", "4", "--hidden-inverse", "4", "--timeout", "20",
                                    "--out", dir_ + "/models-" + std::to_string(n)};
  };
  auto trainer = start("softloop-trainer", trainer_args(1), "trainer-1");
  ASSERT_TRUE(await_log(*physics, "roster:", 20s)) << physics->log();
  std::this_thread::sleep_for(1500ms);
  trainer->signal(SIGKILL);
  const auto killed = SteadyClock::now();
  EXPECT_EQ(trainer->wait(5s), 128 + SIGKILL);
  EXPECT_TRUE(await_log(*physics, "trainer (pid " + std::to_string(trainer->pid()) + " on host", 5s));
  const double noticed = seconds(SteadyClock::now() - killed);
  EXPECT_LT(noticed, seconds(kLease) + 0.5);
  std::this_thread::sleep_for(200ms);
  trainer = start("softloop-trainer", trainer_args(2), "trainer-2");
  EXPECT_EQ(physics->wait(30s), 0) << physics->log();
  EXPECT_EQ(sensing->wait(10s), 0) << sensing->log();
  EXPECT_NE(trainer->wait(60s), -1);
  FaultRun r;
  r.physics_log = physics->log();
  r.states = read_csv(states);
  r.lost_t = sim_time_after(r.physics_log, "lost: its liveliness lease expired");
  r.back_t = sim_time_after(r.physics_log, "is back");
  ASSERT_FALSE(std::isnan(r.lost_t)) << r.physics_log;
  ASSERT_FALSE(std::isnan(r.back_t)) << r.physics_log;
  std::printf("[ measured ] trainer killed: noticed after %.3f s, lost at t = %.2f s, back at t = %.2f s\n", noticed,
              r.lost_t, r.back_t);
  const auto gap = tensions(r, r.lost_t, r.back_t);
  ASSERT_GT(gap.size(), 20u);
  for (const auto& T : gap) EXPECT_EQ(T, gap.front());
  // babbling again after the restart: the tensions move
  const auto after = tensions(r, r.back_t + 0.2, 4.4);
  ASSERT_GT(after.size(), 10u);
  EXPECT_NE(after.front(), after.back());
}

// The physics killed: every participant ends its run within the lease, naming it; a physics started again is a
// new run and waits for participants of its own.
TEST_F(RealTimeFaults, KillingThePhysicsEndsTheRunForEveryParticipantWithinTheLease) {
  killed_ = true;
  std::ofstream(dir_ + "/inputs.csv") << "t,T0,T1,T2\n0,0.5,0,0\n";
  const std::vector<std::string> pa{"--model", kModel, "--participants", "sensing,cmd", "--real-time", "1",
                                    "--timeout", "20"};
  auto physics = start("softloop-physics", pa, "physics-1");
  auto sensing = start("softloop-sensing", {"--timeout", "20"}, "sensing");
  auto cmd = start("softloop-cmd", {"--inputs", dir_ + "/inputs.csv", "--timeout", "20"}, "cmd");
  ASSERT_TRUE(await_log(*physics, "roster:", 20s)) << physics->log();
  std::this_thread::sleep_for(1000ms);
  physics->signal(SIGKILL);
  const auto killed = SteadyClock::now();
  EXPECT_EQ(sensing->wait(10s), 1) << sensing->log();
  EXPECT_EQ(cmd->wait(10s), 1) << cmd->log();
  const double ended = seconds(SteadyClock::now() - killed);
  EXPECT_LT(ended, seconds(kLease) + 2.0);  // the lease, then a DDS teardown each on a loaded machine
  for (const Process* p : {sensing.get(), cmd.get()}) {
    const std::string log = p->log();
    EXPECT_NE(log.find("physics (pid " + std::to_string(physics->pid())), std::string::npos) << log;
    EXPECT_NE(log.find("lost: its liveliness lease expired"), std::string::npos) << log;
    EXPECT_NE(log.find("a restarted physics starts a new run"), std::string::npos) << log;
  }
  std::printf("[ measured ] physics killed: sensing and cmd ended after %.3f s (lease %.1f s)\n", ended,
              seconds(kLease));
  // a restarted physics does not pick up the old run: it waits for participants of its own and says so
  std::vector<std::string> again = pa;
  again.back() = "2";  // --timeout 2
  auto restarted = start("softloop-physics", again, "physics-2");
  EXPECT_EQ(restarted->wait(20s), 1) << restarted->log();
  EXPECT_NE(restarted->log().find("no Status from sensing, cmd within 2"), std::string::npos) << restarted->log();
}

}  // namespace
}  // namespace softloop::testing
