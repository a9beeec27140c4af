#include "sim/simulator.hpp"

#include "app/number.hpp"
#include "rod/data.hpp"
#include "rod/dynamics.hpp"
#include "rod/force_jacobian.hpp"
#include "rod/kinematics.hpp"
#include "rod/recursive_forces.hpp"
#include "rod/tendon.hpp"
#include "sim/block_linear_solver.hpp"
#include "sim/finite.hpp"
#include "sim/first_order.hpp"
#include "sim/rosenbrock.hpp"
#include "sim/statics.hpp"
#include "sim/sundials.hpp"

#include <spdlog/spdlog.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace softloop::sim {

struct Simulator::Impl final : RosenbrockProblem {
  std::shared_ptr<const rod::RodModel> model_ptr;
  const rod::RodModel& model;
  SolverOptions options;
  int n;        // n_q
  int n_state;  // 2 n_q or n_q
  rod::RodData data;
  FirstOrderSolver first_order;
  Eigen::LLT<Eigen::MatrixXd> M_llt;
  Eigen::VectorXd q, q_dot, tension, equilibrium, force, q_ddot, f_work;
  Eigen::VectorXd qw, qdw;  // right-hand side work: the trial state (qdw: first-order warm start)
  Eigen::VectorXd zw;       // the rate of the first-order model's index-1 form (IDA, Rosenbrock) at a trial state
  Eigen::VectorXd drag_work;
  Eigen::MatrixXd dF_dv, jac_work;  // (n x n) Jacobian work
  Eigen::VectorXd static_q;         // data holds rod::static_forces at static_q (if static_valid)
  bool static_valid = false;
  double t = 0.0;
  bool need_reinit = true;
  bool failed = false;
  SolverStats totals;  // counters of finished CVODE runs (CVodeReInit resets CVODE's own; ARKStepReset does not)

  // Declared in creation order, so destroyed in reverse: CVODE / ARKStep first, the context last.
  sundials::Context ctx;
  sundials::Vector y;
  sundials::Matrix A;
  sundials::LinearSolver LS;
  sundials::CVodeMem cvode;  // Method::bdf
  sundials::ARKStepMem ark;  // Method::esdirk
  sundials::Vector yp;       // Method::ida: y' = q_dot
  sundials::IDAMem ida;      // Method::ida
  Eigen::LLT<Eigen::MatrixXd> H_llt;
  // Method::rosenbrock_w and rodas: the integrator, its state [q; q_dot] (both models) and W = [[0, I], [W21, W22]]:
  // second order the Jacobian's blocks, first order (the index-1 form, see factor()) W21 = -dF/dq (~ -K for the
  // W-method), W22 = -(D - dF_drag/dq_dot).
  Rosenbrock rw;
  Eigen::VectorXd rw_y, rw_atol;
  Eigen::MatrixXd W21, W22, S_work;
  Eigen::PartialPivLU<Eigen::MatrixXd> S_lu;
  rod::RecursiveForceData recursive_work;  // the residual's body forces (rod/recursive_forces.hpp)
  Eigen::VectorXd body_forces;
  rod::ForceJacobianData jacobian_work;  // rodas: dF/dq analytic (rod/force_jacobian.hpp)
  Eigen::MatrixXd dtau_dq;
  Eigen::VectorXd jac_r0, jac_y;  // rodas: F at jac_y = [q; q_dot], evaluated with the Jacobian there
  bool jac_r0_valid = false;      // jac_r0 not yet taken by rhs()
  double w_c = 0.0;
  std::string last_cvode_error;
  bool fresh_step_size = true;  // the next reinit() lets the integrator choose its first step anew

  Impl(std::shared_ptr<const rod::RodModel> m, SolverOptions o)
      : model_ptr(std::move(m)), model(*model_ptr), options(o), n(model.n_q()),
        n_state(o.dynamics == Dynamics::second_order ? 2 * n : n), data(model), first_order(model), M_llt(n),
        q(Eigen::VectorXd::Zero(n)), q_dot(Eigen::VectorXd::Zero(n)),
        tension(Eigen::VectorXd::Zero(model.n_tendons())), force(n), q_ddot(n), f_work(n),
        qw(Eigen::VectorXd::Zero(n)), qdw(Eigen::VectorXd::Zero(n)), zw(n), drag_work(n), dF_dv(n, n), jac_work(n, n),
        static_q(n), H_llt(n), rw(2 * n, o.method == Method::rodas ? rodaspr2() : ros34pw2()), rw_y(2 * n), rw_atol(2 * n), W21(n, n), W22(n, n),
        S_work(n, n), S_lu(n), recursive_work(model), body_forces(n), jacobian_work(model), dtau_dq(n, n), jac_r0(n), jac_y(2 * n) {}

  bool rosenbrock() const { return options.method == Method::rosenbrock_w || options.method == Method::rodas; }

