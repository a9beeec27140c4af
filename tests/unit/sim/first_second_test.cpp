// The paper's first-order model (M and C dropped) against the full second-order one for a constant input:
// the same equilibrium (the static one); no overshoot for the first order, overshoot for the second in
// lightly damped water.
#include "sim/simulator.hpp"

#include "sim/statics.hpp"
#include "../rod/test_models.hpp"
#include "record.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace softloop::sim {
namespace {

struct Response {
  Eigen::VectorXd q_final;
  double peak = 0.0;  // max over time of the tip displacement along its final direction, / final displacement
  bool monotone = true;
  double period = 0.0;  // [s] mean time between successive maxima of the displacement (0: fewer than two)
  double gap = 0.0;     // max |q_final - q_statics| / max |q_statics| [-]
};

Response step_response(Dynamics dyn, double duration) {
  // tight tolerances: the test is about the models, not the integrator's 1e-4 wiggles
  Simulator sim(rod::load_model(test::config_path("octopus-1section.pbtxt")),
                {.dynamics = dyn, .rel_tol = 1e-8, .abs_tol = 1e-10, .rate_abs_tol = 1e-10});
  const Eigen::Vector3d p0 = sim.tip_pose().position;
  Eigen::VectorXd T(3);
  T << 1.0, 0.0, 0.0;
  const StaticsResult st = solve_statics(sim.model(), T, sim.q());
  EXPECT_TRUE(st.ok);
  Simulator probe(rod::load_model(test::config_path("octopus-1section.pbtxt")));
  probe.set_state(st.q, Eigen::VectorXd::Zero(st.q.size()));
  const Eigen::Vector3d p_final = probe.tip_pose().position;
  const Eigen::Vector3d dir = (p_final - p0) / (p_final - p0).squaredNorm();
  sim.set_tensions(T);
  Response r;
  double last = 0.0, before_last = 0.0;
  std::vector<double> maxima;  // [s] times of the local maxima of d (sampled every 5 ms)
  const double dt = 0.005;
  for (int k = 0; k < static_cast<int>(duration / dt); ++k) {
    EXPECT_TRUE(sim.advance(dt).ok());
    const double d = (sim.tip_pose().position - p0).dot(dir);
    r.peak = std::max(r.peak, d);
    if (d < last - 1e-9) r.monotone = false;
    if (k >= 2 && last > before_last && last >= d && last > 1.0 + 1e-3) maxima.push_back(k * dt);
    before_last = last;
    last = d;
  }
  if (maxima.size() >= 2) r.period = (maxima.back() - maxima.front()) / static_cast<double>(maxima.size() - 1);
  r.q_final = sim.q();
  const double gap = (r.q_final - st.q).cwiseAbs().maxCoeff() / st.q.cwiseAbs().maxCoeff();
  std::printf("%s order: peak %.4f of the final displacement, %s, period %.4f s, relative distance to statics %.2e\n",
              dyn == Dynamics::first_order ? "first" : "second", r.peak, r.monotone ? "monotone" : "not monotone",
              r.period, gap);
  r.gap = gap;
  return r;
}

TEST(FirstVersusSecondOrder, SameEquilibriumAndOvershootOnlyForSecondOrder) {
  const Response first = step_response(Dynamics::first_order, 2.0);
  const Response second = step_response(Dynamics::second_order, 10.0);
  // The README: "second order overshoots (peak 1.59x final), period 0.31-0.32 s; first order monotone, no
  // overshoot; both within 3e-8 of the statics solution".
  test::record("first_order_statics_gap", first.gap);
  test::record("second_order_statics_gap", second.gap);
  test::record("second_order_peak", second.peak);
  test::record("second_order_period_s", second.period);
  EXPECT_LT(first.gap, 3e-8);
  EXPECT_LT(second.gap, 3e-8);
  EXPECT_LT((first.q_final - second.q_final).cwiseAbs().maxCoeff(), 6e-8 * first.q_final.cwiseAbs().maxCoeff());
  EXPECT_LE(first.peak, 1.0 + 1e-6);
  EXPECT_TRUE(first.monotone);
  EXPECT_EQ(first.period, 0.0);  // no maximum above the final value: no ringing
  EXPECT_NEAR(second.peak, 1.59, 0.005);
  EXPECT_GE(second.period, 0.31);
  EXPECT_LE(second.period, 0.32);
}

}  // namespace
}  // namespace softloop::sim
