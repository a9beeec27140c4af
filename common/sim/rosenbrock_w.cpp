#include "sim/rosenbrock_w.hpp"

#include <algorithm>
#include <cmath>

namespace softloop::sim {

namespace {

// ROS34PW2 (Rang & Angermann 2005): alpha_ij, gamma_ij (j < i), gamma, b, bhat.
constexpr double kGamma = 0.43586652150845900;
constexpr double kAlpha[4][3] = {{0, 0, 0},
                                 {0.87173304301691801, 0, 0},
                                 {0.84457060015369423, -0.11299064236484185, 0},
                                 {0, 0, 1}};
constexpr double kGammaOff[4][3] = {{0, 0, 0},
                                    {-0.87173304301691801, 0, 0},
                                    {-0.90338057013044082, 0.054180672388095326, 0},
                                    {0.24212380706095346, -1.2232505839045147, 0.54526025533510214}};
constexpr double kB[4] = {0.24212380706095346, -1.2232505839045147, 1.5452602553351020, 0.43586652150845900};
constexpr double kBhat[4] = {0.37810903145819369, -0.096042292212423178, 0.5, 0.21793326075422950};

constexpr double kSafety = 0.9, kMaxGrowth = 4.0, kMinShrink = 0.2;

}  // namespace

RosenbrockW::RosenbrockW(int size) {
  for (auto& k : k_) k = Eigen::VectorXd::Zero(size);
  Y_ = f_ = Wv_ = acc_ = err_ = Eigen::VectorXd::Zero(size);
  w_ = Eigen::ArrayXd::Zero(size);
}

std::string RosenbrockW::integrate(WProblem& p, double& t, Eigen::VectorXd& y, double t_end, double rtol,
                                   const Eigen::VectorXd& atol, long max_steps) {
  const double span = t_end - t;
  if (h_ <= 0.0) h_ = std::min(span, 1e-4);
  long attempts = 0;
  double factored = -1.0;  // c = h gamma of the current factorization
  bool stale = true;       // W is to be evaluated at y: at the start, and after a rejected attempt
  while (t < t_end) {
    if (++attempts > max_steps) return "more than " + std::to_string(max_steps) + " step attempts before t = " + std::to_string(t_end);
    const bool last = t + h_ >= t_end - 1e-12 * span;
    const double h = last ? t_end - t : h_;
    if (h < 1e-14 * std::max(1.0, std::abs(t))) return "step size underflow at t = " + std::to_string(t);
    bool ok = true;
    if (stale) {
      ++stats_.w_evals;
      if (!p.set_w(y)) return "W (the Jacobian) could not be evaluated at t = " + std::to_string(t);
      factored = -1.0;
      stale = false;
    }
    const double c = h * kGamma;
    if (c != factored) {
      ok = p.factor(c);
      ++stats_.factorizations;
      factored = ok ? c : -1.0;
    }
    for (int i = 0; i < 4 && ok; ++i) {
      // Y_i = y + sum alpha_ij k_j;  rhs = h f(Y_i) + h W sum gamma_ij k_j
      Y_ = y;
      acc_.setZero();
      for (int j = 0; j < i; ++j) {
        if (kAlpha[i][j] != 0.0) Y_ += kAlpha[i][j] * k_[j];
        acc_ += kGammaOff[i][j] * k_[j];
      }
      ok = p.rhs(Y_, f_) && f_.allFinite();
      ++stats_.rhs_evals;
      if (!ok) break;
      k_[i] = h * f_;
      if (i > 0) {
        p.apply_w(acc_, Wv_);
        k_[i] += h * Wv_;
      }
      ok = p.solve(k_[i]) && k_[i].allFinite();
    }
    double err = 0.0;
    if (ok) {
      Y_ = y;
      err_.setZero();
      for (int i = 0; i < 4; ++i) {
        Y_ += kB[i] * k_[i];
        err_ += (kB[i] - kBhat[i]) * k_[i];
      }
      // weighted RMS norm, weights from the larger of |y_n| and |y_n+1|
      w_ = rtol * y.array().abs().max(Y_.array().abs()) + atol.array();  // into preallocated storage
      err = std::sqrt((err_.array() / w_).square().mean());
      ok = std::isfinite(err);
    }
    if (!ok) {
      ++stats_.rejected;
      stale = true;
      h_ = 0.25 * h;
      continue;
    }
    const double factor = std::clamp(kSafety * std::pow(std::max(err, 1e-10), -1.0 / 3.0), kMinShrink, kMaxGrowth);
    if (err <= 1.0) {
      ++stats_.steps;
      y = Y_;
      t = last ? t_end : t + h;
      // a step clipped to the end time does not shrink the proposal carried into the next call
      const double proposal = h * factor;
      h_ = last && h < h_ ? std::max(h_, proposal) : proposal;
    } else {
      ++stats_.rejected;
      stale = true;
      h_ = h * std::min(1.0, factor);
    }
  }
  return "";
}

}  // namespace softloop::sim