  // y' = f(t, y); 0 ok, 1 recoverable (CVODE retries with a smaller step), -1 fatal.
  int rhs(const double* y_in, double* y_dot) {
    if (options.dynamics == Dynamics::second_order) {
      qw = Eigen::Map<const Eigen::VectorXd>(y_in, n);
      qdw = Eigen::Map<const Eigen::VectorXd>(y_in + n, n);
      rod::dynamics(model, qw, qdw, data);
      static_valid = false;
      rod::tendon_forces(model, qw, tension, data.tau);
      // M q_ddot = tau + F_gravity + F_drag + F_tip - C q_dot - D q_dot - K q   (13)
      force = data.tau + data.F_gravity + data.F_drag + data.F_tip - data.coriolis;
      force.noalias() -= model.D * qdw;
      force.noalias() -= model.K * qw;
      M_llt.compute(data.M);
      if (M_llt.info() != Eigen::Success) return 1;
      q_ddot = M_llt.solve(force);
      Eigen::Map<Eigen::VectorXd>(y_dot, n) = qdw;
      Eigen::Map<Eigen::VectorXd>(y_dot + n, n) = q_ddot;
      return all_finite(q_ddot) ? 0 : 1;
    }
    qw = Eigen::Map<const Eigen::VectorXd>(y_in, n);
    if (!first_order_rate()) return 1;
    Eigen::Map<Eigen::VectorXd>(y_dot, n) = qdw;
    return 0;
  }

  // rod::static_forces at q (the kinematics, F_gravity and F_tip) into data, unless data holds them at q already:
  // a Rosenbrock step's Jacobian at the start of an interval follows the consistent rate at the same q.
  void static_forces_at(const Eigen::VectorXd& q_in) {
    if (static_valid && q_in == static_q) return;
    rod::static_forces(model, q_in, data);
    static_q = q_in;
    static_valid = true;
  }

  // First order: qdw at qw from D q_dot - F_drag = tau + F_gravity + F_tip - K q (warm start: previous qdw), to a
  // residual of tolerance relative to the right side.
  bool first_order_rate(double tolerance = FirstOrderSolver::kTight) {
    static_forces_at(qw);
    rod::tendon_forces(model, qw, tension, data.tau);
    f_work = data.tau + data.F_gravity + data.F_tip;  // (3): right side; D q_dot - F_drag(q_dot) = f_work
    f_work.noalias() -= model.K * qw;
    if (!all_finite(qdw)) qdw.setZero();
    return first_order.solve(data, f_work, qdw, tolerance) && all_finite(qdw);
  }

  // The index-1 form's consistent rate (IDA, the Rosenbrock methods): eq. 3's residual 1e-8 of its right side,
  // far below what the integrators leave within a step. Measured under 100 Hz babbling (physics_bench, RODASPR2 rel
  // 3e-3, four sections): 5.4 drag evaluations per input change instead of kTight's 7.1, the same steps, tip errors
  // within 1e-4 um of kTight's.
  static constexpr double kConsistentRate = 1e-8;
  bool index_one() const {
    return options.dynamics == Dynamics::first_order && (options.method == Method::ida || rosenbrock());
  }

  // The first-order model's q_dot at the current state q.
  void update_first_order_rate() {
    qw = q;
    first_order_rate(index_one() ? kConsistentRate : FirstOrderSolver::kTight);
    q_dot = qdw;
  }

  // The Newton iteration matrix's Jacobian df/dy from the dominant linear terms (see SolverOptions):
  //   second order: the blocks W21 = d(q_ddot)/dq ~ -M^-1 K and W22 = d(q_ddot)/dq_dot ~ -M^-1 (D - dF_drag/dq_dot)
  //   first order:  W21 = d(q_dot)/dq ~ -(D - dF_drag/dq_dot)^-1 K
  bool linear_jacobian(const double* y_in) {
    qw = Eigen::Map<const Eigen::VectorXd>(y_in, n);
    if (options.dynamics == Dynamics::second_order) {
      qdw = Eigen::Map<const Eigen::VectorXd>(y_in + n, n);
      rod::dynamics(model, qw, qdw, data);
      static_valid = false;
      rod::drag_force(model, data, qdw, drag_work, &dF_dv);
      M_llt.compute(data.M);
      if (M_llt.info() != Eigen::Success) return false;
      W21 = -model.K;
      M_llt.solveInPlace(W21);
      W22 = dF_dv - model.D;
      M_llt.solveInPlace(W22);
      return all_finite(W21) && all_finite(W22);
    }
    if (!first_order_rate()) return false;
    rod::drag_force(model, data, qdw, drag_work, &dF_dv);
    jac_work = model.D - dF_dv;
    H_llt.compute(jac_work);
    if (H_llt.info() != Eigen::Success) return false;
    W21 = -model.K;
    H_llt.solveInPlace(W21);
    return all_finite(W21);
  }

  int jacobian(const double* y_in, SUNMatrix J_out) {
    Eigen::Map<Eigen::MatrixXd> A(SUNDenseMatrix_Data(J_out), n_state, n_state);  // column-major
    if (!linear_jacobian(y_in)) return 1;
    if (options.dynamics == Dynamics::second_order) {
      A.setZero();
      A.topRightCorner(n, n).setIdentity();
      A.bottomLeftCorner(n, n) = W21;
      A.bottomRightCorner(n, n) = W22;
    } else {
      A = W21;
    }
    return 0;
  }

