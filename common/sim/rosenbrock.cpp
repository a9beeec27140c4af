#include "sim/rosenbrock.hpp"

#include "sim/finite.hpp"

#include <algorithm>
#include <cmath>

namespace softloop::sim {

namespace {
constexpr double kSafety = 0.9, kMaxGrowth = 4.0, kMinShrink = 0.2;
// How much longer than the proposal an equal step toward the end time may be. Measured under 100 Hz babbling
// (physics_bench, RODASPR2, four sections, rel 2e-3 and 3e-3): 1.1 takes 6-7 % fewer steps than 1.0 at tip errors
// within 13 % of its; 1.2 another 1-2 % fewer, at errors up to 1.3x larger (rel 4e-3).
constexpr double kStretch = 1.1;
// A rejected attempt's error must fall below this fraction of the previous rejected one at the same y_n, or the
// algebraic components are taken to be inconsistent (an error of order 4 falls 4x when h shrinks 0.7x).
constexpr double kExpectedFall = 0.5;
}  // namespace

double step_toward(double remaining, double proposal, bool retry) {
  if (retry || !(proposal > 0.0)) return std::min(remaining, proposal);
  const double steps = std::ceil(remaining / (kStretch * proposal));
  return steps <= 1.0 ? remaining : remaining / steps;
}

// Rang & Angermann 2005, table 4.
const RosenbrockTableau& ros34pw2() {
  static constexpr RosenbrockTableau t{
      .name = "ROS34PW2",
      .stages = 4,
      .embedded_order = 2,
      .w_method = true,
      .gamma = 0.43586652150845900,
      .alpha = {{0},
                {0.87173304301691801},
                {0.84457060015369423, -0.11299064236484185},
                {0, 0, 1}},
      .gamma_off = {{0},
                    {-0.87173304301691801},
                    {-0.90338057013044082, 0.054180672388095326},
                    {0.24212380706095346, -1.2232505839045147, 0.54526025533510214}},
      .b = {0.24212380706095346, -1.2232505839045147, 1.5452602553351020, 0.43586652150845900},
      .b_hat = {0.37810903145819369, -0.096042292212423178, 0.5, 0.21793326075422950}};
  return t;
}

// Rang 2015, RODASPR2. Stiffly accurate in the RODAS way: alpha_6j = alpha_5j + gamma_5j = bhat_j and
// b_j = alpha_6j + gamma_6j (b_6 = gamma), so y_{n+1} and the embedded solution are the arguments of the last
// stages (tests/unit/sim/rosenbrock_test.cpp checks these identities and the orders).
const RosenbrockTableau& rodaspr2() {
  static constexpr RosenbrockTableau t{
      .name = "RODASPR2",
      .stages = 6,
      .embedded_order = 3,
      .w_method = false,
      .gamma = 0.3125,
      .alpha = {{0},
                {9.375e-1},
                {-4.7145892646261345e-2, 5.4531286650471122e-1},
                {4.6915543899742240e-1, 4.4490537602383673e-1, -2.2498239334061121e-1},
                {1.0950372887345903, 6.3223023457294381e-1, -8.9232966090485821e-1, 1.6506213759732410e-1},
                {-1.7746585073632790e-1, -5.8241418952602364e-1, 6.8180612588238165e-1, 7.6557391437996980e-1,
                 3.125e-1}},
      .gamma_off = {{0},
                    {-9.3750000000000000e-1},
                    {-9.7580572085994507e-2, -5.8666328499964138e-1},
                    {-4.9407065013256957e-1, -5.6819726428975503e-1, 5.0318949274167679e-1},
                    {-1.2725031394709183, -1.2146444240989676, 1.5741357867872399, 6.0051177678264578e-1},
                    {6.9690744901421153e-1, 6.2237005730756434e-1, -1.1553701989197045, 1.8350029013386296e-1,
                     -6.5990759753593431e-1}},
      .b = {5.1944159827788361e-1, 3.9955867781540699e-2, -4.7356407303732290e-1, 9.4907420451383284e-1,
            -3.4740759753593431e-1, 3.125e-1},
      .b_hat = {-1.7746585073632790e-1, -5.8241418952602364e-1, 6.8180612588238165e-1, 7.6557391437996980e-1,
                3.125e-1, 0}};
  return t;
}

Rosenbrock::Rosenbrock(int size, const RosenbrockTableau& tableau) : tableau_(tableau) {
  for (auto& k : k_) k = Eigen::VectorXd::Zero(size);
  Y_ = f_ = Wv_ = acc_ = err_ = Eigen::VectorXd::Zero(size);
  w_ = Eigen::ArrayXd::Zero(size);
}

std::string Rosenbrock::integrate(RosenbrockProblem& p, double& t, Eigen::VectorXd& y, double t_end, double rtol,
                                  const Eigen::VectorXd& atol, long max_steps) {
  const RosenbrockTableau& tab = tableau_;
  const int s = tab.stages;
  const double exponent = -1.0 / (tab.embedded_order + 1);
  const double span = t_end - t;
  if (h_ <= 0.0) h_ = std::min(span, 1e-4);
  long attempts = 0;
  double factored = -1.0;  // c = h gamma of the current factorization
  // W is to be evaluated at y: at the start; then a W-method's after a rejected attempt, a Rosenbrock method's
  // after an accepted step (a new y_n)
  bool stale = true;
  bool retry = false;          // the last attempt was rejected (at this y_n)
  double rejected_err = 0.0;   // ... with this error
  bool projected = false;      // make_consistent was tried at this y_n
  while (t < t_end) {
    if (++attempts > max_steps) return "more than " + std::to_string(max_steps) + " step attempts before t = " + std::to_string(t_end);
    const double remaining = t_end - t;
    const double balanced = step_toward(remaining, h_, retry);
    const bool last = balanced >= remaining - 1e-12 * span;
    const double h = last ? remaining : balanced;
    if (h < 1e-14 * std::max(1.0, std::abs(t))) return "step size underflow at t = " + std::to_string(t);
    bool ok = true;
    if (stale) {
      ++stats_.w_evals;
      if (!p.set_w(y)) return "W (the Jacobian) could not be evaluated at t = " + std::to_string(t);
      factored = -1.0;
      stale = false;
    }
    const double c = h * tab.gamma;
    if (c != factored) {
      ok = p.factor(c);
      ++stats_.factorizations;
      factored = ok ? c : -1.0;
    }
    for (int i = 0; i < s && ok; ++i) {
      // Y_i = y + sum alpha_ij k_j;  rhs = h f(Y_i) + h W sum gamma_ij k_j
      Y_ = y;
      acc_.setZero();
      for (int j = 0; j < i; ++j) {
        if (tab.alpha[i][j] != 0.0) Y_ += tab.alpha[i][j] * k_[j];
        acc_ += tab.gamma_off[i][j] * k_[j];
      }
      ok = p.rhs(Y_, f_) && all_finite(f_);
      ++stats_.rhs_evals;
      if (!ok) break;
      k_[i] = h * f_;
      if (i > 0) {
        p.apply_w(acc_, Wv_);
        k_[i] += h * Wv_;
      }
      ok = p.solve(k_[i]) && all_finite(k_[i]);
    }
    double err = 0.0;
    if (ok) {
      Y_ = y;
      err_.setZero();
      for (int i = 0; i < s; ++i) {
        Y_ += tab.b[i] * k_[i];
        err_ += (tab.b[i] - tab.b_hat[i]) * k_[i];
      }
      // weighted RMS norm, weights from the larger of |y_n| and |y_n+1|
      w_ = rtol * y.array().abs().max(Y_.array().abs()) + atol.array();  // into preallocated storage
      err = std::sqrt((err_.array() / w_).square().mean());
      ok = std::isfinite(err);
    }
    if (!ok) {
      ++stats_.rejected;
      stale = tab.w_method;
      h_ = 0.25 * h;
      retry = true;
      rejected_err = 0.0;
      continue;
    }
    const double factor = std::clamp(kSafety * std::pow(std::max(err, 1e-10), exponent), kMinShrink, kMaxGrowth);
    if (err <= 1.0) {
      ++stats_.steps;
      y = Y_;
      t = last ? t_end : t + h;
      stale = !tab.w_method;
      // a last step shorter than the proposal does not shrink the proposal carried into the next call
      const double proposal = h * factor;
      h_ = last && h < h_ ? std::max(h_, proposal) : proposal;
      retry = projected = false;
    } else {
      ++stats_.rejected;
      stale = tab.w_method;
      h_ = h * std::min(1.0, factor);
      // a second rejection at y_n whose error did not fall as it should with the smaller h
      if (retry && rejected_err > 0.0 && err > kExpectedFall * rejected_err && !projected) {
        projected = true;
        if (p.make_consistent(y)) {
          ++stats_.projections;
          stale = true;
        }
      }
      retry = true;
      rejected_err = err;
    }
  }
  return "";
}

}  // namespace softloop::sim
