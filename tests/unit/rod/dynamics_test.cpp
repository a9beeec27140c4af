// Structure of the equations of motion: M symmetric positive definite; M_dot - 2C skew-symmetric with a
// finite-difference M_dot; C q_dot equal to the vector the right-hand side uses; tendon and gravity forces
// against finite differences of the cable length and the potential; the per-piece sums of M and the forces
// against the point-by-point sums.
#include "rod/dynamics.hpp"

#include "lie/exp.hpp"
#include "rod/energy.hpp"
#include "rod/kinematics.hpp"
#include "rod/tendon.hpp"
#include "test_models.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <random>

namespace softloop::rod {
namespace {

using test::random_vector;

class Structure : public ::testing::TestWithParam<const char*> {};

TEST_P(Structure, MassMatrixIsSymmetricPositiveDefinite) {
  const auto m = load_model(test::config_path(GetParam()));
  RodData data(*m);
  std::mt19937 rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = random_vector(m->n_q(), rng, 2.0), q_dot = random_vector(m->n_q(), rng, 5.0);
    dynamics(*m, q, q_dot, data);
    EXPECT_LT((data.M - data.M.transpose()).cwiseAbs().maxCoeff(), 1e-14 * data.M.cwiseAbs().maxCoeff());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(data.M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

TEST_P(Structure, MdotMinusTwoCIsSkewSymmetric) {
  const auto m = load_model(test::config_path(GetParam()));
  RodData data(*m), data_p(*m), data_m(*m);
  std::mt19937 rng(22);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = random_vector(m->n_q(), rng, 2.0), q_dot = random_vector(m->n_q(), rng, 5.0);
    const double h = 1e-6;
    dynamics(*m, q + h * q_dot, q_dot, data_p);
    dynamics(*m, q - h * q_dot, q_dot, data_m);
    const Eigen::MatrixXd M_dot = (data_p.M - data_m.M) / (2 * h);
    dynamics(*m, q, q_dot, data, true);
    const Eigen::MatrixXd S = M_dot - 2.0 * data.C;
    const double scale = M_dot.cwiseAbs().maxCoeff() + data.C.cwiseAbs().maxCoeff();
    EXPECT_LT((S + S.transpose()).cwiseAbs().maxCoeff(), 1e-7 * scale) << "trial " << trial;
    // only C q_dot enters the dynamics: the matrix agrees with the vector
    EXPECT_LT((data.C * q_dot - data.coriolis).cwiseAbs().maxCoeff(), 1e-10 * (1 + data.coriolis.cwiseAbs().maxCoeff()));
  }
}

TEST_P(Structure, GravityIsMinusTheGradientOfItsPotential) {
  const auto m = load_model(test::config_path(GetParam()));
  RodData data(*m);
  std::mt19937 rng(23);
  const Eigen::VectorXd q = random_vector(m->n_q(), rng, 1.0), zero = Eigen::VectorXd::Zero(m->n_q());
  static_forces(*m, q, data);
  const Eigen::VectorXd F = data.F_gravity;
  for (int i = 0; i < m->n_q(); ++i) {
    const double h = 1e-6;
    Eigen::VectorXd qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    const double dV = (energy(*m, qp, zero, data).gravity - energy(*m, qm, zero, data).gravity) / (2 * h);
    EXPECT_NEAR(F(i), -dV, 1e-8 * (1 + F.cwiseAbs().maxCoeff()));
  }
}

// dynamics() folds the points' base columns into one product per piece (J = [Ad^-1_h J_b | E]); the sums
// point by point with the full Jacobians are the reference.
TEST_P(Structure, PieceSumsEqualThePointByPointSums) {
  const auto m = load_model(test::config_path(GetParam()));
  RodData data(*m), full(*m);
  std::mt19937 rng(27);
  const int n = m->n_q();
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = random_vector(n, rng, 2.0), q_dot = random_vector(n, rng, 5.0);
    dynamics(*m, q, q_dot, data);
    forward_kinematics(*m, q, q_dot, full);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd coriolis = Eigen::VectorXd::Zero(n), F_gravity = coriolis, F_drag = coriolis;
    std::size_t k = 0;
    for (const Piece& piece : m->pieces) {
      for (const QuadraturePoint& qp : piece.points) {
        const FrameState& f = full.points[k++];
        M += qp.weight * f.J.transpose() * qp.inertia.asDiagonal() * f.J;  // (14a)
        const Vector6 mu = qp.inertia.cwiseProduct(f.eta);
        coriolis += qp.weight * f.J.transpose() *
                    (qp.inertia.cwiseProduct(f.J_dot_q_dot) + lie::coad_apply<double>(f.eta, mu));  // (14b)
        Vector6 W = Vector6::Zero();
        W.segment<3>(lie::kLinear) = qp.buoyant_mass * (f.g.topLeftCorner<3, 3>().transpose() * m->gravity);
        F_gravity += qp.weight * f.J.transpose() * W;  // (14f)
        const Eigen::Vector3d v = f.eta.segment<3>(lie::kLinear);
        W.segment<3>(lie::kLinear) = -(qp.drag.array() * v.array().abs() * v.array()).matrix();
        F_drag += qp.weight * f.J.transpose() * W;  // (14f)
      }
    }
    EXPECT_LT((data.M - M).cwiseAbs().maxCoeff(), 1e-13 * M.cwiseAbs().maxCoeff());
    EXPECT_LT((data.coriolis - coriolis).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + coriolis.cwiseAbs().maxCoeff()));
    EXPECT_LT((data.F_gravity - F_gravity).cwiseAbs().maxCoeff(), 1e-13 * F_gravity.cwiseAbs().maxCoeff());
    EXPECT_LT((data.F_drag - F_drag).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + F_drag.cwiseAbs().maxCoeff()));
  }
}

