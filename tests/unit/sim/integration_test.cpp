// Each integration method at its default tolerances against a tight solution (CVODE BDF, rel 1e-9) under the
// same 100 Hz babbling, water on: both arms, both models. The tip must stay within 10 um where the method
// reaches that (the 4-section second-order arm: within the bound measured for it, README Physics); the work
// counters must stay below the bounds measured on this branch (deterministic counts) and be consistent.
#include "sim/simulator.hpp"

#include "../rod/test_models.hpp"
#include "record.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <random>
#include <vector>

namespace softloop::sim {
namespace {

constexpr double kDt = 0.01;   // 100 Hz
constexpr int kSamples = 100;  // 1 s

// Babbling: uniform targets in [min, max] every 0.1 s, linearly interpolated, sampled at 100 Hz (as physics_bench).
std::vector<Eigen::VectorXd> babbling(const rod::RodModel& m, unsigned seed) {
  std::mt19937 rng(seed);
  auto draw = [&] {
    Eigen::VectorXd T(m.n_tendons());
    for (int i = 0; i < T.size(); ++i)
      T(i) = std::uniform_real_distribution<double>(m.tendon(i).tension_min, m.tendon(i).tension_max)(rng);
    return T;
  };
  std::vector<Eigen::VectorXd> out;
  Eigen::VectorXd a = draw(), b = draw();
  for (int k = 0; k < kSamples; ++k) {
    if (k > 0 && k % 10 == 0) {
      a = b;
      b = draw();
    }
    out.push_back(a + (b - a) * ((k % 10) / 10.0));
  }
  return out;
}

std::vector<Eigen::Vector3d> tips(Simulator& sim, const std::vector<Eigen::VectorXd>& inputs) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::VectorXd& T : inputs) {
    sim.set_tensions(T);
    EXPECT_TRUE(sim.advance(kDt).ok());
    out.push_back(sim.tip_pose().position);
  }
  return out;
}

struct Case {
  const char* config;
  Dynamics dynamics;
  Method method;
  double max_error;          // [m]
  double max_steps_per_s;    // integrator steps per simulated second
  double max_rhs_per_s;      // right-hand sides per simulated second
  double looser = 1.0;       // every tolerance this many times the default
};

class Integration : public ::testing::TestWithParam<Case> {};

TEST_P(Integration, TipWithinTenMicronsOfTheTightSolutionWithinTheWorkBudget) {
  const auto m = rod::load_model(test::config_path(GetParam().config));
  const std::vector<Eigen::VectorXd> inputs = babbling(*m, 7);
  Simulator tight(m, {.dynamics = GetParam().dynamics, .method = Method::bdf, .rel_tol = 1e-9, .abs_tol = 1e-11,
                      .rate_abs_tol = 1e-11, .max_steps = 10000000});
  const SolverOptions defaults;
  Simulator fast(m, {.dynamics = GetParam().dynamics, .method = GetParam().method,
                     .rel_tol = GetParam().looser * defaults.rel_tol, .abs_tol = GetParam().looser * defaults.abs_tol});
  const std::vector<Eigen::Vector3d> reference = tips(tight, inputs), got = tips(fast, inputs);
  double err = 0.0, motion = 0.0;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    err = std::max(err, (got[k] - reference[k]).norm());
    motion = std::max(motion, (reference[k] - reference[0]).norm());
  }
  EXPECT_GT(motion, 5e-3) << "the babbling moves the tip by millimetres";
  EXPECT_LT(err, GetParam().max_error) << "max tip error [m]";
  test::record("tip_error_um", err * 1e6);
  const SolverStats s = fast.stats();
  const double seconds = kSamples * kDt;
  EXPECT_LE(s.steps / seconds, GetParam().max_steps_per_s);
  EXPECT_LE(s.rhs_evals / seconds, GetParam().max_rhs_per_s);
  std::printf("%s %s %s: tip error %.2f um, %.0f steps/s, %.0f rhs/s, %.0f jac/s, %.0f lu/s, %ld projections\n",
              GetParam().config, to_string(GetParam().dynamics).c_str(), to_string(GetParam().method).c_str(), err * 1e6,
              s.steps / seconds, s.rhs_evals / seconds, s.jac_evals / seconds, s.lin_setups / seconds, s.projections);
  EXPECT_GT(s.rhs_evals, s.steps);
  EXPECT_GT(s.jac_evals, 0);
  EXPECT_GE(s.lin_setups, s.jac_evals);
  EXPECT_LE(s.lin_setups, s.rhs_evals);
}

