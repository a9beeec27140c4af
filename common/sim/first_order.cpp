#include "sim/first_order.hpp"

#include "rod/dynamics.hpp"
#include "sim/finite.hpp"

#include <cmath>
#include <limits>

namespace softloop::sim {

namespace {
// A kept Hessian is used while every step shrinks the residual at least this much: measured under 100 Hz
// babbling (physics_bench, callgrind instructions per solve over both arms), 0.03 is the best of 0.25, 0.1,
// 0.03, 0.01 and 0.003, and better than a new Hessian at the start of every solve.
constexpr double kChordContraction = 0.03;
}  // namespace

FirstOrderSolver::FirstOrderSolver(const rod::RodModel& model)
    : model_(model), D_llt_(model.D), H_llt_(model.n_q()), H_(model.n_q(), model.n_q()),
      F_drag_(model.n_q()), G_(model.n_q()), G_trial_(model.n_q()), step_(model.n_q()), trial_(model.n_q()),
      work_(model.n_q()) {}

double FirstOrderSolver::evaluate(rod::RodData& data, const Eigen::VectorXd& f, const Eigen::VectorXd& q_dot,
                                  Eigen::VectorXd& G) {
  // G = D q_dot - F_drag - f (3);  Phi - f^T q_dot = 1/2 q_dot^T D q_dot + int sum drag_i |v_i|^3 / 3 - f^T q_dot
  double drag_potential = 0.0;
  rod::drag_force(model_, data, q_dot, F_drag_, nullptr, &drag_potential);
  work_.noalias() = model_.D * q_dot;
  G = work_ - F_drag_ - f;
  return 0.5 * q_dot.dot(work_) + drag_potential - f.dot(q_dot);
}

void FirstOrderSolver::restart() { hessian_ready_ = false; }

bool FirstOrderSolver::solve(rod::RodData& data, const Eigen::VectorXd& f, Eigen::VectorXd& q_dot, double tolerance) {
  if (model_.water.rho_w == 0.0 || model_.water.C_x + model_.water.C_n == 0.0) {
    q_dot = D_llt_.solve(f);  // linear: D q_dot = f
    return all_finite(q_dot);
  }
  const double f_scale = f.lpNorm<Eigen::Infinity>() + 1e-300;
  double phi = evaluate(data, f, q_dot, G_);
  double residual = G_.lpNorm<Eigen::Infinity>();
  double last_residual = std::numeric_limits<double>::infinity();
  bool refresh = !hessian_ready_;
  for (int iteration = 1; iteration <= 50; ++iteration) {
    if (residual <= tolerance * f_scale) return true;
    // The Newton matrix H = D - dF_drag/dq_dot: kept, factored, from an earlier iterate (of this call or an
    // earlier one: a chord step) while each step shrinks the residual kChordContraction times; evaluated at
    // q_dot otherwise.
    if (refresh || residual > kChordContraction * last_residual) {
      rod::drag_force(model_, data, q_dot, F_drag_, &H_);
      H_ = model_.D - H_;
      H_llt_.compute(H_);
      hessian_ready_ = H_llt_.info() == Eigen::Success;
      if (!hessian_ready_) return false;
      refresh = false;
      fresh_ = true;
    }
    step_ = H_llt_.solve(G_);
    trial_ = q_dot - step_;
    double phi_trial = evaluate(data, f, trial_, G_trial_);
    if (residual > 1e-6 * f_scale) {
      // far from the solution: backtrack on Phi (Armijo); close to it, the full step (rounding makes Phi's
      // decrease invisible there)
      const double slope = -G_.dot(step_);  // derivative of Phi along -step (< 0: H is positive definite)
      double alpha = 1.0;
      int ls = 0;
      for (; ls < 30 && phi_trial > phi + 1e-4 * alpha * slope; ++ls) {
        alpha *= 0.5;
        trial_ = q_dot - alpha * step_;
        phi_trial = evaluate(data, f, trial_, G_trial_);
      }
      if (ls == 30) {
        if (!fresh_) {  // a kept H that gives no decrease: evaluate H here and step again
          refresh = true;
          continue;
        }
        trial_ = q_dot - step_;  // no decrease found within rounding: trust Newton
        phi_trial = evaluate(data, f, trial_, G_trial_);
      }
    }
    fresh_ = false;
    q_dot = trial_;
    G_ = G_trial_;
    phi = phi_trial;
    last_residual = residual;
    residual = G_.lpNorm<Eigen::Infinity>();
    if (!all_finite(q_dot)) return false;
  }
  return residual <= 1e3 * tolerance * f_scale;
}

}  // namespace softloop::sim
