// physics + sensing + the CSV command publisher as real processes on a private DDS domain (issue 4):
// poses match the offline simulation, latency and counts are exact, seeded runs repeat, a dead process
// stops the others with a clear message, and nothing is left in /dev/shm.
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "process.hpp"
#include "rod/config.hpp"
#include "sim/simulator.hpp"

namespace softloop::testing {
namespace {

using namespace std::chrono_literals;

const std::string kBin = SOFTLOOP_BIN_DIR;
const std::string kModel = std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/configs/octopus-1section.pbtxt";

// Tension steps on the 10 ms macro grid, within the 0-3 N range.
const char* kInputs =
    "t,T0,T1,T2\n"
    "0,0,0,0\n"
    "0.1,1.5,0,0\n"
    "0.35,0,0.8,0.2\n"
    "0.6,0.5,0.5,2.0\n";

struct Pose {
  long long received, seq, sample, delivery;
  double x, y, z;
};

std::vector<Pose> read_poses(const std::string& path) {
  std::ifstream in(path);
  std::vector<Pose> poses;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    Pose p{};
    char c;
    std::istringstream s(line);
    s >> p.received >> c >> p.seq >> c >> p.sample >> c >> p.delivery >> c >> p.x >> c >> p.y >> c >> p.z;
    poses.push_back(p);
  }
  return poses;
}

struct RunOptions {
  std::vector<std::string> physics, sensing, cmd;  // extra flags
  double duration = 1.0;                           // [s]
  std::chrono::milliseconds wait = 40s;
};

RunOptions with_sensing(std::vector<std::string> flags, double duration = 1.0) {
  RunOptions o;
  o.sensing = std::move(flags);
  o.duration = duration;
  return o;
}

struct RunResult {
  int physics = -1, sensing = -1, cmd = -1;
  std::string physics_log, sensing_log, cmd_log;
  std::vector<Pose> poses;
  std::string record;  // the record file's bytes
};

class CosimProcesses : public ::testing::Test {
 protected:
  void SetUp() override {
    before_ = shm_entries();
    dir_ = scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::ofstream(dir_ + "/inputs.csv") << kInputs;
    domain_ = std::to_string(private_domain());
    robot_ = "t" + std::to_string(getpid());
  }

  std::vector<std::string> common(const std::string& exe) const {
    return {kBin + "/" + exe, "--domain", domain_, "--robot-id", robot_, "--log-level", "debug"};
  }

  std::unique_ptr<Process> start(const std::string& exe, std::vector<std::string> extra, const std::string& tag) {
    auto argv = common(exe);
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(argv, dir_ + "/" + tag + ".log");
  }

  RunResult run(const RunOptions& o, const std::string& tag = "run") {
    std::vector<std::string> pa{"--model", kModel, "--participants", "sensing,cmd", "--duration",
                                std::to_string(o.duration), "--timeout", "5"};
    pa.insert(pa.end(), o.physics.begin(), o.physics.end());
    std::vector<std::string> sa{"--timeout", "5"};
    sa.insert(sa.end(), o.sensing.begin(), o.sensing.end());
    const std::string record = dir_ + "/" + tag + "-poses.csv";
    std::vector<std::string> ca{"--inputs", dir_ + "/inputs.csv", "--record", record, "--timeout", "5"};
    ca.insert(ca.end(), o.cmd.begin(), o.cmd.end());
    // start order: the others before the physics, to show it does not matter
    auto cmd = start("softloop-cmd", ca, tag + "-cmd");
    auto sensing = start("softloop-sensing", sa, tag + "-sensing");
    auto physics = start("softloop-physics", pa, tag + "-physics");
    RunResult r;
    r.physics = physics->wait(o.wait);
    r.sensing = sensing->wait(5s);
    r.cmd = cmd->wait(5s);
    r.physics_log = physics->log();
    r.sensing_log = sensing->log();
    r.cmd_log = cmd->log();
    r.poses = read_poses(record);
    r.record = read_file(record);
    return r;
  }

