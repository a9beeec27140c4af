#include "orchestrate/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "learn/dataset.hpp"
#include "learn/model_file.hpp"
#include "learn/training.hpp"
#include "orchestrate/run.hpp"
#include "temp_dir.hpp"

namespace softloop::orchestrate {
namespace {

using test::TempDir;

struct ScenarioTest : ::testing::Test {
  TempDir dir{"scenario"};
  void SetUp() override { dir.file("arm.pbtxt", "# a model\n"); }
  scenario::Scenario parse(const std::string& body) { return parse_scenario(body, "s.pbtxt", dir.path.string()); }
  std::string error_of(const std::string& body) {
    try {
      parse(body);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  }
};

constexpr const char* kTwoPhases = R"(
  name: "t" robot_model: "arm.pbtxt" seed: 3 results_dir: "out"
  defaults { sensing { noise_sigma_m: 0.001 } controller { rate_hz: 50 } trainer { rate_hz: 50 } }
  phases { name: "training" kind: TRAIN }
  phases { name: "open_loop" kind: TRACK processes { controller { mode: OPEN latency_s: 0.02 } } }
)";

TEST_F(ScenarioTest, PhaseOverridesDefaultsWhichOverrideBuiltins) {
  const auto s = parse(kTwoPhases);
  EXPECT_EQ(s.robot_model(), (dir.path / "arm.pbtxt").string());  // relative to the scenario's folder
  const auto p = effective_processes(s, s.phases(1));
  EXPECT_EQ(p.controller().mode(), scenario::OPEN);          // phase
  EXPECT_DOUBLE_EQ(p.controller().latency_s(), 0.02);        // phase
  EXPECT_DOUBLE_EQ(p.controller().rate_hz(), 50);            // scenario default
  EXPECT_DOUBLE_EQ(p.sensing().noise_sigma_m(), 0.001);      // scenario default
  EXPECT_DOUBLE_EQ(p.sensing().rate_hz(), 100);              // builtin
  EXPECT_DOUBLE_EQ(p.controller().measurement_timeout_s(), 0.05);
  const auto q = effective_processes(s, s.phases(0));
  EXPECT_EQ(q.controller().mode(), scenario::CLOSED);        // the override is the phase's alone
  EXPECT_EQ(effective_time(s).mode(), scenario::LOCKSTEP);
}

TEST_F(ScenarioTest, PhaseDurationIsKnownBeforeTheRun) {
  auto s = parse(kTwoPhases);
  EXPECT_DOUBLE_EQ(phase_duration_s(s, s.phases(0)), 70.0);
  // 3 paths x (1 s dwell + 3 x (2 s + 1 s)) + one setpoint + 0.5 s tail
  EXPECT_NEAR(phase_duration_s(s, s.phases(1)), 30.0 + 0.01 + 0.5, 1e-12);
  EXPECT_EQ(phase_process_names(s.phases(1)), (std::vector<std::string>{"physics", "sensing", "planner", "controller"}));
}

TEST_F(ScenarioTest, ErrorsNameTheFileFieldAndValue) {
  EXPECT_EQ(error_of(R"(robot_model: "arm.pbtxt" results_dir: "o" phases { name: "a" kind: TRAIN
                        processes { sensing { rate_hz: -5 } } })"),
            "s.pbtxt: phases[0].processes.sensing.rate_hz = -5: must be a positive number");
  EXPECT_NE(error_of(R"(robot_model: "arm.pbtxt" results_dir: "o" phases { name: "a" kind: TRAIN
                        processes { trainer { rate_hz: 30 } } })")
                .find("phases[0].processes.trainer.rate_hz = 30: the period 1/rate must be a whole multiple"),
            std::string::npos);
  EXPECT_NE(error_of(R"(robot_model: "nope.pbtxt" results_dir: "o" phases { name: "a" kind: TRAIN })")
                .find("robot_model = \""),
            std::string::npos);
  EXPECT_NE(error_of(R"(robot_model: "arm.pbtxt" results_dir: "o" phases { name: "a" kind: TRACK })")
                .find("controller.model_file = unset"),
            std::string::npos);
  EXPECT_NE(error_of(R"(robot_model: "arm.pbtxt" results_dir: "o" phases { name: "A b" kind: TRAIN })").find("name"),
            std::string::npos);
  EXPECT_NE(error_of(R"(robot_model: "arm.pbtxt" results_dir: "o" phases { name: "a" kind: TRAIN }
                        phases { name: "a" kind: TRAIN })").find("used by an earlier phase"),
            std::string::npos);
  EXPECT_NE(error_of(R"(robot_model: "arm.pbtxt" results_dir: "o" phases { name: "a" kind: TRAIN
                        processes { sensing { drop_probability: 1 } } })").find("drop_probability = 1"),
            std::string::npos);
  EXPECT_NE(error_of(R"(robot_model: "arm.pbtxt" results_dir: "o" phases { name: "a" kind: TRAIN
                        processes { trainer { divide: "halves" } } })").find("trainer.divide = \"halves\""),
            std::string::npos);
  EXPECT_NE(error_of(R"(robot_model: "arm.pbtxt" results_dir: "o" phases { name: "a" kind: TRAIN
                        processes { physics { launch { log_level: "loud" } } } })").find("\"loud\""),
            std::string::npos);
  EXPECT_EQ(error_of(R"(robot_model: "arm.pbtxt" results_dir: "o" phases { name: "a" kind: TRAIN
                        processes { physics { relax_after_s: -1 } } })"),
            "s.pbtxt: phases[0].processes.physics.relax_after_s = -1: must be a finite number >= 0");
  EXPECT_NE(error_of(R"(robot_model: "arm.pbtxt" results_dir: "o" phases { name: "a" kind: TRAIN } domain: 300)")
                .find("domain = 300"),
            std::string::npos);
}