  // The first-order model as a residual (eq. 3), what IDA and the first-order Rosenbrock methods evaluate: one pass
  // of the forces, no drag Newton, the body wrenches' forces Q by the chain's recursion (rod/recursive_forces.hpp):
  //   F(q, q_dot) = D q_dot + K q - tau(q) - Q(q, q_dot),  Q = F_gravity + F_tip + F_drag
  // 0 ok, 1 recoverable (IDA retries with a smaller step).
  int residual(const double* y_in, const double* yp_in, double* r_out) {
    qw = Eigen::Map<const Eigen::VectorXd>(y_in, n);
    zw = Eigen::Map<const Eigen::VectorXd>(yp_in, n);
    rod::recursive_forces(model, qw, zw, recursive_work, body_forces);
    return residual_from(body_forces, r_out);
  }

  // F = D q_dot + K q - tau - Q at (qw, zw), from the body wrenches' forces Q there.
  int residual_from(const Eigen::VectorXd& Q, double* r_out) {
    rod::tendon_forces(model, qw, tension, data.tau);
    Eigen::Map<Eigen::VectorXd> r(r_out, n);
    r.noalias() = model.D * zw;
    r.noalias() += model.K * qw;
    r -= Q + data.tau;
    return all_finite(r) ? 0 : 1;
  }

  // dF_dv = dF_drag/dq_dot at (q, q_dot) = (y_in, z_in): the residual's derivative in q_dot is D - dF_dv.
  bool residual_rate_jacobian(const double* y_in, const double* z_in) {
    qw = Eigen::Map<const Eigen::VectorXd>(y_in, n);
    zw = Eigen::Map<const Eigen::VectorXd>(z_in, n);
    static_forces_at(qw);
    rod::drag_force(model, data, zw, drag_work, &dF_dv);
    return all_finite(dF_dv);
  }

  // The Jacobian at (q, q_dot) = (y_in, z_in), analytic (RODASPR2 needs it), with the residual there from the same
  // pass (kept for the step's first stage, rhs()): rod::force_jacobian gives Q = F_gravity + F_tip + F_drag,
  // dF_dv = dF_drag/dq_dot and dQ/dq, so W21 = -dF/dq = -K + dtau/dq + dQ/dq   (rod/tendon.hpp).
  bool residual_jacobian(const double* y_in, const double* z_in) {
    jac_r0_valid = false;
    qw = Eigen::Map<const Eigen::VectorXd>(y_in, n);
    zw = Eigen::Map<const Eigen::VectorXd>(z_in, n);
    static_forces_at(qw);  // the kinematics at q
    rod::force_jacobian(model, qw, zw, data, jacobian_work, body_forces, W21, dF_dv);
    if (residual_from(body_forces, jac_r0.data()) != 0 || !all_finite(dF_dv)) return false;
    rod::tendon_jacobian(model, qw, tension, dtau_dq);
    W21 += dtau_dq - model.K;
    jac_y.head(n) = qw;
    jac_y.tail(n) = zw;
    jac_r0_valid = true;
    return all_finite(W21);
  }

  // IDA's iteration matrix dF/dq + c_j dF/dq_dot from the dominant linear terms: K + c_j (D - dF_drag/dq_dot)
  // (the tendon, gravity and drag derivatives in q are left out, as in linear_jacobian).
  int ida_jacobian(double c_j, const double* y_in, const double* yp_in, SUNMatrix J_out) {
    if (!residual_rate_jacobian(y_in, yp_in)) return 1;
    Eigen::Map<Eigen::MatrixXd> A(SUNDenseMatrix_Data(J_out), n, n);  // column-major
    A = model.K;
    A.noalias() += c_j * (model.D - dF_dv);
    return all_finite(A) ? 0 : 1;
  }

  static int ida_residual_callback(realtype, N_Vector y_in, N_Vector yp_in, N_Vector r_out, void* user) {
    try {
      return static_cast<Impl*>(user)->residual(N_VGetArrayPointer(y_in), N_VGetArrayPointer(yp_in),
                                                N_VGetArrayPointer(r_out));
    } catch (...) {
      return -1;
    }
  }

  static int ida_jac_callback(realtype, realtype c_j, N_Vector y_in, N_Vector yp_in, N_Vector, SUNMatrix J_out,
                              void* user, N_Vector, N_Vector, N_Vector) {
    try {
      return static_cast<Impl*>(user)->ida_jacobian(c_j, N_VGetArrayPointer(y_in), N_VGetArrayPointer(yp_in), J_out);
    } catch (...) {
      return -1;
    }
  }

