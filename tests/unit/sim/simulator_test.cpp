// The Simulator's contract: starts at rest in the unloaded equilibrium, zero-order hold, input checks,
// failure reporting and reset, statistics.
#include "sim/simulator.hpp"

#include "sim/statics.hpp"
#include "../rod/test_models.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace softloop::sim {
namespace {

std::shared_ptr<const rod::RodModel> one_section() { return rod::load_model(test::config_path("octopus-1section.pbtxt")); }

TEST(Simulator, StartsAtRestInTheUnloadedEquilibrium) {
  for (Dynamics dyn : {Dynamics::second_order, Dynamics::first_order}) {
    Simulator sim(one_section(), {.dynamics = dyn});
    EXPECT_EQ(sim.time(), 0.0);
    const Eigen::VectorXd q0 = sim.q();
    EXPECT_LT(sim.q_dot().norm(), 1e-10);
    ASSERT_TRUE(sim.advance(0.5).ok());
    EXPECT_DOUBLE_EQ(sim.time(), 0.5);
    EXPECT_LT((sim.q() - q0).cwiseAbs().maxCoeff(), 1e-6 * q0.cwiseAbs().maxCoeff());
    EXPECT_LT(sim.tip_pose().position.z(), 0.0);  // sagging under gravity (z up)
  }
}

TEST(Simulator, RightHandSideIsTheModelsRate) {
  for (Dynamics dyn : {Dynamics::second_order, Dynamics::first_order}) {
    Simulator sim(one_section(), {.dynamics = dyn});
    const int n = sim.model().n_q();
    const int n_state = dyn == Dynamics::second_order ? 2 * n : n;
    Eigen::VectorXd y = Eigen::VectorXd::Zero(n_state), y_dot;
    // at rest in the unloaded equilibrium: y_dot = 0 (statics converged to a residual < 1e-10)
    y.head(n) = sim.equilibrium();
    ASSERT_TRUE(sim.right_hand_side(y, y_dot));
    ASSERT_EQ(y_dot.size(), n_state);
    EXPECT_LT(y_dot.cwiseAbs().maxCoeff(), 1e-6) << to_string(dyn);
    // pulled by T0: second order, q_dot' = q_dot and an acceleration; first order, the rate the simulator holds
    Eigen::VectorXd T(3);
    T << 1.0, 0.0, 0.0;
    sim.set_tensions(T);
    if (dyn == Dynamics::second_order) y.tail(n).setConstant(0.1);
    ASSERT_TRUE(sim.right_hand_side(y, y_dot));
    if (dyn == Dynamics::second_order) {
      EXPECT_EQ(y_dot.head(n), y.tail(n));
      EXPECT_GT(y_dot.tail(n).cwiseAbs().maxCoeff(), 1.0);
    } else {
      sim.set_state(y, Eigen::VectorXd::Zero(n));
      EXPECT_LT((y_dot - sim.q_dot()).cwiseAbs().maxCoeff(), 1e-10 * sim.q_dot().cwiseAbs().maxCoeff());
      EXPECT_GT(sim.q_dot().cwiseAbs().maxCoeff(), 1e-3);
    }
    EXPECT_THROW(sim.right_hand_side(Eigen::VectorXd::Zero(n_state + 1), y_dot), std::invalid_argument);
  }
}

// The residual form of eq. 3 (IDA, the first-order W-method) vanishes at the explicit form's rate and nowhere else
// nearby: the two forms are one model.
TEST(Simulator, FirstOrderResidualVanishesAtTheRightHandSidesRate) {
  Simulator sim(one_section(), {.dynamics = Dynamics::first_order});
  const int n = sim.model().n_q();
  Eigen::VectorXd T(3);
  T << 1.5, 0.0, 0.7;
  sim.set_tensions(T);
  Eigen::VectorXd q = sim.equilibrium(), rate, r;
  q(1) += 0.3;  // bent away from the equilibrium: a rate of order 1/s
  ASSERT_TRUE(sim.right_hand_side(q, rate));
  ASSERT_GT(rate.cwiseAbs().maxCoeff(), 1e-2);
  ASSERT_TRUE(sim.first_order_residual(q, rate, r));
  Eigen::VectorXd scale = sim.model().K * q;
  EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-10 * scale.cwiseAbs().maxCoeff());
  Eigen::VectorXd off = rate;
  off(0) += 1e-3 * rate.cwiseAbs().maxCoeff();
  ASSERT_TRUE(sim.first_order_residual(q, off, r));
  EXPECT_GT(r.cwiseAbs().maxCoeff(), 1e-6 * scale.cwiseAbs().maxCoeff());
  EXPECT_THROW(sim.first_order_residual(Eigen::VectorXd::Zero(n + 1), rate, r), std::invalid_argument);
}

