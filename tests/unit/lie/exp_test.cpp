// The SE(3) exponential and tangent operator against a generic matrix exponential and numerical quadrature,
// for random twists with theta from 0 and 1e-9 up to 10, across the Taylor/closed-form switch.
#include "lie/exp.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <gtest/gtest.h>

#include <random>

namespace softloop::lie {
namespace {

const double kThetas[] = {0.0, 1e-9, 1e-6, 1e-3, 0.1, 0.4999, 0.5, 0.5001, 1.0, 2.0, 3.14159, 5.0, 10.0};

// A random twist with |k| = theta and |p| = 1.
Twist random_twist(std::mt19937& rng, double theta) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d k(n(rng), n(rng), n(rng)), p(n(rng), n(rng), n(rng));
  Twist xi;
  xi.head<3>() = theta * k.normalized();
  xi.tail<3>() = p.normalized();
  return xi;
}

// e^{s ad} = Ad_{exp(s Gamma)}: T by 60-point Gauss-Legendre quadrature of Ad(exp(s Gamma)) over [0, 1].
Matrix6d T_by_quadrature(const Twist& Gamma) {
  const int n = 60;
  Matrix6d sum = Matrix6d::Zero();
  for (int i = 0; i < n; ++i) {
    // Gauss-Legendre nodes by Newton on P_n
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) { const double pk = ((2.0 * k - 1) * x * p1 - (k - 1.0) * p0) / k; p0 = p1; p1 = pk; }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    const double w = 2.0 / ((1.0 - x * x) * dp * dp);
    const double s = 0.5 * (1.0 + x);
    const Twist sG = s * Gamma;
    sum += 0.5 * w * Ad<double>(Pose((hat<double>(sG)).exp()));
  }
  return sum;
}