  // RosenbrockProblem (sim/rosenbrock.hpp). Second order: f(y) and the analytic Newton matrix; first order, index-1
  // form: [q_dot; -G(q, q_dot)] with G the residual of eq. 3 (0 on the solution), for the mass matrix diag(I, 0):
  // q' = q_dot, 0 = -G.
  bool rhs(const Eigen::VectorXd& y_in, Eigen::VectorXd& f) override {
    if (options.dynamics == Dynamics::second_order) return rhs(y_in.data(), f.data()) == 0;
    f.head(n) = y_in.tail(n);
    if (jac_r0_valid && y_in == jac_y) {
      f.tail(n) = -jac_r0;  // evaluated by residual_jacobian at this state
      jac_r0_valid = false;
      return true;
    }
    if (residual(y_in.data(), y_in.data() + n, f.data() + n) != 0) return false;
    f.tail(n) = -f.tail(n);
    return true;
  }
  bool set_w(const Eigen::VectorXd& y_in) override {
    if (options.dynamics == Dynamics::second_order) return linear_jacobian(y_in.data());
    // first order, index-1 form: W21 = -dF/dq (the W-method: ~ -K), W22 = -dF/dq_dot = -(D - dF_drag/dq_dot)
    // at (q, q_dot)
    if (options.method == Method::rodas) {
      if (!residual_jacobian(y_in.data(), y_in.data() + n)) return false;
    } else {
      if (!residual_rate_jacobian(y_in.data(), y_in.data() + n)) return false;
      W21 = -model.K;
    }
    W22 = dF_dv - model.D;
    return true;
  }
  // second order: I - c W = [[I, -c I], [-c W21, I - c W22]] by its Schur complement S = I - c W22 - c^2 W21
  //   (x2 = S^-1 (b2 + c W21 b1), x1 = b1 + c x2);
  // first order, index-1 form (mass matrix diag(I, 0)): diag(I, 0) - c W = [[I, -c I], [-c W21, -c W22]], by
  //   S = -W22 - c W21 = (D - dF_drag/dq_dot) + c dF/dq (the W-method: c K):  x2 = S^-1 (b2 / c + W21 b1),
  //   x1 = b1 + c x2.
  bool factor(double c) override {
    w_c = c;
    if (options.dynamics == Dynamics::second_order) {
      S_work.noalias() = -c * W22;
      S_work.noalias() -= (c * c) * W21;
      S_work.diagonal().array() += 1.0;
    } else {
      S_work.noalias() = -W22;
      S_work.noalias() -= c * W21;
    }
    S_lu.compute(S_work);
    return S_lu.matrixLU().diagonal().cwiseAbs().minCoeff() > 0.0;
  }
  bool solve(Eigen::VectorXd& b) override {
    if (options.dynamics == Dynamics::second_order) {
      f_work = b.tail(n);
      f_work.noalias() += w_c * (W21 * b.head(n));
    } else {
      f_work = b.tail(n) / w_c;
      f_work.noalias() += W21 * b.head(n);
    }
    b.tail(n) = S_lu.solve(f_work);
    b.head(n) += w_c * b.tail(n);
    return true;
  }
  // First order: q_dot solved from eq. 3 at q (the drag Newton), y = [q; q_dot] in place.
  bool make_consistent(Eigen::VectorXd& y_io) override {
    if (options.dynamics == Dynamics::second_order) return false;
    qw = y_io.head(n);
    qdw = y_io.tail(n);  // the warm start
    if (!first_order_rate(kConsistentRate)) return false;
    y_io.tail(n) = qdw;
    return true;
  }
  void apply_w(const Eigen::VectorXd& v, Eigen::VectorXd& out) override {
    out.head(n) = v.tail(n);
    out.tail(n).noalias() = W21 * v.head(n);
    out.tail(n).noalias() += W22 * v.tail(n);
  }

  static int jac_callback(realtype, N_Vector y_in, N_Vector, SUNMatrix J_out, void* user, N_Vector, N_Vector, N_Vector) {
    try {
      return static_cast<Impl*>(user)->jacobian(N_VGetArrayPointer(y_in), J_out);
    } catch (...) {
      return -1;
    }
  }

  static int ark_rhs_callback(realtype, N_Vector y_in, N_Vector y_dot, void* user) {
    return rhs_callback(0.0, y_in, y_dot, user);
  }

  static int rhs_callback(realtype, N_Vector y_in, N_Vector y_dot, void* user) {
    try {
      return static_cast<Impl*>(user)->rhs(N_VGetArrayPointer(y_in), N_VGetArrayPointer(y_dot));
    } catch (...) {
      return -1;
    }
  }

  static void error_callback(int code, const char* module, const char* function, char* msg, void* user) {
    auto* self = static_cast<Impl*>(user);
    std::ostringstream s;
    s << module << " " << function << " (" << code << "): " << msg;
    self->last_cvode_error = s.str();
  }

  void setup() {
    y = sundials::serial_vector(n_state, ctx);
    if (options.method == Method::ida) yp = sundials::serial_vector(n_state, ctx);
    write_state();
    A.reset(sundials::check_created(SUNDenseMatrix(n_state, n_state, ctx), "SUNDenseMatrix"));
    // second order with the analytic Newton matrix: the block (Schur complement) solver; else dense LU
    LS.reset(sundials::check_created(options.dynamics == Dynamics::second_order && options.analytic_jacobian
                                         ? make_block_linear_solver(n, ctx)
                                         : SUNLinSol_Dense(y.get(), A.get(), ctx),
                                     "linear solver creation"));
    if (options.method == Method::bdf)
      setup_cvode();
    else if (options.method == Method::ida)
      setup_ida();
    else if (options.method == Method::esdirk)
      setup_arkstep();
    else
      rw_atol << Eigen::VectorXd::Constant(n, options.abs_tol), Eigen::VectorXd::Constant(n, rate_abs_tol());
    need_reinit = false;
  }