  void expect_clean_exit(const RunResult& r) {
    EXPECT_EQ(r.physics, 0) << r.physics_log;
    EXPECT_EQ(r.sensing, 0) << r.sensing_log;
    EXPECT_EQ(r.cmd, 0) << r.cmd_log;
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
    if (!HasFailure()) std::filesystem::remove_all(dir_);  // kept for a look when the test failed
  }

  std::set<std::string> before_;
  std::string dir_, domain_, robot_;
  bool killed_ = false;
};

// The reference: sim::Simulator driven exactly as softloop-sim drives it (advance to each output time
// k dt_out, then hold the tensions of the row in force there), sampled every 10 ms.
std::map<long long, std::array<double, 3>> reference_tip(double duration) {
  const auto model = rod::load_model(kModel);
  sim::Simulator s(model, {});
  struct Row { double t; Eigen::Vector3d T; };
  const std::vector<Row> rows{{0, {0, 0, 0}}, {0.1, {1.5, 0, 0}}, {0.35, {0, 0.8, 0.2}}, {0.6, {0.5, 0.5, 2.0}}};
  const auto at = [&](double t) {
    Eigen::VectorXd T = rows[0].T;
    for (const auto& r : rows) if (r.t <= t + 1e-12) T = r.T;
    return T;
  };
  std::map<long long, std::array<double, 3>> tip;
  const double dt_out = 0.01;
  s.set_tensions(at(0.0));
  const auto p0 = s.tip_pose().position;
  tip[0] = {p0.x(), p0.y(), p0.z()};
  const long n = std::lround(std::floor(duration / dt_out + 1e-9));
  for (long k = 1; k <= n; ++k) {
    const double t_out = k * dt_out;
    EXPECT_TRUE(s.advance(t_out - s.time()).ok());
    s.set_tensions(at(t_out));
    const auto p = s.tip_pose().position;
    tip[k * 10'000'000LL] = {p.x(), p.y(), p.z()};
  }
  return tip;
}

TEST_F(CosimProcesses, PosesMatchTheOfflineSimulationWithoutNoiseOrLatency) {
  const RunResult r = run({});
  expect_clean_exit(r);
  ASSERT_EQ(r.poses.size(), 100u) << "duration 1 s x 100 Hz";  // pose count = duration x sensing rate
  const auto ref = reference_tip(1.0);
  double worst = 0;
  for (std::size_t n = 0; n < r.poses.size(); ++n) {
    const Pose& p = r.poses[n];
    ASSERT_EQ(p.sample, static_cast<long long>(n) * 10'000'000);
    EXPECT_EQ(p.delivery, p.sample);
    EXPECT_EQ(p.received, p.sample);  // the pose of t_k reaches a stage-2 participant within step k
    const auto& q = ref.at(p.sample);
    worst = std::max({worst, std::abs(p.x - q[0]), std::abs(p.y - q[1]), std::abs(p.z - q[2])});
  }
  std::printf("largest difference to the offline simulation: %.3g m over %zu poses\n", worst, r.poses.size());
  EXPECT_EQ(worst, 0.0) << "largest difference to the offline simulation [m]: not bit-identical";
  // the arm really moved: the comparison is not of two constants
  EXPECT_GT(std::abs(r.poses.back().x - r.poses.front().x) + std::abs(r.poses.back().z - r.poses.front().z), 1e-3);
}

// The same inputs through the offline tool itself: softloop-sim --inputs … --dt-out 0.01 (its CSV has 9
// significant digits, ~1e-10 m here).
TEST_F(CosimProcesses, PosesMatchSoftloopSimOnTheSameInputs) {
  const RunResult r = run({});
  expect_clean_exit(r);
  ASSERT_EQ(r.poses.size(), 100u);
  Process sim({SOFTLOOP_SIM_CLI, "--model", kModel, "--inputs", dir_ + "/inputs.csv", "--duration", "1", "--dt-out",
               "0.01", "--out", dir_ + "/sim.csv"},
              dir_ + "/sim.log");
  ASSERT_EQ(sim.wait(60s), 0) << sim.log();
  std::ifstream in(dir_ + "/sim.csv");
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line.rfind("t,x,y,z,", 0), 0u) << line;
  std::map<long long, std::array<double, 3>> rows;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    double t, x, y, z;
    char c;
    cells >> t >> c >> x >> c >> y >> c >> z;
    rows[std::llround(t * 1e9)] = {x, y, z};
  }
  double worst = 0;
  for (const Pose& p : r.poses) {
    ASSERT_TRUE(rows.contains(p.sample)) << "no softloop-sim row at t = " << p.sample << " ns";
    const auto& q = rows.at(p.sample);
    worst = std::max({worst, std::abs(p.x - q[0]), std::abs(p.y - q[1]), std::abs(p.z - q[2])});
  }
  std::printf("largest difference to softloop-sim: %.3g m over %zu poses\n", worst, r.poses.size());
  EXPECT_LE(worst, 1.5e-10);  // the README: 4.9e-11 m, the rounding of the CSV's 9 digits (5e-11 at 0.1 m)
}