// Found by libFuzzer (corpus: regression-file-name-too-long.bin): a file name longer than the system allows made
// std::filesystem throw filesystem_error out of the validation, naming no field.
TEST_F(ScenarioTest, AFileNameTooLongToLookUpIsNamedNotThrown) {
  const std::string name(300, 'a');
  const std::string e = error_of(R"(robot_model: ")" + name + R"(" results_dir: "o" phases { name: "t" kind: TRAIN })");
  EXPECT_NE(e.find("s.pbtxt: robot_model = \""), std::string::npos) << e;
  EXPECT_NE(e.find("\": cannot be looked up: File name too long"), std::string::npos) << e;
}

// A TRACK phase may run another plant (physics.model_file) with as many tendons as robot_model.
TEST_F(ScenarioTest, APhaseMayRunAnotherPlantWithTheSameTendons) {
  std::ifstream in(std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/configs/octopus-1section.pbtxt");
  std::stringstream text;
  text << in.rdbuf();
  std::string three = text.str();
  dir.file("real.pbtxt", three);
  dir.file("payload.pbtxt", three + "tip_force { z: -0.04 }\n");
  std::string two = three;
  two.erase(two.find("tendons { name: \"T2\""));  // T0, T1 only (T2 is the last tendon, then the rest is cut)
  dir.file("two.pbtxt", two);
  const std::string head = R"(robot_model: "real.pbtxt" results_dir: "o" phases { name: "t" kind: TRAIN } )";
  const auto s = parse(head + R"(phases { name: "p" kind: TRACK processes { physics { model_file: "payload.pbtxt" } } })");
  EXPECT_EQ(effective_processes(s, s.phases(1)).physics().model_file(), (dir.path / "payload.pbtxt").string());
  EXPECT_FALSE(effective_processes(s, s.phases(0)).physics().has_model_file());
  const std::string mismatch =
      error_of(head + R"(phases { name: "p" kind: TRACK processes { physics { model_file: "two.pbtxt" } } })");
  EXPECT_NE(mismatch.find("s.pbtxt: phases[1].processes.physics.model_file = \""), std::string::npos) << mismatch;
  EXPECT_NE(mismatch.find("has 2 tendons, robot_model"), std::string::npos) << mismatch;
  EXPECT_NE(error_of(head + R"(phases { name: "p" kind: TRACK processes { physics { model_file: "none.pbtxt" } } })")
                .find("physics.model_file = \"" + (dir.path / "none.pbtxt").string() + "\": no such file"),
            std::string::npos);
  dir.file("bad.pbtxt", "sections { length: -1 }\n");
  EXPECT_NE(error_of(head + R"(phases { name: "p" kind: TRACK processes { physics { model_file: "bad.pbtxt" } } })")
                .find("physics.model_file = \"" + (dir.path / "bad.pbtxt").string() + "\": "),
            std::string::npos);
  EXPECT_NE(error_of(R"(robot_model: "real.pbtxt" results_dir: "o" phases { name: "t" kind: TRAIN
                        processes { physics { model_file: "payload.pbtxt" } } })")
                .find("only TRACK phases may run another plant"),
            std::string::npos);
}