  double rate_abs_tol() const { return options.rate_abs_tol < 0.0 ? 1e4 * options.abs_tol : options.rate_abs_tol; }

  // CVODE's, ARKODE's and IDA's absolute tolerances: abs_tol on q, rate_abs_tol on q_dot (second order).
  sundials::Vector absolute_tolerances() {
    sundials::Vector atol = sundials::serial_vector(n_state, ctx);
    Eigen::Map<Eigen::VectorXd> a(N_VGetArrayPointer(atol.get()), n_state);
    a.head(n).setConstant(options.abs_tol);
    if (options.dynamics == Dynamics::second_order) a.tail(n).setConstant(rate_abs_tol());
    return atol;
  }

  void setup_cvode() {
    using sundials::check;
    cvode.reset(sundials::check_created(CVodeCreate(CV_BDF, ctx), "CVodeCreate"));
    check(CVodeInit(cvode.get(), rhs_callback, t, y.get()), "CVodeInit");
    check(CVodeSetUserData(cvode.get(), this), "CVodeSetUserData");
    const sundials::Vector atol = absolute_tolerances();
    check(CVodeSVtolerances(cvode.get(), options.rel_tol, atol.get()), "CVodeSVtolerances");
    check(CVodeSetMaxNumSteps(cvode.get(), options.max_steps), "CVodeSetMaxNumSteps");
    check(CVodeSetErrHandlerFn(cvode.get(), error_callback, this), "CVodeSetErrHandlerFn");
    check(CVodeSetLinearSolver(cvode.get(), LS.get(), A.get()), "CVodeSetLinearSolver");
    if (options.analytic_jacobian) check(CVodeSetJacFn(cvode.get(), jac_callback), "CVodeSetJacFn");
  }

  // IDA on F(t, q, q_dot) = 0 (residual), started from the consistent q_dot of write_state().
  void setup_ida() {
    using sundials::check;
    ida.reset(sundials::check_created(IDACreate(ctx), "IDACreate"));
    check(IDAInit(ida.get(), ida_residual_callback, t, y.get(), yp.get()), "IDAInit");
    check(IDASetUserData(ida.get(), this), "IDASetUserData");
    const sundials::Vector atol = absolute_tolerances();
    check(IDASVtolerances(ida.get(), options.rel_tol, atol.get()), "IDASVtolerances");
    check(IDASetMaxNumSteps(ida.get(), options.max_steps), "IDASetMaxNumSteps");
    check(IDASetErrHandlerFn(ida.get(), error_callback, this), "IDASetErrHandlerFn");
    check(IDASetLinearSolver(ida.get(), LS.get(), A.get()), "IDASetLinearSolver");
    if (options.analytic_jacobian) check(IDASetJacFn(ida.get(), ida_jac_callback), "IDASetJacFn");
  }

  // ARKStep, fully implicit (y' = f_I(t, y), no explicit part), an L-stable stiffly accurate ESDIRK table.
  void setup_arkstep() {
    using sundials::check;
    ARKODE_DIRKTableID table = ARKODE_ESDIRK436L2SA_6_3_4;
    if (options.esdirk_order == 3) table = ARKODE_ESDIRK324L2SA_4_2_3;
    if (options.esdirk_order == 5) table = ARKODE_ESDIRK547L2SA2_7_4_5;
    ark.reset(sundials::check_created(ARKStepCreate(nullptr, ark_rhs_callback, t, y.get(), ctx), "ARKStepCreate"));
    check(ARKStepSetUserData(ark.get(), this), "ARKStepSetUserData");
    check(ARKStepSetTableNum(ark.get(), table, ARKODE_ERK_NONE), "ARKStepSetTableNum");
    const sundials::Vector atol = absolute_tolerances();
    check(ARKStepSVtolerances(ark.get(), options.rel_tol, atol.get()), "ARKStepSVtolerances");
    check(ARKStepSetMaxNumSteps(ark.get(), options.max_steps), "ARKStepSetMaxNumSteps");
    check(ARKStepSetErrHandlerFn(ark.get(), error_callback, this), "ARKStepSetErrHandlerFn");
    check(ARKStepSetLinearSolver(ark.get(), LS.get(), A.get()), "ARKStepSetLinearSolver");
    if (options.analytic_jacobian) check(ARKStepSetJacFn(ark.get(), jac_callback), "ARKStepSetJacFn");
    // measured under 100 Hz babbling (README, Physics): the interpolant predictor and a looser Newton test
    // (0.5 instead of 0.1) take ~20 % fewer right-hand sides at the same tip error
    check(ARKStepSetPredictorMethod(ark.get(), 1), "ARKStepSetPredictorMethod");
    check(ARKStepSetNonlinConvCoef(ark.get(), 0.5), "ARKStepSetNonlinConvCoef");
  }

