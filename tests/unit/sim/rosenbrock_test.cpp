// The Rosenbrock integrator's two tableaus against known answers: their structure (consistent, stiffly accurate)
// and their orders of convergence on an ODE and on a semi-explicit index-1 DAE with exact solutions, with the
// Jacobian and with an inexact W (which the W-method takes and the Rosenbrock method does not); its step sizes
// toward the end of a call, and its recovery from an algebraic state inconsistent with a nonlinear constraint.
#include "sim/rosenbrock.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace softloop::sim {
namespace {

// y' = -y^2, y(0) = 1: y = 1 / (1 + t). W = the Jacobian -2y at the step's start, or (kExactW false) -1, what a
// W-method may take. A second component, if y has one, is the time (t' = 1), whose value at each W evaluation
// (every step's start, for RODASPR2) is kept in step_starts.
template <bool kExactW = true>
class Riccati final : public RosenbrockProblem {
 public:
  bool rhs(const Eigen::VectorXd& y, Eigen::VectorXd& f) override {
    f(0) = -y(0) * y(0);
    if (y.size() > 1) f(1) = 1.0;
    return true;
  }
  bool set_w(const Eigen::VectorXd& y) override {
    w_ = kExactW ? -2.0 * y(0) : -1.0;
    if (y.size() > 1) step_starts.push_back(y(1));
    return true;
  }
  bool factor(double c) override {
    d_ = 1.0 - c * w_;
    return d_ != 0.0;
  }
  bool solve(Eigen::VectorXd& b) override {
    b(0) /= d_;  // the time's row of M - c W is [0, 1]
    return true;
  }
  void apply_w(const Eigen::VectorXd& v, Eigen::VectorXd& out) override {
    out.setZero();
    out(0) = w_ * v(0);
  }
  static Eigen::VectorXd exact(double t) { return Eigen::VectorXd::Constant(1, 1.0 / (1.0 + t)); }
  std::vector<double> step_starts;

 private:
  double w_ = 0.0, d_ = 1.0;
};

// The linear algebra of a two-component semi-explicit index-1 DAE (mass matrix M = diag(1, 0)); W_ is set by the
// problem's set_w.
class TwoComponentDae : public RosenbrockProblem {
 public:
  bool factor(double c) override {
    Eigen::Matrix2d A = -c * W_;
    A(0, 0) += 1.0;  // M - c W, M = diag(1, 0)
    lu_.compute(A);
    return std::abs(A.determinant()) > 0.0;
  }
  bool solve(Eigen::VectorXd& b) override {
    b = lu_.solve(Eigen::Vector2d(b));
    return true;
  }
  void apply_w(const Eigen::VectorXd& v, Eigen::VectorXd& out) override { out = W_ * v; }

 protected:
  Eigen::Matrix2d W_;

