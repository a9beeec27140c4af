#pragma once
// The first-order PCS model (seed paper eq. 3): M q_ddot and C q_dot dropped,
//   D q_dot - F_drag(q, q_dot) = f,   f = tau(q) + F_gravity(q) + F_tip(q) - K q.
// With the component-wise quadratic drag f_i = -drag_i |v_i| v_i, the left side is the gradient in q_dot of
//   Phi(q_dot) = 1/2 q_dot^T D q_dot + int sum_i drag_i |v_i|^3 / 3 dX,   v = J_v(q) q_dot,
// which is strictly convex (D is positive definite). So q_dot is the unique minimizer of Phi - f^T q_dot,
// found by Newton's method (Hessian D + int J_v^T diag(2 drag |v|) J_v) with backtracking on Phi,
// warm-started from the previous solution: globally convergent, quadratic near the solution. The factored
// Hessian is kept across iterations and calls (chord steps, each a descent direction: H is positive
// definite) while every step shrinks the residual at least 30x, and evaluated anew otherwise: a solve near
// the previous one then costs drag evaluations (F_drag and Phi) and triangular solves, not Hessians.

#include "rod/data.hpp"
#include "rod/model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace softloop::sim {

class FirstOrderSolver {
 public:
  explicit FirstOrderSolver(const rod::RodModel& model);

  // The residual |D q_dot - F_drag - f|_inf the solution reaches, relative to |f|_inf: what the explicit
  // form's right-hand side needs (its derivatives are taken by differences).
  static constexpr double kTight = 1e-12;

  // Solves for q_dot at q (data must hold forward_kinematics at q) and right side f to a relative residual of
  // tolerance; q_dot holds the warm start on entry and the solution on return. Returns false if it did not
  // converge (within 50 iterations, to 1000 x tolerance). No allocation.
  bool solve(rod::RodData& data, const Eigen::VectorXd& f, Eigen::VectorXd& q_dot, double tolerance = kTight);

  // Forgets the kept Hessian (a new state: the next solve evaluates it first).
  void restart();

 private:
  // G (n_q) = D q_dot - F_drag - f at q_dot; returns Phi - f^T q_dot there.
  double evaluate(rod::RodData& data, const Eigen::VectorXd& f, const Eigen::VectorXd& q_dot, Eigen::VectorXd& G);
  const rod::RodModel& model_;
  Eigen::LLT<Eigen::MatrixXd> D_llt_;
  Eigen::LLT<Eigen::MatrixXd> H_llt_;
  Eigen::MatrixXd H_;
  Eigen::VectorXd F_drag_, G_, G_trial_, step_, trial_, work_;
  bool hessian_ready_ = false;  // H_llt_ holds a factored Hessian (of this or an earlier q, q_dot)
  bool fresh_ = false;          // ... evaluated at the current iterate
};

}  // namespace softloop::sim