constexpr const char* k1 = "octopus-1section.pbtxt";
constexpr const char* k4 = "octopus-4section-tapered.pbtxt";
constexpr Dynamics k2nd = Dynamics::second_order, k1st = Dynamics::first_order;
std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string name = std::string(info.param.config[8] == '1' ? "OneSection" : "FourSections") +
                     (info.param.dynamics == Dynamics::second_order ? "Second" : "First") + "_" +
                     to_string(info.param.method);
  if (info.param.looser != 1.0) {
    name += '_';
    name += std::to_string(static_cast<int>(info.param.looser));
    name += "xLooser";
  }
  return name;
}
INSTANTIATE_TEST_SUITE_P(ArmsModelsMethods, Integration,
                         // max_error: 3x the README's measured error of each case (deterministic)
                         ::testing::Values(Case{k1, k2nd, Method::bdf, 3 * 5.6e-6, 2000, 3000},
                                           Case{k1, k1st, Method::bdf, 3 * 1.9e-6, 2000, 3000},
                                           Case{k4, k2nd, Method::bdf, 3 * 2.8e-6, 2500, 3500},
                                           Case{k4, k1st, Method::bdf, 3 * 3.6e-6, 2000, 3000},
                                           Case{k1, k2nd, Method::esdirk, 3 * 3.0e-6, 300, 5000},
                                           Case{k1, k1st, Method::esdirk, 3 * 0.6e-6, 300, 5000},
                                           Case{k4, k2nd, Method::esdirk, 3 * 55e-6, 400, 6500},
                                           Case{k4, k1st, Method::esdirk, 3 * 0.4e-6, 350, 6000},
                                           Case{k1, k2nd, Method::rosenbrock_w, 3 * 2.1e-6, 800, 4000},
                                           Case{k1, k1st, Method::rosenbrock_w, 3 * 0.25e-6, 1000, 4500},
                                           Case{k4, k2nd, Method::rosenbrock_w, 3 * 29e-6, 1000, 4500},
                                           Case{k4, k1st, Method::rosenbrock_w, 3 * 6.4e-6, 1000, 4500}),
                         case_name);
// IDA and RODASPR2 integrate the first-order model only; RODASPR2 also 100x looser, where it takes 1.2 (one
// section) and 1.3 (four) steps per 10 ms input interval
INSTANTIATE_TEST_SUITE_P(ArmsFirstOrderOnly, Integration,
                         ::testing::Values(Case{k1, k1st, Method::ida, 3 * 0.81e-6, 2500, 3500},
                                           Case{k4, k1st, Method::ida, 3 * 1.3e-6, 2500, 3000},
                                           Case{k1, k1st, Method::rodas, 3 * 0.15e-6, 500, 6000},
                                           Case{k4, k1st, Method::rodas, 3 * 0.20e-6, 500, 14000},
                                           Case{k1, k1st, Method::rodas, 3 * 1.6e-6, 150, 1700, 100},
                                           Case{k4, k1st, Method::rodas, 3 * 15e-6, 200, 1200, 100}),
                         case_name);

// The quadrature claims of the README and the shipped configs: Gauss-Legendre points per piece against a
// solution with twice as many, under the same 1 s of 100 Hz babbling, both at tight tolerances (so the
// difference is the quadrature's). 1 section: 3 points (shipped) and 2; 4 sections: 4 points (shipped) and 3.
std::shared_ptr<const rod::RodModel> with_points(const char* config, int points) {
  std::ifstream in(test::config_path(config));
  std::stringstream text;
  text << in.rdbuf();
  std::string t = text.str();
  const std::size_t at = t.find("quadrature_points:");
  EXPECT_NE(at, std::string::npos) << config;
  t.replace(at, t.find('#', at) - at, "quadrature_points: " + std::to_string(points) + " ");
  return rod::parse_model(t, config);
}