// --initial straight (issue 13) on both: the physics service and softloop-sim start from xi = xi* at rest and
// then agree on every pose; the first pose differs from the default start's (the sagged rest state).
TEST_F(CosimProcesses, InitialStraightMatchesSoftloopSim) {
  RunOptions o;
  o.physics = {"--initial", "straight"};
  const RunResult r = run(o);
  expect_clean_exit(r);
  ASSERT_EQ(r.poses.size(), 100u);
  Process sim({SOFTLOOP_SIM_CLI, "--model", kModel, "--inputs", dir_ + "/inputs.csv", "--duration", "1", "--dt-out",
               "0.01", "--initial", "straight", "--out", dir_ + "/sim.csv"},
              dir_ + "/sim.log");
  ASSERT_EQ(sim.wait(60s), 0) << sim.log();
  std::ifstream in(dir_ + "/sim.csv");
  std::string line;
  std::getline(in, line);
  std::map<long long, std::array<double, 3>> rows;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    double t, x, y, z;
    char c;
    cells >> t >> c >> x >> c >> y >> c >> z;
    rows[std::llround(t * 1e9)] = {x, y, z};
  }
  EXPECT_NEAR(rows.at(0)[0], 0.098, 1e-12);  // softloop-sim's first row: the straight tip
  EXPECT_NEAR(rows.at(0)[2], 0.0, 1e-12);
  double worst = 0;
  for (const Pose& p : r.poses) {
    ASSERT_TRUE(rows.contains(p.sample)) << "no softloop-sim row at t = " << p.sample << " ns";
    const auto& q = rows.at(p.sample);
    worst = std::max({worst, std::abs(p.x - q[0]), std::abs(p.y - q[1]), std::abs(p.z - q[2])});
  }
  EXPECT_LE(worst, 1.5e-10);
}

TEST_F(CosimProcesses, LatencyDelaysEveryPoseExactly) {
  const RunResult r = run(with_sensing({"--latency", "0.03"}));
  expect_clean_exit(r);
  ASSERT_EQ(r.poses.size(), 97u);  // samples at 0.97, 0.98, 0.99 s would arrive after the end (1 s)
  for (const Pose& p : r.poses) {
    EXPECT_EQ(p.delivery - p.sample, 30'000'000);
    EXPECT_EQ(p.received, p.delivery);  // received at exactly sample + L in simulation time
  }
}