TEST(Exp, MatchesGenericMatrixExponential) {
  std::mt19937 rng(1);
  for (double theta : kThetas)
    for (int trial = 0; trial < 5; ++trial) {
      const Twist xi = random_twist(rng, theta);
      const Pose expected = hat<double>(xi).exp();
      const Pose got = exp<double>(xi);
      EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-13 * (1.0 + theta)) << "theta = " << theta;
      // the vector form gives the same R and u
      const ExpMap<double> m = exp_map<double>(xi);
      EXPECT_LT((m.R - got.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_LT((m.u - got.topRightCorner<3, 1>()).cwiseAbs().maxCoeff(), 1e-14 * (1.0 + theta));
    }
}

TEST(Exp, IsAGroupElementAndInvertsWithMinusTwist) {
  std::mt19937 rng(2);
  for (double theta : kThetas) {
    const Twist xi = random_twist(rng, theta);
    const Pose g = exp<double>(xi);
    const Eigen::Matrix3d R = g.topLeftCorner<3, 3>();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    const Twist minus = -xi;
    EXPECT_LT((g * exp<double>(minus) - Pose::Identity()).norm(), 1e-13 * (1.0 + theta));
    EXPECT_LT((inverse<double>(g) - exp<double>(minus)).norm(), 1e-13 * (1.0 + theta));
  }
}

TEST(Tangent, MatchesQuadratureOfAdjoint) {
  std::mt19937 rng(3);
  for (double theta : kThetas)
    for (int trial = 0; trial < 3; ++trial) {
      const Twist xi = random_twist(rng, theta);
      const Matrix6d expected = T_by_quadrature(xi);
      const Matrix6d got = T<double>(xi);
      EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff()) << "theta = " << theta;
      // T v without the matrix
      const Twist v = random_twist(rng, 1.0);
      const ExpMap<double> m = exp_map<double>(xi);
      EXPECT_LT((T_apply<double>(m.c, xi, v) - got * v).cwiseAbs().maxCoeff(), 1e-13 * (1.0 + theta * theta));
      EXPECT_LT((T_transpose_apply<double>(m.c, xi, v) - got.transpose() * v).cwiseAbs().maxCoeff(),
                1e-13 * (1.0 + theta * theta));
      // T from 3x3 blocks (the kinematics' form)
      EXPECT_LT((T_matrix<double>(m.c, xi) - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff())
          << "theta = " << theta;
    }
}

TEST(Tangent, TgScalesWithArcLength) {
  // T_g(xi, X) = X T(X xi) = int_0^X e^{s ad_xi} ds; at X = 0 it vanishes, its X-derivative is e^{X ad_xi}
  std::mt19937 rng(4);
  const Twist xi = random_twist(rng, 3.0);
  EXPECT_LT(T_g<double>(xi, 0.0).norm(), 1e-300);
  const double X = 0.7, h = 1e-6;
  const Matrix6d dTg = (T_g<double>(xi, X + h) - T_g<double>(xi, X - h)) / (2 * h);
  const Twist Xxi = X * xi;
  EXPECT_LT((dTg - Ad<double>(exp<double>(Xxi))).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Taylor, SeriesAndClosedFormsAgreeAtTheSwitch) {
  // Just below and above theta^2 = 0.25 both branches must give the same coefficients.
  for (double theta2 : {0.2499999, 0.25, 0.2500001}) {
    const double th = std::sqrt(theta2);
    const double a = (1 - std::cos(th)) / theta2, b = (th - std::sin(th)) / (theta2 * th);
    const double c1 = (4 - 4 * std::cos(th) - th * std::sin(th)) / (2 * theta2);
    const double c2 = (4 * th - 5 * std::sin(th) + th * std::cos(th)) / (2 * theta2 * th);
    const double c3 = (2 - 2 * std::cos(th) - th * std::sin(th)) / (2 * theta2 * theta2);
    const double c4 = (2 * th - 3 * std::sin(th) + th * std::cos(th)) / (2 * theta2 * theta2 * th);
    const double closed[] = {a, b, c1, c2, c3, c4};
    for (int w = 0; w < 6; ++w) {
      const double series = detail::horner(detail::kSeries[static_cast<std::size_t>(w)], theta2);
      // the closed forms themselves cancel like 1e-16 / theta^5 here
      EXPECT_NEAR(series, closed[w], 1e-12 * std::abs(closed[w]) + 1e-13) << "coefficient " << w << " theta^2 " << theta2;
    }
  }
  // limits at theta = 0
  EXPECT_DOUBLE_EQ(detail::horner(detail::kSeries[0], 0.0), 0.5);
  EXPECT_DOUBLE_EQ(detail::horner(detail::kSeries[1], 0.0), 1.0 / 6);
  EXPECT_DOUBLE_EQ(detail::horner(detail::kSeries[2], 0.0), 0.5);
  EXPECT_DOUBLE_EQ(detail::horner(detail::kSeries[3], 0.0), 1.0 / 6);
  EXPECT_DOUBLE_EQ(detail::horner(detail::kSeries[4], 0.0), 1.0 / 24);
  EXPECT_DOUBLE_EQ(detail::horner(detail::kSeries[5], 0.0), 1.0 / 120);
}

TEST(ComplexStep, DerivativeOfExpMatchesFiniteDifferences) {
  // The closed forms are written without conjugation, so Im exp(xi + i h d) / h is the derivative.
  std::mt19937 rng(5);
  using cd = std::complex<double>;
  for (double theta : {0.0, 1e-9, 0.3, 0.5, 2.0, 10.0}) {
    const Twist xi = random_twist(rng, theta), d = random_twist(rng, 1.0);
    const Vector6<cd> xc = xi.cast<cd>() + cd(0, 1e-20) * d.cast<cd>();
    const Matrix4<double> dexp_cs = exp<cd>(xc).imag() / 1e-20;
    const double h = 1e-6;
    const Twist xp = xi + h * d, xm = xi - h * d;
    const Matrix4<double> dexp_fd = (exp<double>(xp) - exp<double>(xm)) / (2 * h);
    EXPECT_LT((dexp_cs - dexp_fd).cwiseAbs().maxCoeff(), 1e-7 * (1 + theta)) << "theta = " << theta;
    const Matrix6<double> dT_cs = T<cd>(xc).imag() / 1e-20;
    const Matrix6<double> dT_fd = (T<double>(xp) - T<double>(xm)) / (2 * h);
    EXPECT_LT((dT_cs - dT_fd).cwiseAbs().maxCoeff(), 1e-7 * (1 + theta)) << "theta = " << theta;
  }
}

}  // namespace
}  // namespace softloop::lie
