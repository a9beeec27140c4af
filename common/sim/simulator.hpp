#pragma once
// Simulator: the PCS rod integrated in time by one of five methods (SolverOptions::method):
//   bdf           SUNDIALS CVODE, variable-order BDF (the default: validated to the known answers)
//   ida           SUNDIALS IDA, variable-order BDF on the first-order model written as a residual (first order
//                 only): F(q, q_dot) = D q_dot - F_drag(q, q_dot) - f(q) = 0 (eq. 3). IDA's Newton iteration
//                 solves for q and q_dot together, so an evaluation is one pass of the forces without the
//                 drag Newton that the explicit form y' = q_dot(q) runs inside every right-hand side
//   esdirk        SUNDIALS ARKODE ARKStep, an L-stable stiffly accurate ESDIRK (one-step: ~8x fewer steps
//                 under 100 Hz babbling, but ~16 right-hand sides per step for its Newton iterations)
//   rosenbrock_w  ROS34PW2 (sim/rosenbrock.hpp): 4 evaluations per step and no Newton iteration, with the
//                 analytic Newton matrix kept over each advance() (anew after a rejected step); the first-order
//                 model as the index-1 DAE q' = z, 0 = -F(q, z) (F the residual of eq. 3, as for ida)
//   rodas         RODASPR2 (sim/rosenbrock.hpp), first order only, on the same index-1 DAE: order 4, 6 evaluations
//                 per step and no Newton iteration, with the analytic Jacobian at every step (dF/dq_dot, and
//                 dF/dq from rod/force_jacobian.hpp and rod::tendon_jacobian): under 100 Hz babbling on one
//                 section, 300x looser than the defaults, one step per 10 ms interval with the tip within 2 um
//                 (README, Physics, Speed)
// BDF, ESDIRK and IDA use Newton with a direct linear solver: the n x n Schur complement of the Newton matrix for
// the second-order model (sim/block_linear_solver.hpp), dense LU otherwise; the Rosenbrock methods the same Schur
// complement.
//
//   second_order:  M(q) q_ddot + (C(q, q_dot) + D) q_dot + K q = tau(q) + F(q, q_dot)     (seed paper eq. 13)
//                  state y = [q; q_dot] (2 n_q)
//   first_order:   D q_dot - F_drag(q, q_dot) = tau(q) + F_gravity(q) + F_tip(q) - K q     (eq. 3: M, C dropped)
//                  state y = q (n_q); q_dot solved at every right-hand side (sim/first_order.hpp), or, with
//                  ida, rosenbrock_w and rodas, carried by the integrator beside q (consistent at every (re)start)
//
// Call order: construct -> [set_tensions] -> advance ... ; reset() at any time. Tensions are held constant
// between set_tensions calls (zero-order hold); every advance() ends exactly on its target time (a stop time),
// so an input change always falls on a step boundary.
//   ESDIRK, W, RODAS: one-step, so nothing but the right-hand side at the start of the next step depends on
//           the old input: at an input change ARKStep is reset there (its step size kept); the Rosenbrock
//           methods carry their step size and evaluate W anew at the start of every advance() (first order: from
//           the q_dot solved at the new input).
//   BDF, IDA: its history spans the discontinuity: CVODE / IDA is re-initialized (order 1, a new step size)
//           where the input actually changes or the state is set (unless reinit_on_input_change is false);
//           IDA's q_dot is then solved anew from eq. 3 at the new input (a consistent start).
// A failure (CVODE error, NaN, blow-up) is returned by advance() as a StepResult and logged; the
// simulator then refuses to advance until reset() or set_state(). Nothing throws out of advance().

#include "rod/model.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <map>
#include <memory>
#include <string>

