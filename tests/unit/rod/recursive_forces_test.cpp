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
  const int n = m.n_q();
  Eigen::VectorXd Q(n), drag(n);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::VectorXd q = test::random_vector(n, rng, 3.0), q_dot = test::random_vector(n, rng, 5.0);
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
  std::uint32_t seed = 72;
  for (const auto& m : test::force_test_arms()) expect_equal_forces(*m, seed++);
}

}  // namespace
}  // namespace softloop::rod