  void write_state() {
    double* p = N_VGetArrayPointer(y.get());
    Eigen::Map<Eigen::VectorXd>(p, n) = q;
    if (options.dynamics == Dynamics::second_order) Eigen::Map<Eigen::VectorXd>(p + n, n) = q_dot;
    if (yp) Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(yp.get()), n) = q_dot;
    if (rosenbrock()) rw_y << q, q_dot;
  }

  void read_state() {
    if (rosenbrock()) {
      q = rw_y.head(n);
      q_dot = rw_y.tail(n);
      return;
    }
    const double* p = N_VGetArrayPointer(y.get());
    q = Eigen::Map<const Eigen::VectorXd>(p, n);
    if (options.dynamics == Dynamics::second_order) q_dot = Eigen::Map<const Eigen::VectorXd>(p + n, n);
    if (yp) q_dot = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(yp.get()), n);
  }

  SolverStats counters() const {
    using sundials::check;
    SolverStats s;
    long nfe = 0, nfi = 0, nfeLS = 0, nje = 0, nst = 0, nsetups = 0;
    if (rosenbrock()) {
      const RosenbrockStats& w = rw.stats();
      nst = w.steps;
      nfi = w.rhs_evals;
      nje = w.w_evals;
      nsetups = w.factorizations;
      s.projections = w.projections;
    } else if (options.method == Method::ida) {
      check(IDAGetNumSteps(ida.get(), &nst), "IDAGetNumSteps");
      check(IDAGetNumResEvals(ida.get(), &nfi), "IDAGetNumResEvals");
      check(IDAGetNumLinResEvals(ida.get(), &nfeLS), "IDAGetNumLinResEvals");
      check(IDAGetNumJacEvals(ida.get(), &nje), "IDAGetNumJacEvals");
      check(IDAGetNumLinSolvSetups(ida.get(), &nsetups), "IDAGetNumLinSolvSetups");
    } else if (options.method == Method::bdf) {
      check(CVodeGetNumSteps(cvode.get(), &nst), "CVodeGetNumSteps");
      check(CVodeGetNumRhsEvals(cvode.get(), &nfi), "CVodeGetNumRhsEvals");
      check(CVodeGetNumLinRhsEvals(cvode.get(), &nfeLS), "CVodeGetNumLinRhsEvals");
      check(CVodeGetNumJacEvals(cvode.get(), &nje), "CVodeGetNumJacEvals");
      check(CVodeGetNumLinSolvSetups(cvode.get(), &nsetups), "CVodeGetNumLinSolvSetups");
    } else {
      check(ARKStepGetNumSteps(ark.get(), &nst), "ARKStepGetNumSteps");
      check(ARKStepGetNumRhsEvals(ark.get(), &nfe, &nfi), "ARKStepGetNumRhsEvals");
      check(ARKStepGetNumLinRhsEvals(ark.get(), &nfeLS), "ARKStepGetNumLinRhsEvals");
      check(ARKStepGetNumJacEvals(ark.get(), &nje), "ARKStepGetNumJacEvals");
      check(ARKStepGetNumLinSolvSetups(ark.get(), &nsetups), "ARKStepGetNumLinSolvSetups");
    }
    s.steps = nst;
    s.rhs_evals = nfe + nfi + nfeLS;
    s.jac_evals = nje;
    s.lin_setups = nsetups;
    return s;
  }

  // Restarts the integrator at (t, q, q_dot); throws (caught by Simulator::advance) if SUNDIALS refuses.
  //   BDF: CVodeReInit (its counters restart: added to the totals first).
  //   ESDIRK: ARKStepReset (counters, step size and Newton matrix kept; the first stage's f(t, y) is recomputed
  //           with the current input).
  //   IDA: IDAReInit (counters restart as CVODE's). IDA and the first-order Rosenbrock methods start from q_dot
  //        solved at the current input (a consistent start of the index-1 form).
  void reinit() {
    if (index_one()) update_first_order_rate();
    write_state();
    if (rosenbrock()) {
      if (fresh_step_size) rw.restart();
    } else if (options.method == Method::bdf || options.method == Method::ida) {
      const SolverStats c = counters();
      totals.steps += c.steps;
      totals.rhs_evals += c.rhs_evals;
      totals.jac_evals += c.jac_evals;
      totals.lin_setups += c.lin_setups;
      if (options.method == Method::bdf)
        sundials::check(CVodeReInit(cvode.get(), t, y.get()), "CVodeReInit");
      else
        sundials::check(IDAReInit(ida.get(), t, y.get(), yp.get()), "IDAReInit");
    } else {
      if (fresh_step_size) sundials::check(ARKStepSetInitStep(ark.get(), 0.0), "ARKStepSetInitStep");
      sundials::check(ARKStepReset(ark.get(), t, y.get()), "ARKStepReset");
    }
    need_reinit = false;
    fresh_step_size = false;
  }

  StepResult advance(double dt) {
    if (failed) return {StepStatus::solver_failure, "the simulator failed earlier; reset() or set_state() first"};
    if (!(dt > 0.0) || !std::isfinite(dt))
      return {StepStatus::solver_failure, "advance: dt = " + std::to_string(dt) + ": must be finite and > 0"};
    if (need_reinit) reinit();
    const double t_target = t + dt;
    double t_reached = t;
    last_cvode_error.clear();
    int flag = 0;
    std::string solver_name;
    if (rosenbrock()) {
      double tw = t;
      const std::string why = rw.integrate(*this, tw, rw_y, t_target, options.rel_tol, rw_atol, options.max_steps);
      t_reached = tw;
      if (!why.empty()) {
        flag = -1;
        solver_name = std::string(rw.tableau().name) + ": " + why;
      }
    } else if (options.method == Method::ida) {
      sundials::check(IDASetStopTime(ida.get(), t_target), "IDASetStopTime");
      flag = IDASolve(ida.get(), t_target, &t_reached, y.get(), yp.get(), IDA_NORMAL);
      if (flag < 0) solver_name = "IDA " + sundials::take_flag_name(IDAGetReturnFlagName(flag), "failure");
    } else if (options.method == Method::bdf) {
      sundials::check(CVodeSetStopTime(cvode.get(), t_target), "CVodeSetStopTime");
      flag = CVode(cvode.get(), t_target, y.get(), &t_reached, CV_NORMAL);
      if (flag < 0) solver_name = "CVODE " + sundials::take_flag_name(CVodeGetReturnFlagName(flag), "failure");
    } else {
      sundials::check(ARKStepSetStopTime(ark.get(), t_target), "ARKStepSetStopTime");
      flag = ARKStepEvolve(ark.get(), t_target, y.get(), &t_reached, ARK_NORMAL);
      if (flag < 0) solver_name = "ARKStep " + sundials::take_flag_name(ARKStepGetReturnFlagName(flag), "failure");
    }
    if (flag < 0) {
      failed = true;
      std::string msg = solver_name + " at t = " + std::to_string(t_reached) + " s";
      if (!last_cvode_error.empty()) msg += ": " + last_cvode_error;
      spdlog::warn("simulator: {}", msg);
      t = t_reached;
      return {StepStatus::solver_failure, msg};
    }
    t = t_target;
    read_state();
    // the explicit first-order form solves q_dot here; IDA and the Rosenbrock methods carry it (consistent to tolerance)
    if (options.dynamics == Dynamics::first_order && (options.method == Method::bdf || options.method == Method::esdirk))
      update_first_order_rate();
    if (!all_finite(q) || !all_finite(q_dot)) {
      failed = true;
      const std::string msg = "non-finite state at t = " + std::to_string(t) + " s";
      spdlog::warn("simulator: {}", msg);
      return {StepStatus::non_finite, msg};
    }
    return {};
  }
};

