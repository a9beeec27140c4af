#pragma once
// A Rosenbrock integrator for M y' = f(y), M = I (an ODE) or M = diag(I, 0) (a semi-explicit index-1 DAE), with
// one of two tableaus:
//   ROS34PW2 (Rang & Angermann 2005, BIT 45:761-787): 4 stages, order 3 with an embedded order-2 solution, stiffly
//     accurate, L-stable, of order 3 for ANY matrix W in place of the ODE's Jacobian (a W-method), and of order 3
//     for index-1 DAEs. So W can be frozen: the simulator's analytic Newton matrix, evaluated at the start of
//     every advance (every zero-order-hold interval) and kept while the step size changes within it, unless a
//     step is rejected: W is then evaluated anew at the last accepted state (for a DAE the error of W's algebraic
//     rows does not vanish as h -> 0, so a W frozen too far from the state can stall the step size).
//   RODASPR2 (Rang 2015, J. Comput. Appl. Math. 286:128-144): 6 stages, order 4 with an embedded order-3
//     solution, stiffly accurate, L-stable, of order 4 for index-1 DAEs and without order reduction on the
//     Prothero-Robinson problem; a classical Rosenbrock method: W must be the Jacobian at y_n, so it is
//     evaluated at the start of every step (and kept after a rejection, whose y_n is the same).
//
// One step of size h from y_n (Hairer & Wanner, Solving ODEs II, IV.7; VI.4 for M singular):
//   (M - h gamma W) k_i = h f(y_n + sum_{j<i} alpha_ij k_j) + h W sum_{j<i} gamma_ij k_j,   i = 1..s
//   y_{n+1} = y_n + sum b_i k_i,   error estimate  e = sum (b_i - bhat_i) k_i
// s right-hand sides and one factorization of M - h gamma W per step; no Newton iteration.
// Step control: err = RMS(e_i / (rtol max(|y_n,i|, |y_n+1,i|) + atol_i)) <= 1 accepts;
//   h_new = h min(4, max(0.2, 0.9 err^(-1/(p^+1)))), p^ the embedded order.
// Every integrate() ends exactly on its end time: the span left is cut into the fewest equal steps no longer
// than 1.1 h_new (step_toward), so that a call does not end on a sliver after full steps (each a Jacobian and
// s right-hand sides); after a rejection h_new itself, clipped to the end time. The controller's proposal
// carries into the next call, across an input change.
// A DAE's algebraic components must be consistent with the constraints at y_n: their error does not vanish as
// h -> 0. So a rejected attempt whose error did not halve although h shrank lets the problem project y_n onto
// the constraints (make_consistent, once per y_n), and W is evaluated anew there.

#include <Eigen/Core>

#include <string>

namespace softloop::sim {

// alpha_ij and gamma_ij below the diagonal, gamma on it.
struct RosenbrockTableau {
  static constexpr int kMaxStages = 6;
  const char* name;
  int stages;
  int embedded_order;  // p^ of bhat: the step-size controller's exponent is 1 / (p^ + 1)
  bool w_method;       // true: any W will do (evaluated at the start and after a rejection); false: the Jacobian
  double gamma;
  double alpha[kMaxStages][kMaxStages];
  double gamma_off[kMaxStages][kMaxStages];
  double b[kMaxStages];
  double b_hat[kMaxStages];
};
const RosenbrockTableau& ros34pw2();
const RosenbrockTableau& rodaspr2();

// What the integrator needs from the problem. Each returns false on a recoverable failure (the step is
// retried with h / 4).
class RosenbrockProblem {
 public:
  virtual ~RosenbrockProblem() = default;
  virtual bool rhs(const Eigen::VectorXd& y, Eigen::VectorXd& f) = 0;  // f(y)
  virtual bool set_w(const Eigen::VectorXd& y) = 0;                     // W at y (the tableau says what W must be)
  virtual bool factor(double c) = 0;                                    // factor M - c W
  virtual bool solve(Eigen::VectorXd& b) = 0;                           // b <- (M - c W)^-1 b
  virtual void apply_w(const Eigen::VectorXd& v, Eigen::VectorXd& out) = 0;  // out = W v
  // A DAE: solves the constraints for the algebraic components of y (M = diag(I, 0): the tail), in place;
  // false if it cannot (an ODE: nothing to project).
  virtual bool make_consistent(Eigen::VectorXd& /*y*/) { return false; }
};

// The next step size toward an end time `remaining` away, from the controller's proposal: remaining cut into the
// fewest equal steps each at most 1.1 x proposal (one step, stretched, if remaining <= 1.1 x proposal); after a
// rejection (retry) the proposal itself, clipped to remaining.
double step_toward(double remaining, double proposal, bool retry);

struct RosenbrockStats {
  long steps = 0;      // accepted steps
  long rejected = 0;   // rejected step attempts (error test or a failed evaluation)
  long projections = 0;  // make_consistent calls that projected y_n
  long rhs_evals = 0;
  long w_evals = 0;    // W (Jacobian) evaluations
  long factorizations = 0;
};

class Rosenbrock {
 public:
  Rosenbrock(int size, const RosenbrockTableau& tableau);

  // Integrates from (t, y) to t_end > t. Returns "" or why it failed (t, y then hold the last accepted state).
  std::string integrate(RosenbrockProblem& p, double& t, Eigen::VectorXd& y, double t_end, double rtol,
                        const Eigen::VectorXd& atol, long max_steps);

  // Forget the step size (a new state was set): the next integrate() starts from a small step.
  void restart() { h_ = 0.0; }
  const RosenbrockStats& stats() const { return stats_; }
  const RosenbrockTableau& tableau() const { return tableau_; }

 private:
  const RosenbrockTableau& tableau_;
  Eigen::VectorXd k_[RosenbrockTableau::kMaxStages], Y_, f_, Wv_, acc_, err_;
  Eigen::ArrayXd w_;  // error weights
  double h_ = 0.0;
  RosenbrockStats stats_;
};

}  // namespace softloop::sim