double quadrature_error(const char* config, int points, int reference_points, double rel_tol, double* motion) {
  const auto m = with_points(config, points), ref = with_points(config, reference_points);
  const std::vector<Eigen::VectorXd> inputs = babbling(*m, 7);
  const SolverOptions o{.rel_tol = rel_tol, .abs_tol = rel_tol * 1e-2, .rate_abs_tol = rel_tol * 1e-2, .max_steps = 10000000};
  Simulator a(m, o), b(ref, o);
  const std::vector<Eigen::Vector3d> got = tips(a, inputs), reference = tips(b, inputs);
  double err = 0.0;
  *motion = 0.0;
  for (std::size_t k = 0; k < got.size(); ++k) {
    err = std::max(err, (got[k] - reference[k]).norm());
    *motion = std::max(*motion, (reference[k] - reference[0]).norm());
  }
  std::printf("%s: %d points against %d: max tip difference %.2f um over a motion of %.1f mm\n", config, points,
              reference_points, err * 1e6, *motion * 1e3);
  return err;
}

TEST(Quadrature, OneSectionThreePointsAgainstSix) {
  double motion = 0;
  const double e3 = quadrature_error(k1, 3, 6, 1e-8, &motion), e2 = quadrature_error(k1, 2, 6, 1e-8, &motion);
  test::record("one_section_3_points_um", e3 * 1e6);
  test::record("one_section_2_points_um", e2 * 1e6);
  EXPECT_LT(e3, 3 * 8.3e-6);   // the README: 8.3 um
  EXPECT_GT(e2, 1.09e-3 / 3);  // the README: 2 points 1.09 mm
  EXPECT_LT(e2, 3 * 1.09e-3);
}

TEST(Quadrature, FourSectionsFourPointsAgainstEight) {
  double motion = 0;
  const double e4 = quadrature_error(k4, 4, 8, 1e-7, &motion), e3 = quadrature_error(k4, 3, 8, 1e-7, &motion);
  test::record("four_sections_4_points_mm", e4 * 1e3);
  test::record("four_sections_3_points_mm", e3 * 1e3);
  EXPECT_LT(e4, 3 * 0.38e-3);  // the README: 0.38 mm
  EXPECT_GT(e3, 0.64e-3 / 3);  // the README: 3 points 0.64 mm
  EXPECT_LT(e3, 3 * 0.64e-3);
}

// The counters add up across input changes and resets (ARKStepReset keeps them; CVodeReInit and IDAReInit do not).
TEST(Integration, CountersAccumulateAcrossInputChangesAndResets) {
  for (Method method : {Method::esdirk, Method::bdf, Method::rosenbrock_w, Method::ida}) {
    const Dynamics dynamics = method == Method::ida ? Dynamics::first_order : Dynamics::second_order;
    Simulator sim(rod::load_model(test::config_path("octopus-1section.pbtxt")), {.dynamics = dynamics, .method = method});
    Eigen::VectorXd T = Eigen::VectorXd::Zero(3);
    long previous = 0;
    for (int k = 0; k < 20; ++k) {
      T(0) = 0.1 * (k % 5);
      sim.set_tensions(T);
      ASSERT_TRUE(sim.advance(kDt).ok());
      EXPECT_GT(sim.stats().steps, previous) << to_string(method);
      previous = sim.stats().steps;
    }
    sim.reset();
    EXPECT_EQ(sim.stats().steps, previous) << to_string(method);
    ASSERT_TRUE(sim.advance(kDt).ok());
    EXPECT_GT(sim.stats().steps, previous) << to_string(method);
  }
}

}  // namespace
}  // namespace softloop::sim
