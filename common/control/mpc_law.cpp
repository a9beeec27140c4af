#include "control/mpc_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace softloop::control {
namespace {

constexpr double kMm = 1e3;  // [mm/m] residuals in mm
constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::min();

}  // namespace

MpcLaw::MpcLaw(std::shared_ptr<const ForwardModel> model, MpcOptions options)
    : model_(std::move(model)), o_(options) {
  if (!model_) throw std::invalid_argument("the mpc law needs a forward model");
  validate(o_);
  m_ = model_->n_tendons();
  N_ = o_.horizon;
  M_ = o_.moves;
  nu_ = m_ * M_;
  cmd_ = Eigen::MatrixXd::Zero(m_, kHistory);
  cmd_step_.assign(kHistory, kNone);
  no_command_ = Eigen::VectorXd::Zero(m_);
  z_pre_.resize(3, kHistory + 1);
  u_prev_.resize(m_);
  u_ = Eigen::VectorXd::Zero(nu_);
  u_try_.resize(nu_);
  du_.resize(nu_);
  g_.resize(nu_);
  R_.resize(3 * N_ + nu_);
  G_.resize(3 * N_ + nu_, nu_);
  H_.resize(nu_, nu_);
  S_prev_.resize(3, nu_);
  S_cur_.resize(3, nu_);
  S_next_.resize(3, nu_);
  C_.resize(3, m_);
  lo_.resize(nu_);
  hi_.resize(nu_);
  // sized once here, with its status set: Eigen's LLT(size) leaves it undefined and moving that is undefined
  // behaviour (UBSan, deploy/test.sh --sanitize)
  llt_.compute(Eigen::MatrixXd::Identity(nu_, nu_));
}

void MpcLaw::reset() {
  // the commands already sent stay remembered: they are still in flight
  have_prev_ = false;
  d_.setZero();
  warm_ = false;
}

void MpcLaw::record(std::int64_t k, const Eigen::VectorXd& tau) {
  // tau_k takes effect at step k + delay
  const std::int64_t j = k + delay_;
  const auto col = static_cast<Eigen::Index>(((j % kHistory) + kHistory) % kHistory);
  cmd_.col(col) = tau;
  cmd_step_[static_cast<std::size_t>(col)] = j;
}

Eigen::Ref<const Eigen::VectorXd> MpcLaw::command_at(std::int64_t j) const {
  // the newest remembered command at or before step j (commands hold until the next one)
  for (std::int64_t i = j; i > j - kHistory; --i) {
    const auto col = ((i % kHistory) + kHistory) % kHistory;
    if (cmd_step_[static_cast<std::size_t>(col)] == i) return cmd_.col(static_cast<Eigen::Index>(col));
  }
  return no_command_;
}

double MpcLaw::rollout(const Eigen::VectorXd& u, bool jacobian) {
  // residuals in mm: position w (z - r), rate sqrt(lambda) (u_i - u_{i-1}) with lambda in mm^2/N^2
  const double w = kMm, sl = std::sqrt(o_.rate_weight);
  Eigen::Vector3d zc = z_e_, zp = z_e1_, zn;
  Eigen::Matrix3d A, B;
  if (jacobian) {
    S_prev_.setZero();
    S_cur_.setZero();
  }
  for (int i = 0; i < N_; ++i) {
    const int mv = std::min(i, M_ - 1);
    const auto tau = u.segment(mv * m_, m_);
    if (jacobian) {
      // S_{j+1} = A S_j + B S_{j-1} + C dtau_j/du
      model_->predict(zc, zp, tau, zn, A, B, C_);
      S_next_.noalias() = A * S_cur_;
      S_next_.noalias() += B * S_prev_;
      S_next_.middleCols(mv * m_, m_) += C_;
      G_.middleRows(3 * i, 3) = w * S_next_;
      S_prev_.swap(S_cur_);
      S_cur_.swap(S_next_);
    } else {
      model_->predict(zc, zp, tau, zn);
    }
    zn += d_;
    // r_{e+i+1} = r_e + (i + 1) v
    R_.segment<3>(3 * i) = w * (zn - r0_ - static_cast<double>(i + 1) * v_);
    zp = zc;
    zc = zn;
  }
  for (int i = 0; i < M_; ++i) {
    const auto ui = u.segment(i * m_, m_);
    if (i == 0)
      R_.segment(3 * N_, m_) = sl * (ui - u_prev_);
    else
      R_.segment(3 * N_ + i * m_, m_) = sl * (ui - u.segment((i - 1) * m_, m_));
  }
  if (jacobian) {
    auto Gr = G_.bottomRows(nu_);
    Gr.setZero();
    for (int i = 0; i < nu_; ++i) Gr(i, i) = sl;
    for (int i = m_; i < nu_; ++i) Gr(i, i - m_) = -sl;
  }
  return R_.squaredNorm();
}

