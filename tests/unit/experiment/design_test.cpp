// The axis parser and resolver: every kind of path, every refusal, the grid, seeds and training keys.
#include "experiment/design.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include "../orchestrate/temp_dir.hpp"
#include "orchestrate/scenario.hpp"

namespace softloop::experiment {
namespace {

using orchestrate::test::TempDir;

const std::string kArm = std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/configs/octopus-1section.pbtxt";

struct DesignTest : ::testing::Test {
  TempDir dir{"experiment-design"};
  std::string scenario;
  void SetUp() override {
    scenario = dir.file("s.pbtxt", R"(name: "t" robot_model: ")" + kArm + R"(" seed: 5 results_dir: "out"
      defaults { trainer { babble_duration_s: 10 } controller { launch { extra_args: ["--a", "b"] } } }
      phases { name: "training" kind: TRAIN processes { sensing { noise_sigma_m: 0 latency_s: 0 } } }
      phases { name: "closed_loop" kind: TRACK }
      phases { name: "open_loop" kind: TRACK processes { controller { mode: OPEN } } })");
  }
  Experiment exp(const std::vector<std::string>& vary) {
    Experiment e;
    e.set_scenario(scenario);
    for (const auto& v : vary) *e.add_axes() = parse_vary(v);
    return e;
  }
  Design make(const std::vector<std::string>& vary) { return make_design(exp(vary), "e.pbtxt", dir.path.string(), false); }
  std::string refusal(const Experiment& e) {
    try {
      make_design(e, "e.pbtxt", dir.path.string(), false);
    } catch (const AxisError& x) {
      return x.what();
    }
    return "";
  }
  std::string refusal(const std::vector<std::string>& vary) { return refusal(exp(vary)); }
  static scenario::Processes eff(const Point& p, int phase) {
    return orchestrate::effective_processes(p.scenario, p.scenario.phases(phase));
  }
};

TEST(Vary, ParsesPathsValuesAndFactors) {
  Axis a = parse_vary("defaults.controller.latency_s=0,0.02,0.05");
  ASSERT_EQ(a.paths_size(), 1);
  EXPECT_EQ(a.paths(0), "defaults.controller.latency_s");
  EXPECT_EQ(std::vector<std::string>(a.values().begin(), a.values().end()), (std::vector<std::string>{"0", "0.02", "0.05"}));
  EXPECT_FALSE(a.factor());
  a = parse_vary("model.sections.*.material.density*=1,1.5");
  EXPECT_TRUE(a.factor());
  EXPECT_EQ(a.paths(0), "model.sections.*.material.density");
  EXPECT_EQ(axis_labels(a), (std::vector<std::string>{"x1", "x1.5"}));
  a = parse_vary("defaults.sensing.latency_s+defaults.controller.latency_s=0,0.01");
  EXPECT_EQ(a.paths_size(), 2);
  EXPECT_EQ(axis_name(a), "defaults.sensing.latency_s");
  EXPECT_THROW(parse_vary("defaults.controller.latency_s"), AxisError);
  EXPECT_THROW(parse_vary("=1,2"), AxisError);
  EXPECT_THROW(parse_vary("a.b=1,,2"), AxisError);
  EXPECT_THROW(parse_vary("a+=1"), AxisError);
  // found by libFuzzer (corpus: regression-vary-without-value.bin): an axis of no values was accepted
  EXPECT_THROW(parse_vary("defaults.controller.latency_s="), AxisError);
  EXPECT_THROW(parse_vary("model.sections.0.material.density*="), AxisError);
}

TEST_F(DesignTest, DefaultsPathSetsEveryPhaseThatDoesNotOverrideIt) {
  const Design d = make({"defaults.controller.latency_s=0,0.02"});
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_EQ(d.points[1].id, "p0001-r0");
  EXPECT_DOUBLE_EQ(eff(d.points[1], 1).controller().latency_s(), 0.02);
  EXPECT_DOUBLE_EQ(eff(d.points[1], 2).controller().latency_s(), 0.02);
  EXPECT_DOUBLE_EQ(eff(d.points[0], 1).controller().latency_s(), 0);
  EXPECT_EQ(d.points[1].axes, (std::vector<std::pair<std::string, std::string>>{{"defaults.controller.latency_s", "0.02"}}));
}

TEST_F(DesignTest, PhasePathsByNameIndexAndWildcard) {
  Design d = make({"phases.open_loop.controller.mode=CLOSED,OPEN"});
  EXPECT_EQ(eff(d.points[0], 2).controller().mode(), scenario::CLOSED);
  EXPECT_EQ(eff(d.points[0], 1).controller().mode(), scenario::CLOSED);
  d = make({"phases.1.processes.sensing.noise_sigma_m=0.001"});
  EXPECT_DOUBLE_EQ(eff(d.points[0], 1).sensing().noise_sigma_m(), 0.001);
  EXPECT_DOUBLE_EQ(eff(d.points[0], 2).sensing().noise_sigma_m(), 0);
  d = make({"phases.*.tail_s=0.25"});
  EXPECT_DOUBLE_EQ(d.points[0].scenario.phases(2).tail_s(), 0.25);
  EXPECT_DOUBLE_EQ(d.points[0].scenario.phases(1).tail_s(), 0.25);
}

TEST_F(DesignTest, WildcardOverProcessesAndTopLevelFields) {
  // every process' rate, and the macro step the 400 Hz period needs
  const Design d = make({"time.macro_step_s=0.0025", "defaults.*.rate_hz=50,400"});
  const auto p = eff(d.points[1], 1);
  for (double r : {p.physics().rate_hz(), p.sensing().rate_hz(), p.trainer().rate_hz(), p.controller().rate_hz(),
                   p.planner().rate_hz()}) {
    EXPECT_DOUBLE_EQ(r, 400);
  }
  EXPECT_DOUBLE_EQ(d.points[1].scenario.time().macro_step_s(), 0.0025);
  EXPECT_EQ(d.trainings.size(), 2u);  // one training per rate: the models' sample period
}

TEST_F(DesignTest, RepeatedScalarByIndexAndFileValuesFromTheBaseFolder) {
  std::ifstream in(kArm);
  std::stringstream arm;
  arm << in.rdbuf();
  dir.file("plants/arm2.pbtxt", arm.str());
  Design d = make({"defaults.controller.launch.extra_args.1=c,d"});
  EXPECT_EQ(eff(d.points[1], 1).controller().launch().extra_args(1), "d");
  EXPECT_EQ(eff(d.points[1], 1).controller().launch().extra_args(0), "--a");
  // a relative file value is a path from the experiment's folder
  d = make({"phases.closed_loop.physics.model_file=plants/arm2.pbtxt"});
  EXPECT_EQ(eff(d.points[0], 1).physics().model_file(), (dir.path / "plants" / "arm2.pbtxt").string());
  EXPECT_EQ(d.points[0].axes[0].second, "plants/arm2.pbtxt");
}

TEST_F(DesignTest, ModelPathsByIndexWildcardAndFactor) {
  Design d = make({"model.sections.0.material.shear_viscosity=300,50"});
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_NE(d.points[1].model_text.find("shear_viscosity: 50"), std::string::npos) << d.points[1].model_text;
  EXPECT_NE(d.points[0].training_key, d.points[1].training_key);  // the arm changed: train again
  d = make({"model.sections.*.material.density*=1,2"});
  EXPECT_NE(d.points[1].model_text.find("density: 2160"), std::string::npos);  // 1080 x 2
  EXPECT_NE(d.points[0].model_text.find("density: 1080"), std::string::npos);
  // the same model text -> the same file and training
  EXPECT_EQ(model_file_name(d.points[0].model_text), model_file_name(d.points[0].model_text));
}

TEST_F(DesignTest, AFactorOnAScenarioFieldScalesItsEffectiveValue) {
  // babble_duration_s is 10 in the defaults; epochs is the builtin 100
  const Design d = make({"defaults.trainer.babble_duration_s*=2", "defaults.trainer.epochs*=0.5"});
  EXPECT_DOUBLE_EQ(eff(d.points[0], 0).trainer().babble_duration_s(), 20);
  EXPECT_EQ(eff(d.points[0], 0).trainer().epochs(), 50u);
}

TEST_F(DesignTest, ALatencyNoiseSweepTrainsOnceAndRepeatsTrainPerSeed) {
  // The TRAIN phase pins its sensing: noise and latency axes on the defaults do not change the training.
  Experiment e = exp({"defaults.controller.latency_s=0,0.02,0.05", "defaults.sensing.noise_sigma_m=0,0.001"});
  e.set_repeats(2);
  const Design d = make_design(e, "e.pbtxt", dir.path.string(), false);
  ASSERT_EQ(d.points.size(), 12u);
  EXPECT_EQ(d.trainings.size(), 2u);  // one per seed
  EXPECT_EQ(d.points[0].seed, 5u);
  EXPECT_EQ(d.points[1].seed, 6u);
  EXPECT_EQ(d.points[1].id, "p0000-r1");
  EXPECT_EQ(d.points[0].training_key, d.points[10].training_key);
  EXPECT_NE(d.points[0].training_key, d.points[1].training_key);
  // the last axis varies fastest
  EXPECT_EQ(d.points[2].axes[1].second, "0.001");
  EXPECT_EQ(d.points[4].axes[0].second, "0.02");
  // the trainer's own options do change it
  EXPECT_EQ(make({"defaults.trainer.epochs=10,20"}).trainings.size(), 2u);
}

TEST_F(DesignTest, LevelsSetSeveralFieldsAndQuickReplacesAxes) {
  Experiment e;
  e.set_scenario(scenario);
  Axis* a = e.add_axes();
  a->set_name("condition");
  Level* l = a->add_levels();
  l->set_label("nominal");
  l = a->add_levels();
  l->set_label("latency");
  l->add_set("defaults.sensing.latency_s=0.01");
  l->add_set("defaults.controller.latency_s=0.01");
  *e.add_axes() = parse_vary("defaults.controller.law=paper,mpc");
  Axis* q = e.mutable_quick()->add_axes();
  *q = parse_vary("defaults.controller.law=mpc");
  e.mutable_quick()->add_set("defaults.trainer.babble_duration_s=5");
  e.mutable_quick()->set_repeats(1);
  Design d = make_design(e, "e.pbtxt", dir.path.string(), false);
  ASSERT_EQ(d.points.size(), 4u);
  EXPECT_DOUBLE_EQ(eff(d.points[2], 1).sensing().latency_s(), 0.01);
  EXPECT_DOUBLE_EQ(eff(d.points[2], 1).controller().latency_s(), 0.01);
  EXPECT_EQ(d.points[2].axes[0].second, "latency");
  d = make_design(e, "e.pbtxt", dir.path.string(), true);
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_EQ(eff(d.points[0], 1).controller().law(), "mpc");
  EXPECT_DOUBLE_EQ(eff(d.points[0], 0).trainer().babble_duration_s(), 5);
  e.mutable_quick()->mutable_axes(0)->add_paths("x");
  e.mutable_quick()->mutable_axes(0)->set_name("nope");
  try {
    make_design(e, "e.pbtxt", dir.path.string(), true);
    FAIL() << "a quick axis that is not an axis of the experiment was accepted";
  } catch (const AxisError& x) {
    // the file is named (found by libFuzzer: corpus regression-quick-axis-names-no-file.bin)
    EXPECT_NE(std::string(x.what()).find("e.pbtxt: quick.axes: \"nope\" is not an axis of the experiment"), std::string::npos)
        << x.what();
  }
}

TEST_F(DesignTest, PathsThatNameNothingAreRefusedNamingTheComponent) {
  std::string e = refusal({"defaults.controller.latency=0,1"});
  EXPECT_NE(e.find("e.pbtxt: axis defaults.controller.latency = 0: path defaults.controller.latency: defaults.controller "
                   "has no field \"latency\" (softloop.scenario.Controller has: rate_hz, latency_s"),
            std::string::npos) << e;
  e = refusal({"defaults.actuator.latency_s=0"});
  EXPECT_NE(e.find("defaults has no field \"actuator\""), std::string::npos) << e;
  e = refusal({"phases.closed.controller.mode=OPEN"});
  EXPECT_NE(e.find("phases has no element \"closed\" (names: training, closed_loop, open_loop"), std::string::npos) << e;
  e = refusal({"phases.7.tail_s=1"});
  EXPECT_NE(e.find("phases has 3 elements, no index 7"), std::string::npos) << e;
  e = refusal({"defaults.controller=1"});
  EXPECT_NE(e.find("defaults.controller is a message"), std::string::npos) << e;
  e = refusal({"defaults.controller.latency_s.x=1"});
  EXPECT_NE(e.find("defaults.controller.latency_s is a double, it has no field \"x\""), std::string::npos) << e;
  e = refusal({"defaults.controller.launch.extra_args=1"});
  EXPECT_NE(e.find("is a list of 2; name an element"), std::string::npos) << e;
  e = refusal({"model.sections.3.length=1"});
  EXPECT_NE(e.find("sections has 1 elements, no index 3"), std::string::npos) << e;
  e = refusal({"model.sections.0.stiffness=1"});
  EXPECT_NE(e.find("has no field \"stiffness\""), std::string::npos) << e;
  e = refusal({"defaults.*.gain=1"});
  EXPECT_NE(e.find("* matches nothing"), std::string::npos) << e;
  e = refusal({"defaults..rate_hz=1"});
  EXPECT_NE(e.find("empty component"), std::string::npos) << e;
}

TEST_F(DesignTest, ValuesOfTheWrongTypeAreRefusedNamingAxisValueAndType) {
  std::string e = refusal({"defaults.controller.latency_s=0,fast"});
  EXPECT_NE(e.find("e.pbtxt: axis defaults.controller.latency_s = fast: path defaults.controller.latency_s = fast: not a "
                   "number (defaults.controller.latency_s is a double)"),
            std::string::npos) << e;
  e = refusal({"defaults.trainer.epochs=1.5"});
  EXPECT_NE(e.find("= 1.5: not a whole number >= 0 (defaults.trainer.epochs is a uint32)"), std::string::npos) << e;
  e = refusal({"defaults.planner.snap=yes"});
  EXPECT_NE(e.find("not true or false"), std::string::npos) << e;
  e = refusal({"defaults.controller.mode=HALF"});
  EXPECT_NE(e.find("not a value of the enum (defaults.controller.mode is a enum ControlMode (CONTROL_MODE_UNSPECIFIED, CLOSED, OPEN))"),
            std::string::npos) << e;
  e = refusal({"defaults.controller.law*=2"});
  EXPECT_NE(e.find("a factor needs a number field"), std::string::npos) << e;
  e = refusal({"defaults.controller.latency_s*=two"});
  EXPECT_NE(e.find("the factor is not a number"), std::string::npos) << e;
  e = refusal({"defaults.controller.latency_s=nan"});
  EXPECT_NE(e.find("not a finite number"), std::string::npos) << e;
}

TEST_F(DesignTest, ValuesTheScenarioOrTheModelRejectAreRefusedBeforeAnythingRuns) {
  std::string e = refusal({"defaults.sensing.rate_hz=100,-5"});
  EXPECT_NE(e.find("e.pbtxt: axis defaults.sensing.rate_hz = -5: phases[0].processes.sensing.rate_hz = -5: must be a "
                   "positive number"),
            std::string::npos) << e;
  e = refusal({"defaults.controller.rate_hz=30"});
  EXPECT_NE(e.find("axis defaults.controller.rate_hz = 30: phases[1].processes.controller.rate_hz = 30: the period"),
            std::string::npos) << e;
  e = refusal({"defaults.controller.law=paper,pid"});
  EXPECT_NE(e.find("axis defaults.controller.law = pid: "), std::string::npos) << e;
  e = refusal({"model.sections.0.material.density*=1,-1"});
  EXPECT_NE(e.find("axis model.sections.0.material.density = x-1: "), std::string::npos) << e;
  EXPECT_NE(e.find("density"), std::string::npos) << e;
  e = refusal({"robot_model=missing.pbtxt"});
  EXPECT_NE(e.find("axis robot_model = missing.pbtxt: "), std::string::npos) << e;
  // 400 Hz needs a 2.5 ms macro step: with the macro step an axis too, the combination that breaks is named
  // (the value the base scenario refuses alone, with the reason)
  e = refusal({"defaults.*.rate_hz=100,400", "time.macro_step_s=0.01,0.0025"});
  EXPECT_NE(e.find("e.pbtxt: axis defaults.*.rate_hz = 400: phases[0].processes.physics.rate_hz = 400: the period 1/rate "
                   "must be a whole multiple of time.macro_step_s = 0.01 s"),
            std::string::npos) << e;
  // a value the base scenario refuses alone is named, whichever point first meets it
  e = refusal({"defaults.sensing.rate_hz=100,50", "time.macro_step_s=0.01,0.04"});
  EXPECT_NE(e.find("e.pbtxt: axis time.macro_step_s = 0.04: "), std::string::npos) << e;
  e = refusal({"defaults.*.rate_hz=100,400", "time.macro_step_s=0.0025,0.00125"});
  EXPECT_EQ(e, "");  // every combination valid, though 400 Hz alone is not on the base's 10 ms grid
}

TEST_F(DesignTest, MalformedExperimentsAreRefused) {
  EXPECT_NE(refusal(std::vector<std::string>{}).find("no axes"), std::string::npos);
  EXPECT_NE(refusal({"defaults.controller.latency_s=0", "defaults.controller.latency_s=1"}).find("appears twice"),
            std::string::npos);
  EXPECT_NE(refusal({"defaults.controller.latency_s=0,0"}).find("given twice"), std::string::npos);
  Experiment e = exp({"defaults.controller.latency_s=0"});
  e.add_set("defaults.controller.latency_s");
  EXPECT_NE(refusal(e).find("an assignment is PATH=VALUE"), std::string::npos) << refusal(e);
  e = exp({"defaults.controller.latency_s=0"});
  e.set_scenario(dir / "none.pbtxt");
  EXPECT_NE(refusal(e).find("none.pbtxt: cannot open"), std::string::npos) << refusal(e);
  dir.file("two.pbtxt", R"(robot_model: ")" + kArm + R"(" results_dir: "o" phases { name: "a" kind: TRAIN }
                           phases { name: "b" kind: TRAIN })");
  e.set_scenario(dir / "two.pbtxt");
  EXPECT_NE(refusal(e).find("both TRAIN"), std::string::npos) << refusal(e);
}

TEST_F(DesignTest, CrossingsAreRefusedBeforeAnythingRunsNamingTheFieldAndTheValue) {
  const auto with = [&](const std::vector<std::string>& vary, const std::string& crossing) {
    Experiment e = exp(vary);
    if (!google::protobuf::TextFormat::ParseFromString(crossing, e.add_crossings())) ADD_FAILURE() << crossing;
    return e;
  };
  const std::vector<std::string> lat{"defaults.sensing.latency_s+defaults.controller.latency_s=0,0.01,0.03",
                                     "defaults.sensing.noise_sigma_m=0,0.001"};
  const std::string ok = R"(axis: "defaults.sensing.latency_s" phase: "closed_loop" versus_phase: "open_loop")";
  EXPECT_EQ(refusal(with(lat, ok)), "");
  EXPECT_EQ(refusal(with(lat, ok + R"( scaled_name: "loop_latency_s" scale: 2)")), "");
  EXPECT_EQ(refusal(with(lat, R"(axis: "latency" phase: "closed_loop" versus_phase: "open_loop")")),
            "e.pbtxt: crossings[0].axis = \"latency\": not an axis of the experiment (axes: defaults.sensing.latency_s, "
            "defaults.sensing.noise_sigma_m)");
  EXPECT_EQ(refusal(with({"defaults.controller.mode=CLOSED,OPEN"},
                         R"(axis: "defaults.controller.mode" phase: "closed_loop" versus_phase: "open_loop")")),
            "e.pbtxt: crossings[0].axis = defaults.controller.mode: value \"CLOSED\" is not a number; a crossing needs a "
            "numeric axis");
  EXPECT_EQ(refusal(with({"defaults.controller.latency_s=0.01"},
                         R"(axis: "defaults.controller.latency_s" phase: "closed_loop" versus_phase: "open_loop")")),
            "e.pbtxt: crossings[0].axis = \"defaults.controller.latency_s\": has 1 value; a crossing needs at least two");
  EXPECT_EQ(refusal(with({"defaults.controller.latency_s=0.01,0.010"},
                         R"(axis: "defaults.controller.latency_s" phase: "closed_loop" versus_phase: "open_loop")")),
            "e.pbtxt: crossings[0].axis = \"defaults.controller.latency_s\": value \"0.010\" is the same number as \"0.01\"");
  EXPECT_EQ(refusal(with(lat, R"(axis: "defaults.sensing.latency_s" phase: "closed" versus_phase: "open_loop")")),
            "e.pbtxt: crossings[0].phase = \"closed\": not a phase of the scenario " + scenario +
                " (phases: training, closed_loop, open_loop)");
  EXPECT_NE(refusal(with(lat, R"(axis: "defaults.sensing.latency_s" phase: "closed_loop" versus_phase: "open")"))
                .find("crossings[0].versus_phase = \"open\": not a phase of the scenario"),
            std::string::npos);
  EXPECT_NE(refusal(with(lat, R"(axis: "defaults.sensing.latency_s" phase: "open_loop" versus_phase: "open_loop")"))
                .find("crossings[0].versus_phase = \"open_loop\": the same phase as crossings[0].phase"),
            std::string::npos);
  EXPECT_NE(refusal(with(lat, ok + R"( metric: "rms_m")")).find("crossings[0].metric = \"rms_m\": not a numeric field of a "
                                                                 "phase summary (wall_seconds, "),
            std::string::npos)
      << refusal(with(lat, ok + R"( metric: "rms_m")"));
  EXPECT_NE(refusal(with(lat, ok + R"( scaled_name: "loop latency" scale: 2)")).find("scaled_name = \"loop latency\""),
            std::string::npos);
  EXPECT_NE(refusal(with(lat, ok + R"( scaled_name: "loop_latency_s")")).find("crossings[0].scale = 0: must be a positive"),
            std::string::npos);
  EXPECT_NE(refusal(with(lat, ok + R"( scale: 2)")).find("crossings[0].scale = 2: given without a scaled_name"),
            std::string::npos);
  // the quick variant's axes are the ones checked
  Experiment q = with(lat, ok);
  Axis* one = q.mutable_quick()->add_axes();
  *one = parse_vary("defaults.sensing.latency_s+defaults.controller.latency_s=0.03");
  EXPECT_EQ(refusal(q), "");
  EXPECT_NE([&] {
    try {
      make_design(q, "e.pbtxt", dir.path.string(), true);
    } catch (const AxisError& x) {
      return std::string(x.what());
    }
    return std::string();
  }().find("has 1 value"), std::string::npos);
}

TEST_F(DesignTest, ExperimentFilesResolveTheScenarioFromTheirFolder) {
  const std::string f = dir.file("sub/e.pbtxt", R"(name: "x" scenario: "../s.pbtxt"
      axes { paths: "defaults.controller.latency_s" values: ["0", "0.01"] } repeats: 2)");
  const Experiment e = load_experiment(f);
  EXPECT_EQ(e.scenario(), scenario);
  EXPECT_EQ(make_design(e, f, (dir.path / "sub").string(), false).points.size(), 4u);
  const std::string bad = dir.file("bad.pbtxt", "axes { pathz: \"a\" }");
  EXPECT_THROW(load_experiment(bad), AxisError);
}

TEST(ShippedExperiments, AllResolveFullAndQuick) {
  const std::string root = std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/experiments/";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(root)) {
    if (entry.path().extension() != ".pbtxt") continue;
    const Experiment e = load_experiment(entry.path().string());
    for (bool quick : {false, true}) {
      EXPECT_NO_THROW(make_design(e, entry.path().string(), root, quick)) << entry.path() << (quick ? " --quick" : "");
    }
    ++n;
  }
  EXPECT_GE(n, 2);
}

}  // namespace
}  // namespace softloop::experiment