// Already-trained models (Scenario.models_dir, softloop-run --models): TRAIN phases are skipped and every TRACK
// phase takes its models and workspace from the folder, which must hold what a TRAIN phase writes.
TEST_F(ScenarioTest, TrainedModelsStandInForTheTrainPhase) {
  const std::string track = R"(robot_model: "arm.pbtxt" results_dir: "o" models_dir: "m"
                               phases { name: "t" kind: TRAIN } phases { name: "p" kind: TRACK })";
  EXPECT_EQ(error_of(track), "s.pbtxt: models_dir = \"" + (dir.path / "m").string() + "\": no such folder");
  for (const char* f : {"dataset.pb", "forward1.pb", "forward2.pb", "inverse.pb"}) dir.file(std::string("m/") + f, "x");
  EXPECT_EQ(error_of(track), "s.pbtxt: models_dir = \"" + (dir.path / "m").string() +
                                 "\": has no inverse2.pb (not a TRAIN phase's models folder)");
  dir.file("m/inverse2.pb", "x");
  // A TRACK phase without an earlier TRAIN phase is valid with models_dir.
  EXPECT_EQ(error_of(R"(robot_model: "arm.pbtxt" results_dir: "o" models_dir: "m" phases { name: "p" kind: TRACK })"), "");
  const auto s = parse(track);
  RunOptions o;
  o.bin_dir = "/bin";
  const std::string lines = print_commands(s, o);
  EXPECT_EQ(lines.find("t physics"), std::string::npos) << lines;  // the TRAIN phase does not run
  EXPECT_NE(lines.find("--model " + (dir.path / "m" / "inverse.pb").string()), std::string::npos) << lines;  // the builtin law: paper
  EXPECT_NE(lines.find("--workspace " + (dir.path / "m" / "dataset.pb").string()), std::string::npos) << lines;
}

