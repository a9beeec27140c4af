#include "orchestrate/commands.hpp"

#include <algorithm>

#include <gtest/gtest.h>

#include "orchestrate/scenario.hpp"
#include "temp_dir.hpp"

namespace softloop::orchestrate {
namespace {

std::string arg_after(const std::vector<std::string>& argv, const std::string& flag) {
  const auto it = std::find(argv.begin(), argv.end(), flag);
  return (it == argv.end() || it + 1 == argv.end()) ? "<absent>" : *(it + 1);
}

TEST(Commands, EveryProcessGetsItsOwnOptions) {
  test::TempDir dir("commands");
  dir.file("arm.pbtxt", "");
  const auto s = parse_scenario(R"(
    name: "t" robot_model: "arm.pbtxt" seed: 9 results_dir: "out"
    defaults { sensing { noise_sigma_m: 0.002 latency_s: 0.03 } planner { snap: true } }
    phases { name: "training" kind: TRAIN processes { trainer { babble_duration_s: 20 epochs: 5 rate_hz: 50 } } }
    phases { name: "delayed" kind: TRACK processes { controller { start_delay_s: 0.2 rate_hz: 50 latency_s: 0.01 }
             physics { launch { extra_args: ["--verbose"] } } } })",
                                "s", dir.path.string());
  const auto train = phase_commands(s, s.phases(0), {"/bin", "/r/training", 17, "", "", ""});
  ASSERT_EQ(train.size(), 4u);
  EXPECT_EQ(train[0].argv[0], "/bin/softloop-physics");
  // every phase is recorded by default, into its folder; physics and sensing report their counters
  EXPECT_EQ(train[3].name, "recorder");
  EXPECT_EQ(train[3].argv[0], "/bin/softloop-record");
  EXPECT_EQ(arg_after(train[3].argv, "--out"), "/r/training/recording.db");
  EXPECT_EQ(arg_after(train[3].argv, "--domain"), "17");
  EXPECT_EQ(arg_after(train[0].argv, "--report"), "/r/training/physics.report.json");
  EXPECT_EQ(arg_after(train[1].argv, "--report"), "/r/training/sensing.report.json");
  EXPECT_EQ(arg_after(train[0].argv, "--participants"), "sensing,trainer");
  EXPECT_EQ(arg_after(train[0].argv, "--duration"), "20");
  EXPECT_EQ(arg_after(train[0].argv, "--domain"), "17");
  EXPECT_EQ(arg_after(train[1].argv, "--noise-sigma"), "0.002");
  EXPECT_EQ(arg_after(train[1].argv, "--latency"), "0.03");
  EXPECT_EQ(arg_after(train[2].argv, "--epochs"), "5");
  EXPECT_EQ(arg_after(train[2].argv, "--out"), "/r/training/models");
  EXPECT_EQ(train[2].log_path, "/r/training/trainer.log");

