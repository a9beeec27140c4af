// Statics by load continuation: equilibria at several load levels up to the largest the shipped configs permit
// (3 N on every tendon), and a large deflection past 90 degrees (10 N, the authors' exploration step), each
// against a fine dynamic run relaxed to rest under the same constant tensions. The first-order model is used for
// the relaxation: its fixed points are exactly the static equilibria and it has no inertia to ring. 10 s at
// rel 1e-10 settle it to rounding (the single section in well under 1 s, its modes decay at ~ E / (3 eta) =
// 120 1/s; the 4-section arm under 1.5-3 N still has a residual of 1e-4 after 2 s, 1e-14 after 8 s).
#include "sim/simulator.hpp"
#include "sim/statics.hpp"

#include "rod/kinematics.hpp"
#include "../rod/test_models.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace softloop::sim {
namespace {

Eigen::VectorXd relaxed(const std::shared_ptr<const rod::RodModel>& m, const Eigen::VectorXd& T, double seconds) {
  Simulator sim(m, {.dynamics = Dynamics::first_order, .method = Method::bdf, .rel_tol = 1e-10, .abs_tol = 1e-12,
                    .max_steps = 10000000});
  sim.set_tensions(T);
  EXPECT_TRUE(sim.advance(seconds).ok());
  return sim.q();
}

// The tip's rotation from the base frame [rad].
double tip_rotation(const rod::RodModel& m, const Eigen::VectorXd& q) {
  const Eigen::Matrix3d R = m.base.topLeftCorner<3, 3>().transpose() * rod::tip_pose(m, q).topLeftCorner<3, 3>();
  return Eigen::AngleAxisd(R).angle();
}

void expect_relaxed_equilibrium(const std::shared_ptr<const rod::RodModel>& m, const Eigen::VectorXd& T,
                                const std::string& what) {
  const StaticsResult r = solve_statics(*m, T);
  ASSERT_TRUE(r.ok) << what << ": " << r.message;
  EXPECT_EQ(r.load_reached, 1.0);
  EXPECT_LT(statics_residual(*m, T, r.q).cwiseAbs().maxCoeff(), 1e-10) << what;
  const Eigen::VectorXd q = relaxed(m, T, 10.0);
  EXPECT_LT((q - r.q).cwiseAbs().maxCoeff(), 1e-7 * r.q.cwiseAbs().maxCoeff()) << what;
}

class Continuation : public ::testing::TestWithParam<const char*> {};

TEST_P(Continuation, EquilibriaUpToTheLargestPermittedTensionsMatchARelaxedDynamicRun) {
  const auto m = rod::load_model(test::config_path(GetParam()));
  const double T_max = m->tendon(0).tension_max;
  for (double level : {0.25, 0.5, 1.0}) {
    Eigen::VectorXd T = Eigen::VectorXd::Zero(m->n_tendons());
    T(0) = level * T_max;
    expect_relaxed_equilibrium(m, T, std::string(GetParam()) + ", T0 = " + std::to_string(T(0)));
  }
  Eigen::VectorXd all(m->n_tendons());
  for (int i = 0; i < m->n_tendons(); ++i) all(i) = m->tendon(i).tension_max;
  expect_relaxed_equilibrium(m, all, std::string(GetParam()) + ", every tendon at its maximum");
}

INSTANTIATE_TEST_SUITE_P(ShippedConfigs, Continuation,
                         ::testing::Values("octopus-1section.pbtxt", "octopus-1section-soft.pbtxt",
                                           "octopus-1section-payload.pbtxt", "octopus-4section-tapered.pbtxt"),
                         [](const auto& info) {
                           std::string n = info.param;
                           n = n.substr(0, n.find('.'));
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(Continuation, TipRotationPastNinetyDegrees) {
  // the reference section with the authors' 10 N exploration step allowed: kappa ~ T d / (E J) = 28.7 1/m
  const std::string text = test::one_section(
      0.098, 0.0138, 1, "",
      std::string(test::kWater) +
          "tendons { offset: 0.009 angle_deg: 0 tension_min: 0 tension_max: 10 }\n"
          "gravity { z: -9.81 }\nbase_orientation { w: 0.7071067811865476 x: -0.7071067811865476 }\n");
  const auto m = rod::parse_model(text, "large");
  Eigen::VectorXd T(1);
  for (double t : {5.0, 10.0}) {
    T << t;
    const StaticsResult r = solve_statics(*m, T);
    ASSERT_TRUE(r.ok) << r.message;
    if (t == 10.0) {
      EXPECT_GT(tip_rotation(*m, r.q), M_PI / 2);
      EXPECT_GT(r.continuation_steps, 0);
    }
    expect_relaxed_equilibrium(m, T, "10 N arm, T = " + std::to_string(t));
  }
}

TEST(Continuation, StartsFromAGuessWhenItConverges) {
  const auto m = rod::load_model(test::config_path("octopus-1section.pbtxt"));
  Eigen::VectorXd T = Eigen::VectorXd::Zero(3);
  T(0) = 2.0;
  const StaticsResult first = solve_statics(*m, T);
  ASSERT_TRUE(first.ok);
  const StaticsResult again = solve_statics(*m, T, first.q);
  ASSERT_TRUE(again.ok);
  EXPECT_EQ(again.continuation_steps, 0);
  EXPECT_LT((again.q - first.q).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Continuation, AFailureNamesTheLoadReached) {
  // 1e6 N on a 98 mm silicone section: the axial strain would pass -1 (the arm turned inside out) long before.
  // (solve_statics takes any tension; a model file with this tension_max is refused on load: rod/strain_domain.hpp.)
  const std::string text = test::one_section(
      0.098, 0.0138, 1, "", "tendons { offset: 0.009 angle_deg: 0 tension_min: 0 tension_max: 10 }\n");
  const auto m = rod::parse_model(text, "absurd");
  Eigen::VectorXd T(1);
  T << 1e6;
  const StaticsResult r = solve_statics(*m, T);
  ASSERT_FALSE(r.ok) << "an equilibrium found even here (residual " << r.residual << ")";
  EXPECT_LT(r.load_reached, 1.0);
  EXPECT_NE(r.message.find("stopped at"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace softloop::sim