// Issue 14, finding 7: a latency that is not a whole number of macro steps is refused, as a period is.
TEST_F(ScenarioTest, ALatencyMustBeAWholeNumberOfMacroSteps) {
  const std::string head = R"(robot_model: "arm.pbtxt" results_dir: "o" )";
  EXPECT_EQ(error_of(head + R"(phases { name: "a" kind: TRAIN processes { sensing { latency_s: 0.025 } } })"),
            "s.pbtxt: phases[0].processes.sensing.latency_s = 0.025: must be a whole multiple of time.macro_step_s = "
            "0.01 s (a delay takes effect at a macro-step boundary: this one would act as 0.03 s)");
  EXPECT_EQ(error_of(head + R"(phases { name: "a" kind: TRAIN processes { sensing { latency_s: 0.02 } } })"), "");
  EXPECT_EQ(error_of(head + R"(time { macro_step_s: 0.005 }
                               phases { name: "a" kind: TRAIN processes { sensing { latency_s: 0.025 } } })"), "");
  EXPECT_NE(error_of(head + R"(phases { name: "a" kind: TRAIN processes { trainer { latency_s: 0.001 } } })")
                .find("trainer.latency_s = 0.001: must be a whole multiple"),
            std::string::npos);
  EXPECT_NE(error_of(head + R"(phases { name: "t" kind: TRAIN }
                               phases { name: "p" kind: TRACK processes { controller { latency_s: 0.015 } } })")
                .find("phases[1].processes.controller.latency_s = 0.015: must be a whole multiple"),
            std::string::npos);
}

// time.real_time_priority: SCHED_FIFO 1..99 for the loop's processes, in real time only
TEST_F(ScenarioTest, ARealTimePriorityIsOneTo99InRealTimeOnly) {
  const std::string head = R"(robot_model: "arm.pbtxt" results_dir: "o" )";
  const std::string phases = R"(phases { name: "t" kind: TRAIN } phases { name: "p" kind: TRACK })";
  EXPECT_EQ(error_of(head + "time { mode: REAL_TIME real_time_priority: 100 } " + phases),
            "s.pbtxt: time.real_time_priority = 100: must be in 1..99 (0: the default policy)");
  EXPECT_NE(error_of(head + "time { real_time_priority: 10 } " + phases).find(
                "time.real_time_priority = 10: only in REAL_TIME mode"),
            std::string::npos);
  EXPECT_EQ(parse(head + "time { mode: REAL_TIME real_time_priority: 99 } " + phases).time().real_time_priority(), 99u);
}

// time.train_step_s: a TRAIN phase's macro step (the babbling's commands go out a step ahead), a whole number of
// macro steps, in lockstep only, with at most 256 samples of a topic per step; the physics runs the phase with it,
// a TRACK phase with macro_step_s, and the TRAIN phase lasts until the step after the one of its last instant.
TEST_F(ScenarioTest, ATrainPhaseMayTakeALongerStep) {
  const std::string head = R"(robot_model: "arm.pbtxt" results_dir: "o" )";
  const std::string phases = R"(phases { name: "t" kind: TRAIN } phases { name: "p" kind: TRACK })";
  EXPECT_EQ(error_of(head + "time { train_step_s: 0.025 } " + phases),
            "s.pbtxt: time.train_step_s = 0.025: must be a whole multiple of time.macro_step_s = 0.01 s");
  EXPECT_EQ(error_of(head + "time { train_step_s: 0 } " + phases), "s.pbtxt: time.train_step_s = 0: must be a positive number");
  EXPECT_NE(error_of(head + "time { mode: REAL_TIME train_step_s: 0.5 } " + phases).find("only in LOCKSTEP mode"),
            std::string::npos);
  EXPECT_EQ(error_of(head + "time { train_step_s: 3 } " + phases),
            "s.pbtxt: phases[0].processes.physics.rate_hz = 100: gives 300 samples per step of time.train_step_s = 3 s: at "
            "most 256 fit a writer's history");
  const auto s = parse(head + "time { train_step_s: 0.5 } " + phases);
  EXPECT_DOUBLE_EQ(phase_step_s(s, s.phases(0)), 0.5);
  EXPECT_DOUBLE_EQ(phase_step_s(s, s.phases(1)), 0.01);
  // 7000 instants, the last at 69.99 s, recorded at the step of 70 s; the run ends one step later
  EXPECT_DOUBLE_EQ(phase_duration_s(s, s.phases(0)), 70.5);
  RunOptions o;
  o.bin_dir = "/bin";
  const std::string lines = print_commands(s, o);
  EXPECT_NE(lines.find("--step 0.5 --duration 70.5"), std::string::npos) << lines;
  EXPECT_NE(lines.find("--step 0.01 --duration"), std::string::npos) << lines;
}

// A small trained model file at sample period T (the validation reads only its period).
std::string model_file(const TempDir& dir, const std::string& name, double T, learn::ModelKind kind) {
  learn::DatasetBuilder b(T, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Constant(3, 3.0), "scenario test");
  for (int i = 0; i < 40; ++i)
    b.add(Eigen::Vector3d(std::fmod(0.7 * i, 3.0), std::fmod(1.3 * i, 3.0), std::fmod(2.1 * i, 3.0)),
          Eigen::Vector3d(0.01 * std::sin(0.3 * i), 0.01 * std::cos(0.2 * i), 0.001 * i));
  learn::TrainOptions o;
  o.kind = kind;
  o.hidden = 2;
  o.lm.epochs = 1;
  const std::string path = dir / name;
  learn::save_model_file(learn::train_model(b.finish(), std::string(64, '0'), o), path);
  return path;
}

// Issue 14, finding 6: a controller rate other than the models' sample period is refused before anything runs
// (it used to be refused by the controller, after the training phase had run).
TEST_F(ScenarioTest, AControllerRateOtherThanTheModelsPeriodIsRefusedBeforeTheRun) {
  const std::string head = R"(robot_model: "arm.pbtxt" results_dir: "o" )";
  // from an earlier TRAIN phase: the trainer samples at its rate
  EXPECT_EQ(error_of(head + R"(phases { name: "t" kind: TRAIN processes { trainer { rate_hz: 100 } } }
                               phases { name: "p" kind: TRACK processes { controller { rate_hz: 50 } } })"),
            "s.pbtxt: phases[1].processes.controller.rate_hz = 50: the inverse model is trained at the sample period "
            "0.01 s (phases[0].processes.trainer.rate_hz = 100 Hz); a learned model only predicts one step of the "
            "period it was trained at, so the controller must run at 100 Hz");
  EXPECT_EQ(error_of(head + R"(defaults { trainer { rate_hz: 50 } controller { rate_hz: 50 } }
                               phases { name: "t" kind: TRAIN } phases { name: "p" kind: TRACK })"), "");
  // from a model file
  const std::string f2 = model_file(dir, "f2.pb", 0.01, learn::ModelKind::forward2);
  const std::string e = error_of(head + R"(phases { name: "p" kind: TRACK processes { controller { law: "mpc"
                               rate_hz: 50 model_file: "f2.pb" } planner { workspace_file: "arm.pbtxt" } } })");
  EXPECT_NE(e.find("controller.rate_hz = 50: the forward2 model is trained at the sample period 0.01 s "
                   "(phases[0].processes.controller.model_file \"" + f2 + "\")"), std::string::npos) << e;
  // from models_dir (TRAIN phases skipped)
  for (const char* f : {"dataset.pb", "forward1.pb", "forward2.pb", "inverse2.pb"}) dir.file(std::string("m/") + f, "x");
  const std::string inv = model_file(dir, "m/inverse.pb", 0.02, learn::ModelKind::inverse);
  const std::string m = error_of(head + R"(models_dir: "m" phases { name: "t" kind: TRAIN }
                                           phases { name: "p" kind: TRACK })");
  EXPECT_NE(m.find("controller.rate_hz = 100: the inverse model is trained at the sample period 0.02 s (models_dir \"" +
                   inv + "\")"), std::string::npos) << m;
  EXPECT_EQ(error_of(head + R"(models_dir: "m" defaults { controller { rate_hz: 50 } }
                               phases { name: "t" kind: TRAIN } phases { name: "p" kind: TRACK })"), "");
}