 private:
  Eigen::PartialPivLU<Eigen::Matrix2d> lu_;
};

// The index-1 DAE q' = z, 0 = -(z + q^3) (mass matrix diag(1, 0)), q(0) = 1: q = 1 / sqrt(1 + 2t), z = -q^3.
// W = [[0, 1], [-3 q^2, -1]], the Jacobian of f = [z; -(z + q^3)]; or (kExactW false) W21 = -1 in place of -3 q^2,
// as the simulator's W-method takes -K in place of -dF/dq.
template <bool kExactW = true>
class IndexOne final : public TwoComponentDae {
 public:
  bool rhs(const Eigen::VectorXd& y, Eigen::VectorXd& f) override {
    f << y(1), -(y(1) + y(0) * y(0) * y(0));
    return true;
  }
  bool set_w(const Eigen::VectorXd& y) override {
    W_ << 0.0, 1.0, kExactW ? -3.0 * y(0) * y(0) : -1.0, -1.0;
    return true;
  }
  static Eigen::VectorXd exact(double t) {
    const double q = 1.0 / std::sqrt(1.0 + 2.0 * t);
    return Eigen::Vector2d(q, -q * q * q);
  }
};

// q' = z, 0 = -(z + K z |z| + q^3) (mass matrix diag(1, 0)), q(0) = 1: a constraint nonlinear in z, as the
// first-order model's drag. make_consistent (if kProjects) solves it for z by Newton's method.
template <bool kProjects>
class NonlinearConstraint final : public TwoComponentDae {
 public:
  static constexpr double K = 100.0;
  static double constraint(double q, double z) { return z + K * z * std::abs(z) + q * q * q; }
  bool rhs(const Eigen::VectorXd& y, Eigen::VectorXd& f) override {
    f << y(1), -constraint(y(0), y(1));
    return true;
  }
  bool set_w(const Eigen::VectorXd& y) override {
    W_ << 0.0, 1.0, -3.0 * y(0) * y(0), -(1.0 + 2.0 * K * std::abs(y(1)));
    return true;
  }
  bool make_consistent(Eigen::VectorXd& y) override {
    if (!kProjects) return false;
    for (int i = 0; i < 100 && std::abs(constraint(y(0), y(1))) > 1e-15; ++i)
      y(1) -= constraint(y(0), y(1)) / (1.0 + 2.0 * K * std::abs(y(1)));
    return true;
  }
};

// The largest error at t = 1 after n calls of length 1 / n with a tolerance that accepts every step: from the
// second call on, each call is one step of h = 1 / n (the proposal carried over is at least the call's length;
// the first call climbs from 1e-4).
template <typename Problem>
double error_at_one(const RosenbrockTableau& tableau, int n, long* steps = nullptr) {
  Problem p;
  Eigen::VectorXd y = Problem::exact(0.0);
  Rosenbrock integrator(static_cast<int>(y.size()), tableau);
  const Eigen::VectorXd atol = Eigen::VectorXd::Constant(y.size(), 1e10);
  double t = 0.0;
  for (int k = 1; k <= n; ++k) {
    const std::string why = integrator.integrate(p, t, y, static_cast<double>(k) / n, 1e10, atol, 1000);
    EXPECT_EQ(why, "");
    EXPECT_DOUBLE_EQ(t, static_cast<double>(k) / n);
  }
  if (steps) *steps = integrator.stats().steps;
  return (y - Problem::exact(1.0)).cwiseAbs().maxCoeff();
}

// The observed orders log2(e(h) / e(h / 2)) at h = 1/20 ... 1/160 (errors 1e-5 ... 1e-11).
template <typename Problem>
std::vector<double> observed_orders(const RosenbrockTableau& tableau) {
  std::vector<double> orders;
  double previous = error_at_one<Problem>(tableau, 20);
  for (int n = 40; n <= 160; n *= 2) {
    const double e = error_at_one<Problem>(tableau, n);
    orders.push_back(std::log2(previous / e));

    previous = e;
  }
  return orders;
}

TEST(Rosenbrock, TableausAreConsistentAndStifflyAccurate) {
  for (const RosenbrockTableau* t : {&ros34pw2(), &rodaspr2()}) {
    const int s = t->stages;
    double sum_b = 0.0, sum_bhat = 0.0;
    for (int i = 0; i < s; ++i) {
      sum_b += t->b[i];
      sum_bhat += t->b_hat[i];
    }
    EXPECT_NEAR(sum_b, 1.0, 1e-14) << t->name;
    EXPECT_NEAR(sum_bhat, 1.0, 1e-14) << t->name;
    // stiffly accurate: y_{n+1} is the last stage's argument plus its increment, b_j = alpha_sj + gamma_sj
    for (int j = 0; j < s - 1; ++j) EXPECT_NEAR(t->b[j], t->alpha[s - 1][j] + t->gamma_off[s - 1][j], 1e-14) << t->name;
    EXPECT_EQ(t->b[s - 1], t->gamma) << t->name;
  }
  // RODASPR2 in the RODAS way: the embedded solution is the last stage's argument, which is the fifth's with
  // its increment
  const RosenbrockTableau& r = rodaspr2();
  for (int j = 0; j < 5; ++j) {
    EXPECT_NEAR(r.b_hat[j], r.alpha[5][j], 1e-14);
    if (j < 4) {
      EXPECT_NEAR(r.alpha[5][j], r.alpha[4][j] + r.gamma_off[4][j], 1e-14);
    }
  }
  EXPECT_EQ(r.alpha[5][4], r.gamma);
  EXPECT_EQ(r.b_hat[5], 0.0);
}

TEST(Rosenbrock, FromTheSecondCallEachCallIsOneStep) {
  long steps = 0;
  error_at_one<Riccati<>>(rodaspr2(), 40, &steps);
  // the first call climbs from 1e-4, 4x a step, each step the span left cut evenly: 1.1e-4, 4.8e-4, 2.0e-3, 7.5e-3,
  // then the last 1.5e-2
  EXPECT_EQ(steps, 39 + 5);
}

// The observed order approaches p as h falls: within 0.15 of it at the finest pair, within 0.5 at every pair.
void expect_order(const std::vector<double>& orders, double p, const char* what) {
  for (double o : orders) EXPECT_NEAR(o, p, 0.5) << what;
  EXPECT_NEAR(orders.back(), p, 0.15) << what;
}

TEST(Rosenbrock, Ros34pw2IsOfOrderThreeOnAnOdeAndAnIndexOneDae) {
  expect_order(observed_orders<Riccati<>>(ros34pw2()), 3.0, "ODE");
  expect_order(observed_orders<IndexOne<>>(ros34pw2()), 3.0, "index-1 DAE");
}

TEST(Rosenbrock, Ros34pw2KeepsOrderThreeWithAnInexactW) {
  expect_order(observed_orders<Riccati<false>>(ros34pw2()), 3.0, "ODE, W = -1");
  expect_order(observed_orders<IndexOne<false>>(ros34pw2()), 3.0, "index-1 DAE, W21 = -1");
}

// RODASPR2 is a Rosenbrock method, not a W-method: with the same W in place of the Jacobian it is of order 1
TEST(Rosenbrock, Rodaspr2FallsToOrderOneWithAnInexactW) {
  expect_order(observed_orders<Riccati<false>>(rodaspr2()), 1.0, "ODE, W = -1");
  expect_order(observed_orders<IndexOne<false>>(rodaspr2()), 1.0, "index-1 DAE, W21 = -1");
}

TEST(Rosenbrock, Rodaspr2IsOfOrderFourOnAnOdeAndAnIndexOneDae) {
  expect_order(observed_orders<Riccati<>>(rodaspr2()), 4.0, "ODE");
  expect_order(observed_orders<IndexOne<>>(rodaspr2()), 4.0, "index-1 DAE");
}

}  // namespace
}  // namespace softloop::sim

