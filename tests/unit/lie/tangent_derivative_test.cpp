// The derivatives of T(Gamma) v and T(Gamma)^T mu in Gamma against complex-step differentiation of T itself
// (exact to rounding), on both sides of the Taylor/closed-form switch.
#include "lie/tangent_derivative.hpp"

#include <gtest/gtest.h>

#include <complex>
#include <random>

namespace softloop::lie {
namespace {

using cd = std::complex<double>;

Twist random_vector6(std::mt19937& rng, double angular, double linear) {
  std::normal_distribution<double> n(0.0, 1.0);
  Twist x;
  for (int i = 0; i < 3; ++i) x(i) = angular * n(rng);
  for (int i = 3; i < 6; ++i) x(i) = linear * n(rng);
  return x;
}

// column m of d(T(Gamma) v)/dGamma (transposed: of T^T v) by the complex step Gamma + i h e_m
Matrix6d complex_step(const Twist& Gamma, const Twist& v, bool transposed) {
  const double h = 1e-30;
  Matrix6d D;
  for (int m = 0; m < 6; ++m) {
    Vector6<cd> G = Gamma.cast<cd>();
    G(m) += cd(0.0, h);
    const Matrix6<cd> T_c = T<cd>(G);
    const Vector6<cd> r = transposed ? Vector6<cd>(T_c.transpose() * v.cast<cd>()) : Vector6<cd>(T_c * v.cast<cd>());
    D.col(m) = r.imag() / h;
  }
  return D;
}

TEST(TangentDerivative, MatchesTheComplexStepOfT) {
  std::mt19937 rng(41);
  for (double theta : {0.0, 1e-4, 0.1, 0.49, 0.51, 1.0, 2.5, 6.0}) {
    for (int trial = 0; trial < 4; ++trial) {
      Twist Gamma = random_vector6(rng, 1.0, 0.7);
      if (theta == 0.0) Gamma.head<3>().setZero(); else Gamma.head<3>() *= theta / Gamma.head<3>().norm();
      const Twist v = random_vector6(rng, 1.0, 1.0), mu = random_vector6(rng, 1.0, 1.0);
      const TangentCoefficients tc = tangent_coefficients_with_slopes(Gamma);
      const Matrix6d D = T_apply_derivative(tc, Gamma, v), Dt = T_transpose_apply_derivative(tc, Gamma, mu);
      const Matrix6d D_ref = complex_step(Gamma, v, false), Dt_ref = complex_step(Gamma, mu, true);
      EXPECT_LT((D - D_ref).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + D_ref.cwiseAbs().maxCoeff())) << "theta " << theta;
      EXPECT_LT((Dt - Dt_ref).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + Dt_ref.cwiseAbs().maxCoeff())) << "theta " << theta;
    }
  }
}

}  // namespace
}  // namespace softloop::lie