  const auto track = phase_commands(s, s.phases(1), {"/bin", "/r/delayed", 17, "/m", "/m/data.pb", ""});
  ASSERT_EQ(track.size(), 5u);
  // on a domain nobody reserved each service watches for a duplicate of itself first (its default wait); on one
  // softloop-run reserved, it does not
  for (const auto& p : track) EXPECT_EQ(arg_after(p.argv, "--discovery-wait"), "<absent>") << p.name;
  const auto owned = phase_commands(s, s.phases(1), {"/bin", "/r/delayed", 17, "/m", "/m/data.pb", "", true});
  for (const auto& p : owned) {
    EXPECT_EQ(arg_after(p.argv, "--discovery-wait"), p.name == "recorder" ? "<absent>" : "0") << p.name;
  }
  EXPECT_EQ(arg_after(track[0].argv, "--participants"), "sensing,planner,controller");
  EXPECT_EQ(track[0].argv.back(), "--verbose");
  EXPECT_EQ(arg_after(track[2].argv, "--workspace"), "/m/data.pb");
  EXPECT_EQ(arg_after(track[2].argv, "--snap"), "true");
  EXPECT_EQ(arg_after(track[3].argv, "--model"), "/m/inverse.pb");
  EXPECT_EQ(arg_after(track[3].argv, "--law"), "paper");
  EXPECT_EQ(arg_after(track[3].argv, "--start-delay"), "0.2");
  EXPECT_EQ(arg_after(track[3].argv, "--rate"), "50");
  EXPECT_EQ(arg_after(track[3].argv, "--mode"), "closed");
  // the plant is robot_model unless the phase names another; the controller's tendons are always robot_model's
  EXPECT_EQ(arg_after(track[0].argv, "--model"), (dir.path / "arm.pbtxt").string());
  EXPECT_EQ(arg_after(track[3].argv, "--robot-model"), (dir.path / "arm.pbtxt").string());
  // the sensing seed is the same in every phase, the planner's too: same noise, same paths
  EXPECT_EQ(arg_after(train[1].argv, "--seed"), arg_after(track[1].argv, "--seed"));
  EXPECT_NE(arg_after(track[1].argv, "--seed"), arg_after(track[2].argv, "--seed"));
}

TEST(Commands, APayloadPhaseRunsThePlantFromItsModelFile) {
  const std::string configs = std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/configs/";
  const auto s = parse_scenario(R"(
    name: "t" robot_model: "octopus-1section.pbtxt" seed: 9 results_dir: "out"
    phases { name: "training" kind: TRAIN }
    phases { name: "payload" kind: TRACK processes { physics { model_file: "octopus-1section-payload.pbtxt" } } })",
                                "s", configs);
  const auto train = phase_commands(s, s.phases(0), {"/bin", "/r/training", 17, "", "", ""});
  EXPECT_EQ(arg_after(train[0].argv, "--model"), configs + "octopus-1section.pbtxt");
  const auto track = phase_commands(s, s.phases(1), {"/bin", "/r/payload", 17, "/m", "/m/data.pb", ""});
  EXPECT_EQ(arg_after(track[0].argv, "--model"), configs + "octopus-1section-payload.pbtxt");  // the plant
  EXPECT_EQ(arg_after(track[3].argv, "--robot-model"), configs + "octopus-1section.pbtxt");   // tendon ranges
}

TEST(Commands, ThePhysicsGetsItsCommandLossPolicyOnlyWhenTheScenarioSetsIt) {
  test::TempDir dir("commands");
  dir.file("arm.pbtxt", "");
  const auto s = parse_scenario(R"(
    name: "t" robot_model: "arm.pbtxt" seed: 9 results_dir: "out" time { mode: REAL_TIME }
    phases { name: "training" kind: TRAIN }
    phases { name: "relaxed" kind: TRACK processes { physics { on_command_loss: RELAX relax_after_s: 0.25 } } })",
                                "s", dir.path.string());
  const auto train = phase_commands(s, s.phases(0), {"/bin", "/r/training", 17, "", "", ""});
  EXPECT_EQ(arg_after(train[0].argv, "--on-command-loss"), "<absent>");
  const auto track = phase_commands(s, s.phases(1), {"/bin", "/r/relaxed", 17, "/m", "/m/data.pb", ""});
  EXPECT_EQ(arg_after(track[0].argv, "--on-command-loss"), "relax");
  EXPECT_EQ(arg_after(track[0].argv, "--relax-after"), "0.25");
}