namespace softloop::sim {
namespace {

TEST(Rosenbrock, StepTowardCutsTheSpanLeftIntoEqualSteps) {
  EXPECT_DOUBLE_EQ(step_toward(10.0, 4.0, false), 10.0 / 3.0);  // not 4, 4, 2
  EXPECT_DOUBLE_EQ(step_toward(10.0, 8.6, false), 5.0);         // not 8.6, 1.4
  EXPECT_DOUBLE_EQ(step_toward(10.0, 9.5, false), 10.0);        // one step, 5 % longer than proposed
  EXPECT_DOUBLE_EQ(step_toward(10.0, 12.0, false), 10.0);
  EXPECT_DOUBLE_EQ(step_toward(10.0, 2.0, false), 10.0 / 5.0);
  // after a rejection the proposal, clipped
  EXPECT_DOUBLE_EQ(step_toward(10.0, 4.0, true), 4.0);
  EXPECT_DOUBLE_EQ(step_toward(10.0, 9.5, true), 9.5);
  EXPECT_DOUBLE_EQ(step_toward(10.0, 12.0, true), 10.0);
}

// A call does not end on a sliver after full steps.
TEST(Rosenbrock, ACallEndsOnEqualSteps) {
  Riccati<> p;  // with the time
  Rosenbrock integrator(2, rodaspr2());
  Eigen::VectorXd y(2);
  y << 1.0, 0.0;
  const Eigen::VectorXd atol = Eigen::VectorXd::Constant(2, 1e-9);
  double t = 0.0;
  ASSERT_EQ(integrator.integrate(p, t, y, 1.0, 1e-9, atol, 10000), "");
  p.step_starts.clear();
  ASSERT_EQ(integrator.integrate(p, t, y, 2.0, 1e-9, atol, 10000), "");
  EXPECT_EQ(integrator.stats().rejected, 0);
  const std::vector<double>& s = p.step_starts;
  ASSERT_GE(s.size(), 5u);
  EXPECT_DOUBLE_EQ(s.front(), 1.0);
  // each step cuts the span left into equal ones; on this smooth stretch the controller asks for ever longer
  // steps, so the steps do not shorten, and the call ends on a step as long as the one before it
  for (std::size_t i = 2; i < s.size(); ++i) EXPECT_GE(s[i] - s[i - 1], s[i - 1] - s[i - 2] - 1e-12) << i;
  EXPECT_NEAR(2.0 - s.back(), s.back() - s[s.size() - 2], 1e-12);
  EXPECT_NEAR(y(0), 1.0 / 3.0, 1e-8);
}

// A start inconsistent with a constraint nonlinear in z: the error does not fall with h and the step size
// underflows, unless the problem projects y onto the constraint.
TEST(Rosenbrock, AnInconsistentAlgebraicStateIsProjected) {
  const Eigen::VectorXd atol = Eigen::VectorXd::Constant(2, 1e-8);
  for (double z0 : {0.0, -0.05, 3.0}) {
    Eigen::VectorXd y(2), y_consistent(2);
    y << 1.0, z0;
    y_consistent << 1.0, z0;
    NonlinearConstraint<true> projecting;
    projecting.make_consistent(y_consistent);
    Rosenbrock integrator(2, rodaspr2()), reference(2, rodaspr2());
    double t = 0.0, t_ref = 0.0;
    ASSERT_EQ(integrator.integrate(projecting, t, y, 1.0, 1e-6, atol, 10000), "") << z0;
    EXPECT_EQ(integrator.stats().projections, 1) << z0;
    ASSERT_EQ(reference.integrate(projecting, t_ref, y_consistent, 1.0, 1e-6, atol, 10000), "") << z0;
    EXPECT_EQ(reference.stats().projections, 0) << z0;
    EXPECT_NEAR(y(0), y_consistent(0), 1e-6) << z0;

    NonlinearConstraint<false> not_projecting;
    Rosenbrock failing(2, rodaspr2());
    y << 1.0, z0;
    t = 0.0;
    EXPECT_NE(failing.integrate(not_projecting, t, y, 1.0, 1e-6, atol, 10000).find("step size underflow"),
              std::string::npos)
        << z0;
    EXPECT_EQ(failing.stats().projections, 0) << z0;
  }
}

}  // namespace
}  // namespace softloop::sim