std::string to_string(Dynamics dynamics) {
  return dynamics == Dynamics::first_order ? "first_order" : "second_order";
}

std::string to_string(Method method) {
  switch (method) {
    case Method::rosenbrock_w: return "rosenbrock_w";
    case Method::esdirk: return "esdirk";
    case Method::bdf: return "bdf";
    case Method::ida: return "ida";
    case Method::rodas: return "rodas";
  }
  return "?";
}

const std::map<std::string, Method>& method_names() {
  static const std::map<std::string, Method> names{{"bdf", Method::bdf},
                                                   {"esdirk", Method::esdirk},
                                                   {"rosenbrock_w", Method::rosenbrock_w},
                                                   {"ida", Method::ida},
                                                   {"rodas", Method::rodas}};
  return names;
}

Simulator::Simulator(std::shared_ptr<const rod::RodModel> model, SolverOptions options) {
  if (!model) throw std::invalid_argument("Simulator: null model");
  if (!(options.rel_tol > 0.0) || !(options.abs_tol > 0.0) || options.rate_abs_tol == 0.0)
    throw std::invalid_argument("Simulator: tolerances must be > 0 (rel_tol = " + std::to_string(options.rel_tol) +
                                ", abs_tol = " + std::to_string(options.abs_tol) +
                                ", rate_abs_tol = " + std::to_string(options.rate_abs_tol) + ")");
  if ((options.method == Method::ida || options.method == Method::rodas) && options.dynamics != Dynamics::first_order)
    throw std::invalid_argument("Simulator: method " + to_string(options.method) +
                                " integrates the first-order model (eq. 3) only; dynamics = " + to_string(options.dynamics));
  if (options.dynamics == Dynamics::first_order) {
    // D q_dot - F_drag = f (eq. 3) has a unique q_dot only for D = B^T (int Upsilon dX) B positive definite,
    // Upsilon = eta diag(I, 3J, 3J, 3A, A, A): every section needs a shear viscosity eta > 0.
    for (std::size_t i = 0; i < model->sections.size(); ++i) {
      const rod::Section& sec = model->sections[i];
      if (!(sec.material.eta > 0.0))
        throw std::invalid_argument("model '" + model->name + "': sections[" + std::to_string(i) + "]" +
                                    (sec.name.empty() ? "" : " (" + sec.name + ")") + ".material.shear_viscosity = " +
                                    app::number(sec.material.eta) +
                                    ": the first-order model (eq. 3, D q_dot - F_drag = f) needs D > 0, so a shear "
                                    "viscosity > 0 in every section; use the second-order model for an undamped rod");
    }
  }
  impl_ = std::make_unique<Impl>(std::move(model), options);
  const StaticsResult eq = solve_statics(impl_->model, Eigen::VectorXd::Zero(impl_->model.n_tendons()));
  if (!eq.ok) throw std::runtime_error("Simulator: no unloaded equilibrium for model '" + impl_->model.name + "': " + eq.message);
  impl_->equilibrium = eq.q;
  impl_->q = eq.q;
  impl_->setup();
  reset();
}