TEST_F(CosimProcesses, PoseCountIsDurationTimesRateForRatesThatDoNotDivide) {
  // sensing at 30 Hz (33.3 ms) against a 100 Hz physics and a 10 ms macro step
  const RunResult r = run(with_sensing({"--rate", "30"}, 2.0));
  expect_clean_exit(r);
  ASSERT_EQ(r.poses.size(), 60u);
  for (std::size_t n = 0; n < r.poses.size(); ++n) {
    EXPECT_EQ(r.poses[n].sample, static_cast<long long>(n) * 1'000'000'000LL / 30);
  }
}

TEST_F(CosimProcesses, TwoRunsWithTheSameSeedAreIdentical) {
  const RunOptions o =
      with_sensing({"--noise-sigma", "0.001", "--drop", "0.2", "--latency", "0.02", "--jitter", "0.015", "--seed", "7"});
  const RunResult a = run(o, "a");
  const RunResult b = run(o, "b");
  expect_clean_exit(a);
  expect_clean_exit(b);
  ASSERT_GT(a.poses.size(), 50u);
  EXPECT_LT(a.poses.size(), 95u);  // some dropped
  EXPECT_EQ(a.record, b.record);   // byte for byte
  RunOptions other = o;
  other.sensing.back() = "8";
  const RunResult c = run(other, "c");
  expect_clean_exit(c);
  EXPECT_NE(a.record, c.record);
}

TEST_F(CosimProcesses, KillingSensingStopsTheOthersWithAClearMessage) {
  killed_ = true;
  const std::string record = dir_ + "/poses.csv";
  auto physics = start("softloop-physics", {"--model", kModel, "--participants", "sensing,cmd", "--duration", "100000",
                                            "--timeout", "3"}, "physics");
  auto sensing = start("softloop-sensing", {"--timeout", "3"}, "sensing");
  auto cmd = start("softloop-cmd", {"--inputs", dir_ + "/inputs.csv", "--record", record, "--timeout", "3"}, "cmd");
  // wait until the run is going
  for (int i = 0; i < 200 && physics->log().find("roster:") == std::string::npos; ++i) std::this_thread::sleep_for(50ms);
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(physics->running()) << physics->log();
  sensing->signal(SIGKILL);
  const auto t0 = std::chrono::steady_clock::now();
  const int rp = physics->wait(10s);
  const int rc = cmd->wait(10s);
  const auto took = std::chrono::steady_clock::now() - t0;
  EXPECT_NE(rp, 0);
  EXPECT_NE(rp, -1) << "physics still running";
  EXPECT_NE(rc, 0);
  EXPECT_NE(rc, -1) << "cmd still running";
  // noticed by the liveliness lease (1 s), before the 3 s timeout; the rest is two DDS teardowns, which take
  // seconds on a loaded 2-core machine
  EXPECT_LT(took, 6s) << "the lease is 1 s";
  // the physics names the dead process; cmd (stage 2, waiting for sensing) names it too, or relays the physics
  const std::string who = "sensing (pid " + std::to_string(sensing->pid()) + " on host";
  EXPECT_NE(physics->log().find("stopping because " + who), std::string::npos) << physics->log();
  EXPECT_NE(physics->log().find("lost: its liveliness lease expired"), std::string::npos) << physics->log();
  const std::string cmd_log = cmd->log();
  EXPECT_TRUE(cmd_log.find(who) != std::string::npos || cmd_log.find("physics failed") != std::string::npos)
      << cmd_log;
}

TEST_F(CosimProcesses, KillingPhysicsStopsTheOthersWithAClearMessage) {
  killed_ = true;
  auto physics = start("softloop-physics", {"--model", kModel, "--participants", "sensing,cmd", "--duration", "100000",
                                            "--timeout", "3"}, "physics");
  auto sensing = start("softloop-sensing", {"--timeout", "2"}, "sensing");
  auto cmd = start("softloop-cmd", {"--inputs", dir_ + "/inputs.csv", "--timeout", "2"}, "cmd");
  for (int i = 0; i < 200 && physics->log().find("roster:") == std::string::npos; ++i) std::this_thread::sleep_for(50ms);
  std::this_thread::sleep_for(500ms);
  physics->signal(SIGKILL);
  const int rs = sensing->wait(10s);
  const int rc = cmd->wait(10s);
  EXPECT_NE(rs, 0);
  EXPECT_NE(rs, -1);
  EXPECT_NE(rc, 0);
  EXPECT_NE(rc, -1);
  // noticed by the liveliness lease (1 s), before their 2 s timeout
  const std::string who = "physics (pid " + std::to_string(physics->pid()) + " on host";
  EXPECT_NE(sensing->log().find(who), std::string::npos) << sensing->log();
  EXPECT_NE(sensing->log().find("lost: its liveliness lease expired"), std::string::npos) << sensing->log();
  EXPECT_NE(cmd->log().find(who), std::string::npos) << cmd->log();
}

TEST_F(CosimProcesses, SigtermShutsDownCleanlyAndTellsTheOthers) {
  auto physics = start("softloop-physics", {"--model", kModel, "--participants", "sensing,cmd", "--duration", "100000",
                                            "--timeout", "5"}, "physics");
  auto sensing = start("softloop-sensing", {"--timeout", "5"}, "sensing");
  auto cmd = start("softloop-cmd", {"--inputs", dir_ + "/inputs.csv", "--timeout", "5"}, "cmd");
  for (int i = 0; i < 200 && physics->log().find("roster:") == std::string::npos; ++i) std::this_thread::sleep_for(50ms);
  std::this_thread::sleep_for(300ms);
  physics->signal(SIGTERM);
  EXPECT_EQ(physics->wait(10s), 0) << physics->log();  // a clean stop
  const int rs = sensing->wait(4s);                      // well before their 5 s timeout: told by Status
  const int rc = cmd->wait(4s);
  EXPECT_EQ(rs, 1) << sensing->log();
  EXPECT_EQ(rc, 1) << cmd->log();
  EXPECT_NE(sensing->log().find("physics stopped"), std::string::npos) << sensing->log();
}

TEST_F(CosimProcesses, BadCommandLineIsAClearError) {
  auto p = start("softloop-physics", {"--model", "/nonexistent.pbtxt"}, "physics");
  EXPECT_NE(p->wait(10s), 0);
  EXPECT_NE(p->log().find("/nonexistent.pbtxt"), std::string::npos) << p->log();
  std::ofstream(dir_ + "/bad.csv") << "t,T0\n0,abc\n";
  auto c = start("softloop-cmd", {"--inputs", dir_ + "/bad.csv"}, "cmd");
  EXPECT_EQ(c->wait(10s), 2);
  EXPECT_NE(c->log().find("bad.csv:2: T0 = \"abc\" is not a finite number"), std::string::npos) << c->log();
}

TEST_F(CosimProcesses, RealTimeModeHoldsItsRates) {
  // 2 s at real-time factor 1. Tolerance: the stepping takes 2.0 s, -1 % / +30 % (pacing never runs early; a
  // loaded 2-core machine may run late), and at least 85 % of the 100 poses reach the recorder before the end
  // (every sample is taken in simulation time; in real time the last ones may still be in flight)
  const auto t0 = std::chrono::steady_clock::now();
  RunOptions o = with_sensing({"--rate", "50"}, 2.0);
  o.physics = {"--real-time", "1"};
  const RunResult r = run(o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expect_clean_exit(r);
  EXPECT_GE(r.poses.size(), 85u);
  EXPECT_LE(r.poses.size(), 100u);
  EXPECT_GE(wall, 2.0);
  const auto at = r.physics_log.find("stepping ");
  ASSERT_NE(at, std::string::npos) << r.physics_log;
  const double stepping = std::stod(r.physics_log.substr(at + 9));
  EXPECT_GE(stepping, 1.98) << r.physics_log;
  EXPECT_LE(stepping, 2.6) << r.physics_log;
}

}  // namespace
}  // namespace softloop::testing
