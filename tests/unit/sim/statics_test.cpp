// Statics against known answers: the exact tendon arc on one piece, and the
// small-tip-load deflection of a cantilever of N equal PCS pieces.
#include "sim/statics.hpp"

#include "rod/kinematics.hpp"
#include "../rod/test_models.hpp"
#include "record.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace softloop::sim {
namespace {

class ConstantCurvature : public ::testing::TestWithParam<const char*> {};

TEST_P(ConstantCurvature, TendonGivesTheExactArc) {
  // One piece, no gravity, no water, one tendon at d = 9 mm on +y: kappa = T d / (E J), nu_x - 1 = -T / (E A)
  const std::string text = test::one_section(0.098, 0.0138, 1, "",
                                             "tendons { offset: 0.009 angle_deg: 0 tension_min: 0 tension_max: 3 }\n"
                                             "tendon_model: " + std::string(GetParam()) + "\n");
  const auto m = rod::parse_model(text, "arc");
  const double E = 110e3, R = 0.0138, J = M_PI * std::pow(R, 4) / 4, A = M_PI * R * R, d = 0.009;
  for (double T : {0.1, 1.0, 3.0}) {
    Eigen::VectorXd tension(1);
    tension << T;
    const StaticsResult r = solve_statics(*m, tension);
    ASSERT_TRUE(r.ok) << r.message;
    const double kappa = T * d / (E * J), axial = -T / (E * A);
    EXPECT_NEAR(r.q(2), kappa, 1e-9 * kappa) << "T = " << T;
    EXPECT_NEAR(r.q(3), axial, 1e-9 * std::abs(axial)) << "T = " << T;
    for (int i : {0, 1, 4, 5}) EXPECT_NEAR(r.q(i), 0.0, 1e-12 * kappa) << "strain " << i;
    if (T == 1.0) {
      // the README's kappa = 2.872 1/m at 1 N, from the solver on the parsed model (not the test's own formula)
      EXPECT_NEAR(r.q(2), 2.872, 5e-4);
      test::record(std::string("kappa_1N_") + GetParam(), r.q(2));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(TendonForms, ConstantCurvature, ::testing::Values("EXACT", "LINEARIZED"));

TEST(TipLoad, CantileverDeflectionOfNPieces) {
  // Bending only (Kirchhoff: angular strains), small tip force F along +y:
  // deflection = F L^3 / (3 E J) (1 - 1 / (4 N^2))
  const double L = 0.098, R = 0.0138, E = 110e3, J = M_PI * std::pow(R, 4) / 4, F = 1e-5;
  for (int N : {1, 2, 3, 4, 8}) {
    const auto m = rod::parse_model(
        test::one_section(L, R, N, "strains: [KAPPA_X, KAPPA_Y, KAPPA_Z]", "tip_force { y: " + std::to_string(F) + " }\n"),
        "cantilever");
    const StaticsResult r = solve_statics(*m, Eigen::VectorXd());
    ASSERT_TRUE(r.ok) << r.message;
    const double expected = F * L * L * L / (3 * E * J) * (1 - 1.0 / (4.0 * N * N));
    const double got = rod::tip_pose(*m, r.q)(1, 3);
    // geometric nonlinearity is O((deflection / L)^2) ~ 1e-10 here
    EXPECT_NEAR(got, expected, 1e-7 * expected) << "N = " << N;
  }
}

TEST(Statics, UnloadedArmSagsTowardTheFirstTendonUnderGravity) {
  const auto m = rod::load_model(test::config_path("octopus-1section.pbtxt"));
  const StaticsResult r = solve_statics(*m, Eigen::VectorXd::Zero(3));
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_GT(r.q(2), 0.0);  // kappa_z > 0: curving toward body +y, the side of T0 (down)
  EXPECT_LT(rod::tip_pose(*m, r.q)(2, 3), 0.0);  // the tip below the base in the world (z up)
  EXPECT_LT(statics_residual(*m, Eigen::VectorXd::Zero(3), r.q).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Statics, LargeTensionsOnTheFourSectionArm) {
  const auto m = rod::load_model(test::config_path("octopus-4section-tapered.pbtxt"));
  Eigen::VectorXd T(3);
  T << 3.0, 0.0, 3.0;
  const StaticsResult r = solve_statics(*m, T);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LT(statics_residual(*m, T, r.q).cwiseAbs().maxCoeff(), 1e-10);
}

}  // namespace
}  // namespace softloop::sim
