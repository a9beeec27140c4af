// The recursive Q = F_gravity + F_tip + F_drag (rod/recursive_forces.hpp) equals the Jacobian-based static_forces +
// drag_force (rod/dynamics.hpp) to rounding, at large random strains and rates, on the shipped arms and on test
// arms with a tip wrench, several pieces per section, a strain mask and no water.
#include "rod/recursive_forces.hpp"

#include "rod/config.hpp"
#include "rod/dynamics.hpp"
#include "test_models.hpp"

#include <gtest/gtest.h>

#include <random>

namespace softloop::rod {
namespace {

void expect_equal_forces(const RodModel& m, std::uint32_t seed) {
  RodData data(m);
  RecursiveForceData work(m);
  std::mt19937 rng(seed);
  std::normal_distribution<double> d(0.0, 1.0);
  const int n = m.n_q();
  Eigen::VectorXd Q(n), drag(n);
  for (int trial = 0; trial < 4; ++trial) {
    Eigen::VectorXd q(n), q_dot(n);
    for (int i = 0; i < n; ++i) {
      q(i) = 3.0 * d(rng);
      q_dot(i) = 5.0 * d(rng);
    }
    recursive_forces(m, q, q_dot, work, Q);
    static_forces(m, q, data);
    drag_force(m, data, q_dot, drag, nullptr);
    const Eigen::VectorXd ref = data.F_gravity + data.F_tip + drag;
    EXPECT_LT((Q - ref).cwiseAbs().maxCoeff(), 1e-12 * ref.cwiseAbs().maxCoeff()) << m.name << " trial " << trial;
  }
}

class RecursiveForces : public ::testing::TestWithParam<const char*> {};

TEST_P(RecursiveForces, EqualTheJacobianFormOnAShippedArm) {
  expect_equal_forces(*load_model(test::config_path(GetParam())), 71);
}

INSTANTIATE_TEST_SUITE_P(ReferenceArms, RecursiveForces,
                         ::testing::Values("octopus-1section.pbtxt", "octopus-1section-payload.pbtxt",
                                           "octopus-4section-tapered.pbtxt", "octopus-4section-cylindrical.pbtxt"));

TEST(RecursiveForcesTestArms, EqualTheJacobianFormWithATipWrenchSeveralPiecesAStrainMaskAndNoWater) {
  const std::string gravity = "gravity { x: 0 y: 0 z: -9.81 }\nbase_orientation { w: 0.7071067811865476 x: 0 y: 0.7071067811865476 z: 0 }\n";
  const std::string tip = "tip_force { x: 0.01 y: -0.02 z: 0.03 }\ntip_moment { x: 0.001 y: 0.002 z: -0.001 }\n";
  expect_equal_forces(*parse_model(test::one_section(0.2, 0.01, 3, "", std::string(test::kWater) + gravity + tip + "quadrature_points: 4\n"), "water"), 72);
  expect_equal_forces(*parse_model(test::one_section(0.2, 0.01, 2, "strains: [KAPPA_Y, KAPPA_Z, NU_X]", std::string(test::kWater) + gravity + tip), "mask"), 73);
  expect_equal_forces(*parse_model(test::one_section(0.2, 0.01, 2, "", gravity + tip), "vacuum"), 74);
}

}  // namespace
}  // namespace softloop::rod