namespace softloop::sim {

enum class Dynamics { second_order, first_order };
std::string to_string(Dynamics dynamics);  // "second_order" | "first_order"

enum class Method { rosenbrock_w, esdirk, bdf, ida, rodas };
std::string to_string(Method method);  // "rosenbrock_w" | "esdirk" | "bdf" | "ida" | "rodas"
const std::map<std::string, Method>& method_names();  // to_string's inverse (the --method values)

struct SolverOptions {
  Dynamics dynamics = Dynamics::second_order;
  // bdf: CVODE (variable order 1-5); esdirk: ARKODE ARKStep, ESDIRK of order esdirk_order (3: ESDIRK324L2SA,
  // 4: ESDIRK436L2SA, 5: ESDIRK547L2SA2, all L-stable and stiffly accurate); rosenbrock_w: ROS34PW2; ida: IDA
  // (variable order 1-5) and rodas: RODASPR2, first_order only.
  Method method = Method::bdf;
  int esdirk_order = 4;
  // Defaults: the authors' RelTol 1e-4, and a looser absolute tolerance on the strain rates, which the
  // fast axial/shear transients after every input change would otherwise resolve to 1e-6. Under 100 Hz
  // babbling the tip then stays within 7 um (1 section) / 12 um (4 sections) of a rel_tol 1e-9 / 1e-8
  // solution, below the quadrature error, at 1.8x / 2.7x fewer steps than with rate_abs_tol = abs_tol.
  double rel_tol = 1e-4;       // relative tolerance
  double abs_tol = 1e-6;       // absolute tolerance of q [1/m, -]
  double rate_abs_tol = -1.0;  // absolute tolerance of q_dot (second order; first order with rosenbrock_w, rodas)
                               // [1/(m s), 1/s]; < 0: 1e4 abs_tol
  long max_steps = 200000; // steps (Rosenbrock: step attempts) allowed within one advance()
  // BDF, IDA: re-initialize when the tensions change (true), or let the error control absorb the jump (false).
  bool reinit_on_input_change = true;
  // Newton iteration matrix from the dominant linear terms (true), or CVODE's difference quotients (false):
  //   second order: d(q_ddot)/dq ~ -M^-1 K, d(q_ddot)/dq_dot ~ -M^-1 (D - dF_drag/dq_dot)
  //   first order:  d(q_dot)/dq ~ -(D - dF_drag/dq_dot)^-1 K
  //   ida:          dF/dq + c_j dF/dq_dot ~ K + c_j (D - dF_drag/dq_dot)
  // (gravity, tendon and Coriolis derivatives are left out; CVODE's modified Newton absorbs them).
  bool analytic_jacobian = true;
};

struct TipPose {
  Eigen::Vector3d position;        // [m] world frame
  Eigen::Quaterniond orientation;  // tip cross-section frame in the world frame
};

enum class StepStatus { ok, solver_failure, non_finite };

struct StepResult {
  StepStatus status = StepStatus::ok;
  std::string message;
  bool ok() const { return status == StepStatus::ok; }
};

struct SolverStats {
  long steps = 0;      // internal steps (CVODE, ARKStep, IDA, the Rosenbrock methods)
  long rhs_evals = 0;  // right-hand side evaluations (ida and the first-order Rosenbrock methods: residual
                       // evaluations), difference-quotient Jacobians' included (CVODE, ARKODE, IDA)
  long jac_evals = 0;  // Jacobian evaluations
  long lin_setups = 0; // factorizations of the Newton matrix
  long projections = 0;  // the Rosenbrock methods, first order: rates re-solved from eq. 3 at a step's start,
                         // when the error did not fall with the step size (sim/rosenbrock.hpp)
};

class Simulator {
 public:
  // Computes the unloaded equilibrium (zero tension, gravity + buoyancy) by statics and starts there.
  // Throws std::runtime_error if that equilibrium cannot be found or SUNDIALS cannot be set up, and
  // std::invalid_argument for options it cannot take (tolerances <= 0, ida or rodas with the second-order model).
  Simulator(std::shared_ptr<const rod::RodModel> model, SolverOptions options = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // [N], size n_tendons, finite, within [tension_min, tension_max]; held until the next call.
  // Throws std::invalid_argument naming the tendon and value otherwise.
  void set_tensions(const Eigen::VectorXd& tension);

  // Advances simulation time by dt > 0 [s]. Never throws.
  StepResult advance(double dt);

  // t = 0, tensions zero, arm at rest in its unloaded equilibrium under gravity and buoyancy.
  void reset();

  // Sets the state at the current time (q_dot ignored by the first-order model); clears a failure.
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot);

  // The right-hand side the integrator evaluates, y_dot = f(y), at the held tensions: y = [q; q_dot] (second
  // order, 2 n_q) or y = q (first order, n_q; its drag Newton warm-started, as inside a run, from the q_dot
  // of the previous evaluation). y_dot is resized to y. False where the integrator would retry with a smaller
  // step (M not positive definite, a non-finite rate, no Newton convergence). For benchmarks and tests: it
  // does not move the simulator's state or time. No allocation once y_dot is sized.
  bool right_hand_side(const Eigen::VectorXd& y, Eigen::VectorXd& y_dot);

  // The first-order model's residual (eq. 3) at the held tensions, the function IDA and the first-order
  // Rosenbrock methods evaluate in place of right_hand_side: r = D q_dot - F_drag(q, q_dot) - tau(q) - F_gravity(q) -
  // F_tip(q) + K q (n_q), 0 where q_dot is the rate right_hand_side gives at q. False if r is not finite. For
  // benchmarks and tests: it does not move the simulator's state. No allocation once r is sized.
  bool first_order_residual(const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, Eigen::VectorXd& r);

  double time() const;                        // [s]
  const Eigen::VectorXd& q() const;           // (n_q) generalized coordinates (strains)
  Eigen::VectorXd q_dot() const;              // (n_q) their rates [1/s]
  TipPose tip_pose() const;
  const Eigen::VectorXd& tensions() const;    // [N]
  SolverStats stats() const;                  // cumulative since construction
  const Eigen::VectorXd& equilibrium() const; // (n_q) the unloaded equilibrium reset() returns to
  const rod::RodModel& model() const;
  const SolverOptions& options() const;
  bool failed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace softloop::sim