INSTANTIATE_TEST_SUITE_P(ReferenceArms, Structure,
                         ::testing::Values("octopus-1section.pbtxt", "octopus-4section-tapered.pbtxt",
                                           "octopus-4section-cylindrical.pbtxt"));

TEST(Tendon, ExactFormIsMinusTensionTimesCableLengthGradient) {
  // cable length l(q) = sum_j L_j |nu_j + k_j x d|
  const auto m = load_model(test::config_path("octopus-4section-cylindrical.pbtxt"));
  std::mt19937 rng(24);
  const Eigen::VectorXd q = random_vector(m->n_q(), rng, 1.0);
  Eigen::VectorXd T(3);
  T << 1.0, 0.0, 0.0;
  Eigen::VectorXd tau(m->n_q());
  tendon_forces(*m, q, T, tau);
  auto length = [&](const Eigen::VectorXd& qq) {
    double l = 0.0;
    for (const auto& p : m->pieces)
      if (!p.tendons.empty()) {
        const Vector6 xi = piece_strain(p, qq);
        l += p.length * (xi.segment<3>(3) + xi.segment<3>(0).cross(m->tendon(0).d)).norm();
      }
    return l;
  };
  for (int i = 0; i < m->n_q(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp(i) += 1e-6;
    qm(i) -= 1e-6;
    EXPECT_NEAR(tau(i), -(length(qp) - length(qm)) / 2e-6, 1e-9);
  }
}

TEST(Tendon, PullingBendsTowardTheTendon) {
  // tendon at +y on the straight arm: tau on kappa_z is +T L d (curving toward +y), on nu_x is -T L
  const auto m = load_model(test::config_path("octopus-1section.pbtxt"));
  Eigen::VectorXd tau(6), T(3);
  T << 1.0, 0.0, 0.0;
  tendon_forces(*m, Eigen::VectorXd::Zero(6), T, tau);
  EXPECT_NEAR(tau(2), 0.098 * 0.009, 1e-15);
  EXPECT_NEAR(tau(3), -0.098, 1e-15);
  EXPECT_NEAR(tau(1), 0.0, 1e-18);
  T << 0.0, 1.0, 0.0;  // +z: bends toward +z, i.e. kappa_y < 0
  tendon_forces(*m, Eigen::VectorXd::Zero(6), T, tau);
  EXPECT_NEAR(tau(1), -0.098 * 0.009, 1e-15);
}

TEST(Drag, OpposesMotionAndMatchesItsJacobian) {
  const auto m = load_model(test::config_path("octopus-4section-tapered.pbtxt"));
  RodData data(*m);
  std::mt19937 rng(25);
  const Eigen::VectorXd q = random_vector(m->n_q(), rng, 1.0), q_dot = random_vector(m->n_q(), rng, 3.0);
  dynamics(*m, q, q_dot, data);
  EXPECT_LT(q_dot.dot(data.F_drag), 0.0);
  Eigen::VectorXd F(m->n_q()), Fp(m->n_q()), Fm(m->n_q());
  Eigen::MatrixXd dF(m->n_q(), m->n_q());
  double P = 0.0, Pp = 0.0, Pm = 0.0;
  drag_force(*m, data, q_dot, F, &dF, &P);
  EXPECT_LT((F - data.F_drag).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_GT(P, 0.0);
  for (int i = 0; i < m->n_q(); ++i) {
    Eigen::VectorXd vp = q_dot, vm = q_dot;
    vp(i) += 1e-6;
    vm(i) -= 1e-6;
    drag_force(*m, data, vp, Fp, nullptr, &Pp);
    drag_force(*m, data, vm, Fm, nullptr, &Pm);
    EXPECT_LT(((Fp - Fm) / 2e-6 - dF.col(i)).cwiseAbs().maxCoeff(), 1e-6 * (1 + dF.cwiseAbs().maxCoeff()));
    EXPECT_NEAR(-(Pp - Pm) / 2e-6, F(i), 1e-6 * (1 + F.cwiseAbs().maxCoeff()));  // F_drag = -dP/dq_dot
  }
}

}  // namespace
}  // namespace softloop::rod