TEST_F(ScenarioTest, SyntaxErrorsNameTheLine) {
  const std::string e = error_of("robot_model: \"arm.pbtxt\"\nphases { nme: \"x\" }\n");
  EXPECT_NE(e.find("s.pbtxt: line 2"), std::string::npos) << e;
  EXPECT_NE(e.find("nme"), std::string::npos) << e;
}

TEST_F(ScenarioTest, LoadReadsAFileAndNamesAMissingOne) {
  const std::string path = dir.file("sub/x.pbtxt", std::string(kTwoPhases).replace(
      std::string(kTwoPhases).find("arm.pbtxt"), 9, "../arm.pbtxt"));
  EXPECT_EQ(load_scenario(path).seed(), 3u);
  try {
    load_scenario(dir / "missing.pbtxt");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.pbtxt: cannot open"), std::string::npos);
  }
}

TEST(ShippedScenarios, AllParse) {
  // Every scenario shipped in deploy/scenarios loads and validates (its robot model and plants included; the
  // models of TRAIN phases need not exist yet), and the ones the README names are there.
  const std::filesystem::path dir = std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/scenarios";
  std::set<std::string> found;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".pbtxt") continue;
    found.insert(e.path().filename().string());
    try {
      load_scenario(e.path().string());
    } catch (const ScenarioError& err) {
      ADD_FAILURE() << err.what();
    }
  }
  for (const char* name : {"default.pbtxt", "demo.pbtxt", "short.pbtxt", "noisy-latency.pbtxt", "real-time.pbtxt",
                           "real-time-1khz.pbtxt", "real-time-1khz-fifo.pbtxt", "sweep.pbtxt"}) {
    EXPECT_TRUE(found.count(name)) << name << " is missing from " << dir;
  }
}

}  // namespace
}  // namespace softloop::orchestrate
