// The default integration (ARKODE ESDIRK, a stop time at every 10 ms input change, its step size kept across
// the change) against a tight solution (CVODE BDF, rel 1e-9) under the same 100 Hz babbling, water on: both
// arms, both models. The tip must stay within 10 um; the work counters must stay within the budget
// (<= 300 steps and <= 600 right-hand sides per simulated second), and be consistent.
#include "sim/simulator.hpp"

#include "../rod/test_models.hpp"

#include <gtest/gtest.h>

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
};

class Integration : public ::testing::TestWithParam<Case> {};

TEST_P(Integration, TipWithinTenMicronsOfTheTightSolutionWithinTheWorkBudget) {
  const auto m = rod::load_model(test::config_path(GetParam().config));
  const std::vector<Eigen::VectorXd> inputs = babbling(*m, 7);
  Simulator tight(m, {.dynamics = GetParam().dynamics, .method = Method::bdf, .rel_tol = 1e-9, .abs_tol = 1e-11,
                      .rate_abs_tol = 1e-11, .max_steps = 10000000});
  Simulator fast(m, {.dynamics = GetParam().dynamics});
  ASSERT_EQ(fast.options().method, Method::esdirk);
  const std::vector<Eigen::Vector3d> reference = tips(tight, inputs), got = tips(fast, inputs);
  double err = 0.0, motion = 0.0;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    err = std::max(err, (got[k] - reference[k]).norm());
    motion = std::max(motion, (reference[k] - reference[0]).norm());
  }
  EXPECT_GT(motion, 5e-3) << "the babbling moves the tip by millimetres";
  EXPECT_LT(err, 10e-6) << "max tip error [m]";
  const SolverStats s = fast.stats();
  const double seconds = kSamples * kDt;
  EXPECT_LE(s.steps / seconds, 300.0);
  EXPECT_LE(s.rhs_evals / seconds, 600.0);
  EXPECT_GT(s.rhs_evals, s.steps);
  EXPECT_GT(s.jac_evals, 0);
  EXPECT_GE(s.lin_setups, s.jac_evals);
  EXPECT_LE(s.lin_setups, s.steps);
}

INSTANTIATE_TEST_SUITE_P(ArmsAndModels, Integration,
                         ::testing::Values(Case{"octopus-1section.pbtxt", Dynamics::second_order},
                                           Case{"octopus-1section.pbtxt", Dynamics::first_order},
                                           Case{"octopus-4section-tapered.pbtxt", Dynamics::second_order},
                                           Case{"octopus-4section-tapered.pbtxt", Dynamics::first_order}),
                         [](const auto& info) {
                           return std::string(info.param.config[8] == '1' ? "OneSection" : "FourSections") +
                                  (info.param.dynamics == Dynamics::second_order ? "Second" : "First");
                         });

// The counters add up across input changes and resets (ARKStepReset keeps them; CVodeReInit does not).
TEST(Integration, CountersAccumulateAcrossInputChangesAndResets) {
  for (Method method : {Method::esdirk, Method::bdf}) {
    Simulator sim(rod::load_model(test::config_path("octopus-1section.pbtxt")), {.method = method});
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