TEST(Simulator, IdaAndRodasTakeTheFirstOrderModelOnly) {
  for (Method method : {Method::ida, Method::rodas}) {
    try {
      Simulator(one_section(), {.dynamics = Dynamics::second_order, .method = method});
      ADD_FAILURE() << to_string(method) << " took the second-order model";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("method " + to_string(method)), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("second_order"), std::string::npos) << e.what();
    }
    Simulator sim(one_section(), {.dynamics = Dynamics::first_order, .method = method});
    Eigen::VectorXd T(3);
    T << 1.0, 0.0, 0.0;
    sim.set_tensions(T);
    ASSERT_TRUE(sim.advance(0.05).ok()) << to_string(method);
    // the rate the integrator carries is the model's rate at the state it reached (to its tolerance)
    Eigen::VectorXd rate;
    ASSERT_TRUE(sim.right_hand_side(sim.q(), rate));
    EXPECT_LT((sim.q_dot() - rate).cwiseAbs().maxCoeff(), 1e-2 * rate.cwiseAbs().maxCoeff()) << to_string(method);
  }
}

TEST(Simulator, SecondOrderStepSettlesOnTheStaticEquilibrium) {
  Simulator sim(one_section());
  Eigen::VectorXd T(3);
  T << 1.0, 0.0, 0.0;
  sim.set_tensions(T);
  // the bending mode decays at about omega^2 (3 eta / E) / 2 = 1.6 1/s once drag has died out: 10 s to settle
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(sim.advance(0.01).ok());
  const StaticsResult st = solve_statics(sim.model(), T, sim.q());
  ASSERT_TRUE(st.ok);
  EXPECT_LT((sim.q() - st.q).cwiseAbs().maxCoeff(), 1e-4 * st.q.cwiseAbs().maxCoeff());
  const SolverStats s = sim.stats();
  EXPECT_GT(s.steps, 0);
  EXPECT_GT(s.rhs_evals, s.steps);
  EXPECT_GT(s.jac_evals, 0);
}

