// The analytic dQ/dq of gravity, the tip wrench and drag (rod/force_jacobian.hpp) and dtau/dq
// (rod/tendon.hpp) against central differences of the forces themselves (and Q, dQ/dq_dot of the same pass against
// static_forces and drag_force), at large random strains and rates,
// on the shipped arms and on test arms that exercise what those do not: a tip moment, several pieces per
// section, no water, the linearized tendons.
#include "rod/force_jacobian.hpp"

#include "rod/config.hpp"
#include "rod/dynamics.hpp"
#include "rod/kinematics.hpp"
#include "rod/tendon.hpp"
#include "test_models.hpp"

#include <gtest/gtest.h>

#include <random>

namespace softloop::rod {
namespace {

using test::random_vector;

// Q(q) = F_gravity + F_tip + F_drag(q, q_dot) at fixed q_dot, what the first-order residual holds
Eigen::VectorXd forces(const RodModel& m, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, RodData& data) {
  static_forces(m, q, data);
  Eigen::VectorXd drag(m.n_q());
  drag_force(m, data, q_dot, drag, nullptr);
  return data.F_gravity + data.F_tip + drag;
}

void expect_force_jacobian(const RodModel& m, std::uint32_t seed) {
  RodData data(m);
  ForceJacobianData work(m);
  std::mt19937 rng(seed);
  const int n = m.n_q();
  Eigen::MatrixXd dQ(n, n), dQ_dv(n, n), dF_dv(n, n);
  Eigen::VectorXd Q(n), drag(n);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = random_vector(n, rng, 3.0), q_dot = random_vector(n, rng, 5.0);
    static_forces(m, q, data);  // the kinematics at q (and F_gravity, F_tip)
    force_jacobian(m, q, q_dot, data, work, Q, dQ, dQ_dv);
    // Q and dQ/dq_dot against static_forces and drag_force at the same state
    drag_force(m, data, q_dot, drag, &dF_dv);
    const Eigen::VectorXd Q_ref = data.F_gravity + data.F_tip + drag;
    EXPECT_LT((Q - Q_ref).cwiseAbs().maxCoeff(), 1e-12 * Q_ref.cwiseAbs().maxCoeff()) << m.name;
    EXPECT_LT((dQ_dv - dF_dv).cwiseAbs().maxCoeff(), 1e-12 * (1e-300 + dF_dv.cwiseAbs().maxCoeff())) << m.name;
    Eigen::MatrixXd ref(n, n);
    for (int c = 0; c < n; ++c) {
      const double h = 1e-6;
      Eigen::VectorXd qp = q, qm = q;
      qp(c) += h;
      qm(c) -= h;
      ref.col(c) = (forces(m, qp, q_dot, data) - forces(m, qm, q_dot, data)) / (2 * h);
    }
    EXPECT_LT((dQ - ref).cwiseAbs().maxCoeff(), 1e-7 * ref.cwiseAbs().maxCoeff()) << m.name << " trial " << trial;
  }
}

class ForceJacobian : public ::testing::TestWithParam<const char*> {};

TEST_P(ForceJacobian, MatchesCentralDifferencesOnAShippedArm) {
  expect_force_jacobian(*load_model(test::config_path(GetParam())), 61);
}

INSTANTIATE_TEST_SUITE_P(ReferenceArms, ForceJacobian,
                         ::testing::Values("octopus-1section.pbtxt", "octopus-1section-payload.pbtxt",
                                           "octopus-4section-tapered.pbtxt", "octopus-4section-cylindrical.pbtxt"));

TEST(ForceJacobianTestArms, MatchesCentralDifferencesWithATipWrenchSeveralPiecesAStrainMaskAndNoWater) {
  std::uint32_t seed = 62;
  for (const auto& m : test::force_test_arms()) expect_force_jacobian(*m, seed++);
}

TEST(TendonJacobian, MatchesCentralDifferencesInBothTendonForms) {
  for (const char* form : {"EXACT", "LINEARIZED"}) {
    const auto m = parse_model(test::one_section(0.098, 0.0138, 3, "", std::string(test::kThreeTendons) +
                                                                        "tendon_model: " + form + "\n"),
                               form);
    std::mt19937 rng(64);
    const int n = m->n_q();
    const Eigen::VectorXd q = random_vector(n, rng, 2.0);
    Eigen::VectorXd T(3);
    T << 1.5, 0.3, 2.0;
    Eigen::MatrixXd dtau(n, n), ref(n, n);
    tendon_jacobian(*m, q, T, dtau);
    Eigen::VectorXd tp(n), tm(n);
    for (int c = 0; c < n; ++c) {
      Eigen::VectorXd qp = q, qm = q;
      qp(c) += 1e-6;
      qm(c) -= 1e-6;
      tendon_forces(*m, qp, T, tp);
      tendon_forces(*m, qm, T, tm);
      ref.col(c) = (tp - tm) / 2e-6;
    }
    EXPECT_LT((dtau - ref).cwiseAbs().maxCoeff(), 1e-7 * (1e-12 + ref.cwiseAbs().maxCoeff())) << form;
    if (std::string(form) == "EXACT") {
      EXPECT_GT(ref.cwiseAbs().maxCoeff(), 1e-3);
    }
  }
}

}  // namespace
}  // namespace softloop::rod
