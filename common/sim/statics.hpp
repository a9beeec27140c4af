#pragma once
// Static equilibrium of the PCS rod for constant tensions (seed paper eq. 13 with q_dot = q_ddot = 0):
//   K q = tau(q) + F_gravity(q) + F_tip(q)
// solved by SUNDIALS KINSOL (Newton with line search, dense Jacobian by difference quotients):
//   1. from the guess (if given) at the full load;
//   2. else (or if that fails) by continuation from rest: first the equilibrium under gravity and the tip
//      wrench alone, then the tensions scaled by lambda = 0 -> 1;
//   3. else from straight (q = 0, the solution at zero load): all loads scaled by lambda = 0 -> 1.
// Continuation: secant predictor, KINSOL corrector, the lambda step doubled after an easy corrector and
// quartered after a failure (down to 1e-7). A failure names the fraction of the load reached.

#include "rod/model.hpp"

#include <Eigen/Core>

#include <string>

namespace softloop::sim {

struct StaticsResult {
  bool ok = false;
  Eigen::VectorXd q;        // (n_q) the equilibrium when ok; the last iterate otherwise
  double residual = 0.0;    // max-norm of K q - tau - F at q [N m, N]
  long iterations = 0;      // Newton iterations, all load steps together
  long continuation_steps = 0;  // corrector solves along the load path (0: the guess converged directly)
  double load_reached = 0.0;    // the fraction of the load whose equilibrium was found (1 when ok)
  std::string message;      // why it failed, when !ok, with the load reached
};

// Equilibrium for `tension` (n_tendons) [N], starting from q_guess (n_q; empty: straight arm). Never throws
// for a valid model and inputs of the right sizes.
StaticsResult solve_statics(const rod::RodModel& model, const Eigen::VectorXd& tension,
                            const Eigen::VectorXd& q_guess = Eigen::VectorXd());

// The residual K q - tau(q) - F_gravity(q) - F_tip(q) (allocating; for tests).
Eigen::VectorXd statics_residual(const rod::RodModel& model, const Eigen::VectorXd& tension, const Eigen::VectorXd& q);

}  // namespace softloop::sim