Simulator::~Simulator() = default;

void Simulator::set_tensions(const Eigen::VectorXd& tension) {
  const rod::RodModel& m = impl_->model;
  if (tension.size() != m.n_tendons())
    throw std::invalid_argument("set_tensions: " + std::to_string(tension.size()) + " tensions given, the model has " +
                                std::to_string(m.n_tendons()) + " tendons");
  for (int i = 0; i < m.n_tendons(); ++i) {
    const auto& td = m.tendon(i);
    if (!std::isfinite(tension(i)) || tension(i) < td.tension_min || tension(i) > td.tension_max)
      throw std::invalid_argument("set_tensions: tendon " + std::to_string(i) + " (" + td.name + ") = " +
                                  std::to_string(tension(i)) + " N: must be finite and in [" +
                                  std::to_string(td.tension_min) + ", " + std::to_string(td.tension_max) + "] N");
  }
  if (tension != impl_->tension) {
    impl_->tension = tension;
    // a one-step method must at least recompute f at the step start: always reset ARKStep
    const bool multistep = impl_->options.method == Method::bdf || impl_->options.method == Method::ida;
    if (impl_->options.reinit_on_input_change || !multistep) impl_->need_reinit = true;
  }
}

StepResult Simulator::advance(double dt) {
  try {
    return impl_->advance(dt);
  } catch (const std::exception& e) {
    impl_->failed = true;
    return {StepStatus::solver_failure, std::string("advance: ") + e.what()};
  } catch (...) {
    impl_->failed = true;
    return {StepStatus::solver_failure, "advance: unknown exception"};
  }
}

void Simulator::reset() {
  impl_->t = 0.0;
  impl_->tension.setZero();
  set_state(impl_->equilibrium, Eigen::VectorXd::Zero(impl_->n));
}

void Simulator::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) {
  if (q.size() != impl_->n || q_dot.size() != impl_->n)
    throw std::invalid_argument("set_state: q and q_dot must have n_q = " + std::to_string(impl_->n) + " entries");
  impl_->q = q;
  impl_->q_dot = q_dot;
  if (impl_->options.dynamics == Dynamics::first_order) {
    impl_->qdw.setZero();
    impl_->first_order.restart();
    impl_->update_first_order_rate();
  }
  impl_->failed = false;
  impl_->need_reinit = true;
  impl_->fresh_step_size = true;
}

bool Simulator::right_hand_side(const Eigen::VectorXd& y, Eigen::VectorXd& y_dot) {
  if (y.size() != impl_->n_state)
    throw std::invalid_argument("right_hand_side: y has " + std::to_string(y.size()) + " entries, the state " +
                                std::to_string(impl_->n_state));
  y_dot.resize(impl_->n_state);
  return impl_->rhs(y.data(), y_dot.data()) == 0;
}

bool Simulator::first_order_residual(const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, Eigen::VectorXd& r) {
  if (q.size() != impl_->n || q_dot.size() != impl_->n)
    throw std::invalid_argument("first_order_residual: q and q_dot must have n_q = " + std::to_string(impl_->n) +
                                " entries");
  r.resize(impl_->n);
  return impl_->residual(q.data(), q_dot.data(), r.data()) == 0;
}

double Simulator::time() const { return impl_->t; }
const Eigen::VectorXd& Simulator::q() const { return impl_->q; }
Eigen::VectorXd Simulator::q_dot() const { return impl_->q_dot; }
const Eigen::VectorXd& Simulator::tensions() const { return impl_->tension; }
const Eigen::VectorXd& Simulator::equilibrium() const { return impl_->equilibrium; }
const rod::RodModel& Simulator::model() const { return impl_->model; }
const SolverOptions& Simulator::options() const { return impl_->options; }
bool Simulator::failed() const { return impl_->failed; }

TipPose Simulator::tip_pose() const {
  const lie::Pose g = rod::tip_pose(impl_->model, impl_->q);
  TipPose p;
  p.position = g.topRightCorner<3, 1>();
  p.orientation = Eigen::Quaterniond(Eigen::Matrix3d(g.topLeftCorner<3, 3>()));
  p.orientation.normalize();
  return p;
}

SolverStats Simulator::stats() const {
  const SolverStats c = impl_->counters();
  SolverStats s = impl_->totals;
  s.steps += c.steps;
  s.rhs_evals += c.rhs_evals;
  s.jac_evals += c.jac_evals;
  s.lin_setups += c.lin_setups;
  s.projections += c.projections;
  return s;
}

}  // namespace softloop::sim
