#include "sim/statics.hpp"

#include "rod/data.hpp"
#include "rod/dynamics.hpp"
#include "rod/tendon.hpp"
#include "sim/finite.hpp"
#include "sim/sundials.hpp"

#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace softloop::sim {

namespace {

struct Problem {
  const rod::RodModel& model;
  rod::RodData data;
  Eigen::VectorXd tension;    // the full tensions [N]
  double load = 1.0;          // lambda: the factor on the tensions
  double dead_load = 1.0;     // the factor on gravity and the tip wrench (lambda from straight, 1 from rest)
  Eigen::VectorXd q;
  bool scale_dead_load = false;  // continuation: dead_load follows lambda
};

// r = K q - lambda tau(q; T) - mu (F_gravity + F_tip)   (tau is linear in T: lambda tau(T) = tau(lambda T))
void residual(Problem& p, Eigen::VectorXd& r) {
  rod::static_forces(p.model, p.q, p.data);
  rod::tendon_forces(p.model, p.q, p.tension, p.data.tau);
  r.noalias() = p.model.K * p.q;
  r -= p.load * p.data.tau + p.dead_load * (p.data.F_gravity + p.data.F_tip);
}

int kinsol_residual(N_Vector u, N_Vector f, void* user) {
  auto& p = *static_cast<Problem*>(user);
  const int n = p.model.n_q();
  p.q = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(u), n);
  Eigen::VectorXd r(n);
  residual(p, r);
  if (!all_finite(r)) return 1;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(f), n) = r;
  return 0;
}

void silent(int, const char*, const char*, char*, void*) {}

// One KINSOL solve at the current load from p.q. Returns the KINSOL flag (negative on failure, with the reason
// in `message`), adds the Newton iterations to `iters`.
int kinsol_solve(Problem& p, SUNContext ctx, double fnormtol, long& iters, std::string& message) {
  using sundials::check;
  const int n = p.model.n_q();
  try {
    const sundials::Vector u = sundials::serial_vector(n, ctx);
    const sundials::Vector scale = sundials::serial_vector(n, ctx);
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(u.get()), n) = p.q;
    N_VConst(1.0, scale.get());
    const sundials::Matrix A(sundials::check_created(SUNDenseMatrix(n, n, ctx), "SUNDenseMatrix"));
    const sundials::LinearSolver LS(sundials::check_created(SUNLinSol_Dense(u.get(), A.get(), ctx), "SUNLinSol_Dense"));
    const sundials::KinsolMem kin(sundials::check_created(KINCreate(ctx), "KINCreate"));
    check(KINInit(kin.get(), kinsol_residual, u.get()), "KINInit");
    check(KINSetUserData(kin.get(), &p), "KINSetUserData");
    check(KINSetLinearSolver(kin.get(), LS.get(), A.get()), "KINSetLinearSolver");
    check(KINSetFuncNormTol(kin.get(), fnormtol), "KINSetFuncNormTol");
    check(KINSetScaledStepTol(kin.get(), 1e-15), "KINSetScaledStepTol");
    check(KINSetNumMaxIters(kin.get(), 200), "KINSetNumMaxIters");
    check(KINSetMaxSetupCalls(kin.get(), 1), "KINSetMaxSetupCalls");  // exact Newton: a fresh Jacobian every iteration
    check(KINSetErrHandlerFn(kin.get(), silent, nullptr), "KINSetErrHandlerFn");
    const int flag = KINSol(kin.get(), u.get(), KIN_LINESEARCH, scale.get(), scale.get());
    long nni = 0;
    check(KINGetNumNonlinSolvIters(kin.get(), &nni), "KINGetNumNonlinSolvIters");
    iters += nni;
    if (flag < 0)
      message = "KINSOL " + sundials::take_flag_name(KINGetReturnFlagName(flag), "failure") + " (flag " +
                std::to_string(flag) + ")";
    p.q = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(u.get()), n);
    return flag;
  } catch (const std::runtime_error& e) {
    message = e.what();
    return KIN_MEM_FAIL;
  }
}

}  // namespace

Eigen::VectorXd statics_residual(const rod::RodModel& model, const Eigen::VectorXd& tension, const Eigen::VectorXd& q) {
  Problem p{model, rod::RodData(model), tension, 1.0, 1.0, q};
  Eigen::VectorXd r(model.n_q());
  residual(p, r);
  return r;
}