void MpcLaw::step(const LawInput& in, const TendonRange& range, Eigen::VectorXd& tau, Eigen::Vector3d& x_next) {
  delay_ = std::clamp(in.actuation_delay_steps, 0, kHistory / 2);
  const std::int64_t s = in.x_step, e = in.k + delay_;

  // d <- d + beta (x_s - f(x_{s-1}, x_{s-2}, tau_{s-1}) - d), on consecutive samples only
  if (have_prev_ && prev_step_ == s - 1) {
    Eigen::Vector3d pred;
    model_->predict(prev_x_, prev_x_prev_, command_at(s - 1), pred);
    d_ += o_.disturbance_gain * (in.x - pred - d_);
  }
  if (!have_prev_ || prev_step_ != s) {
    have_prev_ = true;
    prev_x_ = in.x;
    prev_x_prev_ = in.x_prev;
    prev_step_ = s;
  }

  // through the commands already sent: z_{j+1} = f(z_j, z_{j-1}, tau_j) + d for j = s .. e-1
  z_e_ = in.x;
  z_e1_ = in.x_prev;
  const std::int64_t n_pre = std::clamp<std::int64_t>(e - s, 0, kHistory);
  for (std::int64_t i = 0; i < n_pre; ++i) {
    Eigen::Vector3d zn;
    model_->predict(z_e_, z_e1_, command_at(s + i), zn);
    zn += d_;
    z_pre_.col(i) = zn;
    z_e1_ = z_e_;
    z_e_ = zn;
  }
  u_prev_ = command_at(e - 1);

  // reference: r_j = x^d_k + (j - k) v
  v_ = o_.extrapolate ? Eigen::Vector3d(in.x_d - in.x_d_prev) : Eigen::Vector3d::Zero();
  r0_ = in.x_d + static_cast<double>(e - in.k) * v_;

  // warm start: the previous moves shifted by one step (or the command in force)
  for (int i = 0; i < M_; ++i) {
    lo_.segment(i * m_, m_) = range.tension_min;
    hi_.segment(i * m_, m_) = range.tension_max;
  }
  if (warm_) {
    for (int i = 0; i + 1 < M_; ++i) u_.segment(i * m_, m_) = u_.segment((i + 1) * m_, m_);
  } else {
    for (int i = 0; i < M_; ++i) u_.segment(i * m_, m_) = u_prev_;
    mu_ = 1e-3;
  }
  u_ = u_.cwiseMax(lo_).cwiseMin(hi_);

  // projected Levenberg-Marquardt: min J(u) s.t. lo <= u <= hi
  double cost = rollout(u_, true);
  for (int it = 0; it < o_.iterations; ++it) {
    g_.noalias() = G_.transpose() * R_;
    H_.noalias() = G_.transpose() * G_;
    H_.diagonal().array() += mu_ * (1.0 + H_.diagonal().array());
    // variables at a bound whose gradient pushes outwards stay there
    for (int i = 0; i < nu_; ++i) {
      const bool at_lo = u_[i] <= lo_[i] && g_[i] > 0, at_hi = u_[i] >= hi_[i] && g_[i] < 0;
      if (at_lo || at_hi) {
        H_.row(i).setZero();
        H_.col(i).setZero();
        H_(i, i) = 1.0;
        g_[i] = 0.0;
      }
    }
    llt_.compute(H_);
    du_ = llt_.solve(g_);
    u_try_ = (u_ - du_).cwiseMax(lo_).cwiseMin(hi_);
    const double trial = rollout(u_try_, false);
    if (trial < cost) {
      u_.swap(u_try_);
      mu_ = std::max(mu_ * 0.1, 1e-9);
      const bool small = du_.squaredNorm() < 1e-12;
      cost = rollout(u_, true);
      if (small) break;
    } else {
      mu_ = std::min(mu_ * 10.0, 1e6);
      rollout(u_, false);  // R_ back at u_ (G_ still is)
    }
  }
  warm_ = true;
  tau = u_.head(m_);

  // the position expected at k + 1: on the prediction through sent commands, or the first horizon step
  const std::int64_t ahead = in.k + 1 - s;  // steps from s to k + 1
  if (ahead >= 1 && ahead <= n_pre) {
    x_next = z_pre_.col(ahead - 1);
  } else {
    model_->predict(z_e_, z_e1_, tau, x_next);
    x_next += d_;
  }
}

}  // namespace softloop::control
