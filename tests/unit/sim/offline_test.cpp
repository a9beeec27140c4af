// softloop-sim's library: input parsing, the trajectory file, and bad input leaving no output file behind.
#include "sim/offline.hpp"

#include "sim/simulator.hpp"

#include "rod/config.hpp"
#include "../rod/test_models.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace softloop::sim {
namespace {

namespace fs = std::filesystem;

class Offline : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("softloop_offline_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  OfflineOptions options() const {
    OfflineOptions o;
    o.model_path = test::config_path("octopus-1section.pbtxt");
    o.out_path = path("out.csv");
    o.duration = 0.2;
    return o;
  }
  void expect_rejected(const OfflineOptions& o, const std::string& needle) const {
    try {
      run_offline(o);
      ADD_FAILURE() << "accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(o.out_path));
    EXPECT_FALSE(fs::exists(o.out_path + ".partial"));
  }
  fs::path dir_;
};

std::vector<std::string> lines(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST_F(Offline, WritesTheTrajectoryWithTheSpecifiedColumns) {
  OfflineOptions o = options();
  o.inputs_path = write("in.csv", "t,T0,T1,T2\n0,0,0,0\n0.05,1,0,0.5\n0.125,0,2,0\n");
  const OfflineSummary s = run_offline(o);
  const auto rows = lines(o.out_path);
  ASSERT_EQ(rows.size(), 22u);  // header + t = 0, 0.01, ..., 0.2
  EXPECT_EQ(rows[0], "t,x,y,z,qw,qx,qy,qz,T0,T1,T2,q0,q1,q2,q3,q4,q5");
  EXPECT_EQ(rows[6].substr(0, rows[6].find(',')), "0.05");
  // applied tensions at t = 0.05 and t = 0.13 (the 0.125 change lies between two rows)
  EXPECT_NE(rows[6].find(",1,0,0.5,"), std::string::npos) << rows[6];
  EXPECT_NE(rows[14].find(",0,2,0,"), std::string::npos) << rows[14];
  EXPECT_EQ(s.rows, 21);
  EXPECT_NEAR(s.sim_seconds, 0.2, 1e-12);
  EXPECT_GT(s.steps, 0);
  const std::string json = to_json(s);
  for (const char* key : {"\"sim_seconds\"", "\"wall_seconds\"", "\"real_time_factor\"", "\"steps\"", "\"rhs_evals\"", "\"jac_evals\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
}

TEST_F(Offline, StaticsWritesOneRow) {
  OfflineOptions o = options();
  o.statics = true;
  o.tensions = "1,0,0";
  run_offline(o);
  EXPECT_EQ(lines(o.out_path).size(), 2u);
}

TEST_F(Offline, RejectsBadInputWithoutLeavingAFile) {
  OfflineOptions o = options();
  o.inputs_path = path("missing.csv");
  expect_rejected(o, "missing.csv");
  o.inputs_path = write("cols.csv", "t,T0,T1\n0,0,0\n");
  expect_rejected(o, "2 tension columns, the model has 3");
  o.inputs_path = write("bad.csv", "t,T0,T1,T2\n0,0,x,0\n");
  expect_rejected(o, "bad.csv:2: T1 = \"x\" is not a finite number");
  o.inputs_path = write("range.csv", "t,T0,T1,T2\n0,0,5,0\n");
  expect_rejected(o, "range.csv:2: T1 = 5: outside the range [0, 3]");
  o.inputs_path = write("order.csv", "t,T0,T1,T2\n0.1,0,0,0\n0.05,0,0,0\n");
  expect_rejected(o, "order.csv:3: t = 0.05 s does not increase");
  o.inputs_path = write("short.csv", "t,T0,T1,T2\n0.1,0,0\n");
  expect_rejected(o, "short.csv:2: 3 columns, the header has 4");
  o.inputs_path.reset();
  o.duration = -1;
  expect_rejected(o, "--duration = -1");
  o.duration = 0.1;
  o.step = "1,0@0.1";
  expect_rejected(o, "--step");
  o.step.reset();
  o.model_path = path("nomodel.pbtxt");
  expect_rejected(o, "nomodel.pbtxt");
}

// The cells of a CSV row, as numbers.
std::vector<double> cells(const std::string& row) {
  std::vector<double> out;
  std::stringstream ss(row);
  for (std::string c; std::getline(ss, c, ',');) out.push_back(std::stod(c));
  return out;
}

TEST_F(Offline, InitialRestIsTheUnloadedEquilibrium) {
  OfflineOptions o = options();
  o.duration = 0.02;
  run_offline(o);  // the default: rest
  const auto rows = lines(o.out_path);
  const Eigen::VectorXd rest = Simulator(rod::load_model(o.model_path)).equilibrium();
  const std::vector<double> first = cells(rows[1]);
  ASSERT_EQ(first.size(), 17u);
  EXPECT_EQ(first[0], 0.0);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(first[11 + i], rest(i), 1e-8 * rest.cwiseAbs().maxCoeff()) << "q" << i;
}

TEST_F(Offline, InitialStraightStartsAtXiStarAtRest) {
  OfflineOptions o = options();
  o.initial = "straight";
  o.rates = true;
  o.duration = 0.05;
  run_offline(o);
  const auto rows = lines(o.out_path);
  EXPECT_EQ(rows[0], "t,x,y,z,qw,qx,qy,qz,T0,T1,T2,q0,q1,q2,q3,q4,q5,qd0,qd1,qd2,qd3,qd4,qd5");
  const std::vector<double> first = cells(rows[1]), later = cells(rows.back());
  ASSERT_EQ(first.size(), 23u);
  EXPECT_EQ(first[0], 0.0);
  EXPECT_NEAR(first[1], 0.098, 1e-12);  // the straight tip: L along the base's x axis, at the origin's height
  EXPECT_NEAR(first[3], 0.0, 1e-12);
  for (int i = 11; i < 23; ++i) EXPECT_EQ(first[static_cast<std::size_t>(i)], 0.0) << "column " << i;
  EXPECT_LT(later[3], -1e-4) << "then it sags under gravity (z up)";
}

TEST_F(Offline, InitialFromAFileContinuesAnEarlierRun) {
  OfflineOptions o = options();
  o.step = "1,0,0@0";
  o.rates = true;
  o.duration = 0.1;
  o.out_path = path("first.csv");
  run_offline(o);
  const auto first_rows = lines(o.out_path);
  const std::vector<double> end = cells(first_rows.back());
  o.initial = o.out_path;
  o.out_path = path("second.csv");
  o.duration = 0.05;
  run_offline(o);
  const std::vector<double> start = cells(lines(o.out_path)[1]);
  ASSERT_EQ(start.size(), end.size());
  EXPECT_EQ(start[0], 0.0);
  for (std::size_t i = 11; i < 23; ++i) EXPECT_EQ(start[i], end[i]) << "q / qd column " << i;  // 9 digits both
  EXPECT_NE(end[17], 0.0) << "the rates of a moving arm are written";
  // a file without rates starts at rest in its configuration
  o.initial = write("q_only.csv", "t,q0,q1,q2,q3,q4,q5\n0,0.1,0.2,0.3,0.01,0.02,0.03\n");
  o.rates = true;
  o.out_path = path("third.csv");
  run_offline(o);
  const std::vector<double> third = cells(lines(o.out_path)[1]);
  EXPECT_EQ(third[13], 0.3);
  for (std::size_t i = 17; i < 23; ++i) EXPECT_EQ(third[i], 0.0);
}

TEST_F(Offline, RejectsABadInitialStateWithoutLeavingAFile) {
  OfflineOptions o = options();
  o.initial = path("none.csv");
  expect_rejected(o, "none.csv: cannot open");
  o.initial = write("few.csv", "t,q0,q1\n0,1,2\n");
  expect_rejected(o, "few.csv: no column q2");
  o.initial = write("nan.csv", "q0,q1,q2,q3,q4,q5\n0,0,x,0,0,0\n");
  expect_rejected(o, "nan.csv:2: q2 = 'x': not a number");
  o.initial = write("many.csv", "q0,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n");
  expect_rejected(o, "many.csv: column q6");
  o.initial = write("empty.csv", "q0,q1,q2,q3,q4,q5\n");
  expect_rejected(o, "empty.csv: no data row");
  o.initial = "straight";
  o.statics = true;
  expect_rejected(o, "--statics: takes no --initial");
}

// Issue 14, finding 6: an --out that names an input would destroy it; refused before anything is written.
TEST_F(Offline, AnOutputThatNamesAnInputIsRefusedAndTheInputKept) {
  std::ifstream shipped(test::config_path("octopus-1section.pbtxt"));
  std::stringstream model_text;
  model_text << shipped.rdbuf();
  const auto refused = [&](const OfflineOptions& o, const std::string& needle) {
    try {
      run_offline(o);
      ADD_FAILURE() << "accepted --out = " << o.out_path;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(o.out_path + ".partial"));
  };
  OfflineOptions o = options();
  o.model_path = write("model.pbtxt", model_text.str());
  o.out_path = o.model_path;
  refused(o, "--out = " + o.model_path + ": is the same file as --model = " + o.model_path);
  o.out_path = path("./model.pbtxt");  // another spelling of the same file
  refused(o, "is the same file as --model");
  std::ifstream again(o.model_path);
  std::stringstream kept;
  kept << again.rdbuf();
  EXPECT_EQ(kept.str(), model_text.str());
  o.inputs_path = write("in.csv", "t,T0,T1,T2\n0,1,0,0\n");
  o.out_path = *o.inputs_path;
  refused(o, "is the same file as --inputs");
  EXPECT_EQ(lines(*o.inputs_path).size(), 2u);
  o.inputs_path.reset();
  o.initial = write("start.csv", "q0,q1,q2,q3,q4,q5\n0,0,0,0,0,0\n");
  o.out_path = o.initial;
  refused(o, "is the same file as --initial");
}

// Issue 14, finding 7: --dt-out below the time resolution, or a run of more rows than a file should hold.
TEST_F(Offline, AnOutputPeriodBelowTheResolutionOrTooManyRowsIsRefused) {
  OfflineOptions o = options();
  o.dt_out = 1e-300;
  expect_rejected(o, "--dt-out = 1e-300: must be >= 1e-09 s (the time resolution)");
  o.dt_out = 1e-9;
  expect_rejected(o, "--dt-out = 1e-09: --duration 0.2 s would give 2e+08 rows, more than 10000000");
  o.dt_out = 0.01;
  o.duration = 1e300;
  expect_rejected(o, "more than 10000000");
}

// Issue 14, finding 7: the first-order model needs D > 0; a section without viscosity is refused with the cause.
TEST_F(Offline, TheFirstOrderModelNamesAMissingViscosity) {
  OfflineOptions o = options();
  o.model_path = write("inviscid.pbtxt", test::one_section(0.098, 0.0138, 1, "", test::kThreeTendons, 0.0));
  o.dynamics = Dynamics::first_order;
  expect_rejected(o, "sections[0].material.shear_viscosity = 0: the first-order model (eq. 3, D q_dot - F_drag = f) "
                     "needs D > 0");
  o.dynamics = Dynamics::second_order;  // undamped second-order dynamics are valid (energy conservation tests)
  EXPECT_EQ(run_offline(o).rows, 21);
}

// Issue 14, finding 3: rows whose strain leaves the model's domain are counted and located.
TEST_F(Offline, RowsOutsideTheStrainDomainAreCounted) {
  OfflineOptions o = options();
  o.duration = 0.3;
  EXPECT_EQ(run_offline(o).rows_outside_domain, 0);
  // start bent so far toward T0 that its side is at stretch 1 - 70 * 0.009 = 0.37
  o.initial = write("bent.csv", "q0,q1,q2,q3,q4,q5\n0,0,70,0,0,0\n");
  const OfflineSummary s = run_offline(o);
  EXPECT_GE(s.rows_outside_domain, 1);
  EXPECT_LT(s.rows_outside_domain, s.rows);  // it relaxes back into the domain
  EXPECT_NE(s.first_outside.find("t = 0 s: the path of tendon T0 in piece 0 (section 0) is at stretch 0.37"),
            std::string::npos) << s.first_outside;
  EXPECT_NE(to_json(s).find("\"rows_outside_domain\":\"" + std::to_string(s.rows_outside_domain) + "\""),
            std::string::npos) << to_json(s);
}

// Issue 14, finding 7: bytes of a binary file quoted in an error are escaped, never echoed raw.
TEST_F(Offline, BinaryContentInAnErrorIsEscaped) {
  OfflineOptions o = options();
  o.inputs_path = write("binary.csv", std::string("\x1b[31m\x01\xff\x00zz,T0\n", 14));
  try {
    run_offline(o);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("\\x1b[31m\\x01\\xff\\x00zz"), std::string::npos) << what;
    for (const char c : what) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20) << "a control byte in: " << what;
  }
}

}  // namespace
}  // namespace softloop::sim