namespace {

// Natural-parameter continuation in lambda from the equilibrium `p.q` at lambda = 0 to lambda = 1, with a secant
// predictor and an adaptive step: doubled after an easy corrector (<= 4 Newton iterations), quartered after a
// failure, given up below kMinStep. On return p.q is the last equilibrium reached and `reached` its lambda.
constexpr double kMinStep = 1e-7;
constexpr int kMaxContinuationSteps = 2000;

bool continuation(Problem& p, SUNContext ctx, double fnormtol, StaticsResult& result, double& reached) {
  double lambda = 0.0, step = 1.0, lambda_prev = 0.0;
  Eigen::VectorXd q = p.q, q_prev = p.q;
  bool have_prev = false;
  reached = 0.0;
  for (int k = 0; k < kMaxContinuationSteps && lambda < 1.0; ++k) {
    const double target = std::min(1.0, lambda + step);
    // secant predictor along the path: q(target) ~ q + (target - lambda) dq/dlambda
    p.q = have_prev ? Eigen::VectorXd(q + (target - lambda) / (lambda - lambda_prev) * (q - q_prev)) : q;
    p.load = target;
    if (p.scale_dead_load) p.dead_load = target;
    const long before = result.iterations;
    std::string message;
    const int flag = kinsol_solve(p, ctx, fnormtol, result.iterations, message);
    ++result.continuation_steps;
    if (flag >= 0 && all_finite(p.q)) {
      q_prev = q;
      lambda_prev = lambda;
      q = p.q;
      lambda = target;
      have_prev = true;
      if (result.iterations - before <= 4) step = std::min(1.0, 2.0 * step);
    } else {
      result.message = message;
      step *= 0.25;
      if (step < kMinStep) break;
    }
  }
  p.q = q;
  p.load = lambda;
  if (p.scale_dead_load) p.dead_load = lambda;
  reached = lambda;
  return lambda >= 1.0;
}

}  // namespace

StaticsResult solve_statics(const rod::RodModel& model, const Eigen::VectorXd& tension, const Eigen::VectorXd& q_guess) {
  const int n = model.n_q();
  StaticsResult result;
  Problem p{model, rod::RodData(model), tension, 1.0, 1.0, Eigen::VectorXd::Zero(n)};
  // Force scale for the tolerance: the load at the straight arm and the stiffness.
  Eigen::VectorXd r(n);
  residual(p, r);
  const double scale = std::max(r.lpNorm<Eigen::Infinity>(), 1e-6 * model.K.diagonal().maxCoeff());
  const double fnormtol = 1e-13 * scale;
  // The current q under the full load => res.q, res.residual; `reached` is the load fraction it was found at.
  auto at_full_load = [&](StaticsResult& res, double reached) {
    p.scale_dead_load = false;
    p.load = 1.0;
    p.dead_load = 1.0;
    residual(p, r);
    res.q = p.q;
    res.residual = r.lpNorm<Eigen::Infinity>();
    res.load_reached = reached;
  };
  auto accept = [&](StaticsResult& res) {
    at_full_load(res, 1.0);
    return std::isfinite(res.residual) && res.residual <= 1e-8 * scale;
  };

  sundials::Context ctx;
  std::string message;
  // 1. Newton from the guess at the full load (the guess is usually a nearby equilibrium).
  if (q_guess.size() == n) {
    p.q = q_guess;
    if (kinsol_solve(p, ctx, fnormtol, result.iterations, message) >= 0 && accept(result)) {
      result.ok = true;
      return result;
    }
  }
  // 2. From rest: the equilibrium under gravity and the tip wrench alone (itself by continuation from straight),
  //    then continuation in the tensions.
  // 3. If that fails (or there are no tensions): from straight, continuation in all loads together.
  double reached = 0.0;
  const bool tensions = tension.size() > 0 && tension.size() == model.n_tendons() && tension.cwiseAbs().maxCoeff() > 0.0;
  if (tensions) {
    p.q.setZero();
    p.tension.setZero();
    p.scale_dead_load = true;
    double rest_reached = 0.0;
    if (continuation(p, ctx, fnormtol, result, rest_reached)) {
      p.tension = tension;
      p.scale_dead_load = false;
      p.dead_load = 1.0;
      if (continuation(p, ctx, fnormtol, result, reached) && accept(result)) {
        result.ok = true;
        result.message.clear();
        return result;
      }
    }
    p.tension = tension;
  }
  const double from_rest = reached;
  p.q.setZero();
  p.scale_dead_load = true;
  if (continuation(p, ctx, fnormtol, result, reached) && accept(result)) {
    result.ok = true;
    result.message.clear();
    return result;
  }
  at_full_load(result, reached);
  std::string why = "no equilibrium found: load continuation from straight stopped at " + std::to_string(reached) +
                    " of the full load";
  if (tensions) why += " (from rest: " + std::to_string(from_rest) + " of the tensions)";
  if (!result.message.empty()) why += "; last Newton failure: " + result.message;
  result.message = why;
  return result;
}

}  // namespace softloop::sim