TEST(Commands, EachLawGetsTheModelItRunsOnAndItsOptions) {
  test::TempDir dir("commands-laws");
  dir.file("arm.pbtxt", "");
  const auto s = parse_scenario(R"(
    name: "t" robot_model: "arm.pbtxt" seed: 9 results_dir: "out"
    phases { name: "training" kind: TRAIN }
    phases { name: "mpc" kind: TRACK processes { controller { law: "mpc" mpc_horizon: 12 } } }
    phases { name: "i2" kind: TRACK processes { controller { law: "inverse2" max_target_step_m: 0.001 } } }
    phases { name: "int" kind: TRACK processes { controller { law: "integral" integral_gain: 4 } } })",
                                "s", dir.path.string());
  const auto mpc = phase_commands(s, s.phases(1), {"/bin", "/r/mpc", 17, "/m", "/m/data.pb", ""});
  EXPECT_EQ(arg_after(mpc[3].argv, "--model"), "/m/forward2.pb");
  EXPECT_EQ(arg_after(mpc[3].argv, "--mpc-horizon"), "12");
  const auto i2 = phase_commands(s, s.phases(2), {"/bin", "/r/i2", 17, "/m", "/m/data.pb", ""});
  EXPECT_EQ(arg_after(i2[3].argv, "--model"), "/m/inverse2.pb");
  EXPECT_EQ(arg_after(i2[3].argv, "--max-target-step"), "0.001");
  const auto in = phase_commands(s, s.phases(3), {"/bin", "/r/int", 17, "/m", "/m/data.pb", ""});
  EXPECT_EQ(arg_after(in[3].argv, "--model"), "/m/inverse.pb");
  EXPECT_EQ(arg_after(in[3].argv, "--integral-gain"), "4");
  try {
    parse_scenario(R"(name: "t" robot_model: "arm.pbtxt" seed: 9 results_dir: "out"
      phases { name: "training" kind: TRAIN }
      phases { name: "x" kind: TRACK processes { controller { law: "pid" } } })", "s", dir.path.string());
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("phases[1].processes.controller"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'pid'"), std::string::npos) << e.what();
  }
}

TEST(Commands, CommandLineQuotesWhatTheShellWouldSplit) {
  EXPECT_EQ(command_line({"/a/b", "--x", "1.5", "it's", "a b", ""}), "/a/b --x 1.5 'it'\\''s' 'a b' ''");
}

}  // namespace
}  // namespace softloop::orchestrate

namespace softloop::orchestrate {
namespace {

TEST(Commands, RecordFalseStartsNoRecorder) {
  test::TempDir dir("commands-record");
  dir.file("arm.pbtxt", "");
  const auto s = parse_scenario(R"(name: "t" robot_model: "arm.pbtxt" seed: 9 results_dir: "out" record: false
                                   phases { name: "training" kind: TRAIN })",
                                "s", dir.path.string());
  EXPECT_FALSE(records(s));
  const auto train = phase_commands(s, s.phases(0), {"/bin", "/r/training", 17, "", "", ""});
  ASSERT_EQ(train.size(), 3u);
  for (const auto& p : train) EXPECT_NE(p.name, "recorder");
}

TEST(Commands, TheLoopRunsAtTheScenariosRealTimePriority) {
  // time.real_time_priority: physics, sensing, planner and controller get --rt-priority; the trainer (its training
  // would hold both cores) and the recorder keep the default policy
  test::TempDir dir("commands-priority");
  dir.file("arm.pbtxt", "");
  const auto s = parse_scenario(R"(name: "t" robot_model: "arm.pbtxt" seed: 9 results_dir: "out"
                                   time { mode: REAL_TIME real_time_priority: 10 }
                                   phases { name: "training" kind: TRAIN } phases { name: "track" kind: TRACK })",
                                "s", dir.path.string());
  for (const int k : {0, 1}) {
    for (const auto& p : phase_commands(s, s.phases(k), {"/bin", "/r/p", 17, "/m", "/m/data.pb", ""})) {
      const bool loop = p.name == "physics" || p.name == "sensing" || p.name == "planner" || p.name == "controller";
      EXPECT_EQ(arg_after(p.argv, "--rt-priority"), loop ? "10" : "<absent>") << p.name;
    }
  }
  const auto open = parse_scenario(R"(name: "t" robot_model: "arm.pbtxt" seed: 9 results_dir: "out"
                                      time { mode: REAL_TIME }
                                      phases { name: "training" kind: TRAIN } phases { name: "track" kind: TRACK })",
                                   "s", dir.path.string());
  for (const auto& p : phase_commands(open, open.phases(1), {"/bin", "/r/p", 17, "/m", "/m/data.pb", ""})) {
    EXPECT_EQ(arg_after(p.argv, "--rt-priority"), "<absent>") << p.name;
  }
}

}  // namespace
}  // namespace softloop::orchestrate