TEST(Simulator, RejectsBadTensions) {
  Simulator sim(one_section());
  EXPECT_THROW(sim.set_tensions(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  Eigen::VectorXd T(3);
  T << 4.0, 0.0, 0.0;
  EXPECT_THROW(sim.set_tensions(T), std::invalid_argument);
  T << -0.1, 0.0, 0.0;
  EXPECT_THROW(sim.set_tensions(T), std::invalid_argument);
  T << NAN, 0.0, 0.0;
  EXPECT_THROW(sim.set_tensions(T), std::invalid_argument);
  EXPECT_EQ(sim.tensions().norm(), 0.0);
  EXPECT_FALSE(sim.advance(-1.0).ok());
}

TEST(Simulator, ReportsAFailureAndRecoversByReset) {
  // An absurd initial velocity with a tiny step budget: CVODE gives up; the failure is reported, not thrown.
  Simulator sim(one_section(), {.max_steps = 5});
  Eigen::VectorXd q_dot = Eigen::VectorXd::Constant(6, 1e4);
  sim.set_state(sim.q(), q_dot);
  const StepResult r = sim.advance(1.0);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.message.empty());
  EXPECT_TRUE(sim.failed());
  EXPECT_FALSE(sim.advance(0.01).ok());
  sim.reset();
  EXPECT_FALSE(sim.failed());
  EXPECT_EQ(sim.time(), 0.0);
  EXPECT_TRUE(sim.advance(0.001).ok());
}

// The same for the first-order model under every method (IDA and the Rosenbrock methods carry q_dot in the
// integrator): a
// step budget too small for 1 s of a pull on T0 is reported as a failure naming the integrator, the simulator refuses
// to go on, and reset() clears it.
TEST(Simulator, FirstOrderFailuresAreReportedUnderEveryMethod) {
  for (Method method : {Method::bdf, Method::esdirk, Method::rosenbrock_w, Method::ida, Method::rodas}) {
    Simulator sim(one_section(), {.dynamics = Dynamics::first_order, .method = method, .max_steps = 2});
    Eigen::VectorXd T(3);
    T << 3.0, 0.0, 0.0;
    sim.set_tensions(T);
    const StepResult r = sim.advance(1.0);
    EXPECT_FALSE(r.ok()) << to_string(method);
    EXPECT_EQ(r.status, StepStatus::solver_failure) << to_string(method);
    const std::string name = method == Method::bdf ? "CVODE" : method == Method::esdirk ? "ARKStep"
                             : method == Method::ida ? "IDA" : method == Method::rodas ? "RODASPR2" : "ROS34PW2";
    EXPECT_NE(r.message.find(name), std::string::npos) << r.message;
    EXPECT_TRUE(sim.failed()) << to_string(method);
    EXPECT_FALSE(sim.advance(0.01).ok()) << to_string(method);  // refused until reset
    sim.reset();
    EXPECT_FALSE(sim.failed()) << to_string(method);
    EXPECT_EQ(sim.time(), 0.0);
    EXPECT_EQ(sim.q(), sim.equilibrium()) << to_string(method);
  }
}

TEST(Simulator, ZeroOrderHoldIsIndependentOfTheCallPattern) {
  // Advancing 0.2 s in one call or in 20 calls with the same held input gives the same state.
  Eigen::VectorXd T(3);
  T << 0.5, 1.0, 0.0;
  Simulator a(one_section(), {.rel_tol = 1e-9, .abs_tol = 1e-11, .rate_abs_tol = 1e-11});
  Simulator b(one_section(), {.rel_tol = 1e-9, .abs_tol = 1e-11, .rate_abs_tol = 1e-11});
  a.set_tensions(T);
  b.set_tensions(T);
  ASSERT_TRUE(a.advance(0.2).ok());
  for (int k = 0; k < 20; ++k) {
    b.set_tensions(T);  // re-sending the same command must not disturb the integration
    ASSERT_TRUE(b.advance(0.01).ok());
  }
  EXPECT_LT((a.q() - b.q()).cwiseAbs().maxCoeff(), 1e-6 * a.q().cwiseAbs().maxCoeff());
  EXPECT_NEAR(a.time(), b.time(), 1e-12);
  // Not restarted: a restart begins again at order 1 with a tiny step, so it shows in the step count (measured:
  // one call 683 steps, 20 calls 722, restarted at every call 1230). Stopping at the end of each call costs at
  // most a few steps per call.
  std::printf("steps: one call %ld, 20 calls with the command re-sent %ld\n", a.stats().steps, b.stats().steps);
  EXPECT_LE(b.stats().steps, a.stats().steps + 3 * 20) << "re-sending the same command restarted the solver";
  // The check above can fail: a solver restarted at every call (set_state re-initializes it) takes many more steps.
  Simulator c(one_section(), {.rel_tol = 1e-9, .abs_tol = 1e-11, .rate_abs_tol = 1e-11});
  c.set_tensions(T);
  for (int k = 0; k < 20; ++k) {
    c.set_state(Eigen::VectorXd(c.q()), Eigen::VectorXd(c.q_dot()));
    ASSERT_TRUE(c.advance(0.01).ok());
  }
  std::printf("steps: restarted at every call %ld\n", c.stats().steps);
  EXPECT_GT(c.stats().steps, a.stats().steps + 3 * 20 + 200);
}

}  // namespace
}  // namespace softloop::sim
