// Energy: undamped and without water the total energy is conserved; with damping
// (and water) the energy lost equals the integral of the dissipated power q_dot^T D q_dot - q_dot^T F_drag.
#include "sim/simulator.hpp"

#include "rod/data.hpp"
#include "rod/energy.hpp"
#include "../rod/test_models.hpp"
#include "record.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace softloop::sim {
namespace {

// Two pieces, gravity across the arm, released straight with a push: all six strains move.
std::shared_ptr<const rod::RodModel> model(double eta, bool water, int pieces = 2) {
  return rod::parse_model(test::one_section(0.098, 0.0138, pieces, "", std::string("gravity { y: 9.81 }\n") +
                                                                      (water ? test::kWater : ""), eta),
                          "energy");
}

Eigen::VectorXd push(int n) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = (n % 6 == 0 && i % 6 >= 3 ? 0.02 : 2.0) * std::sin(1.0 + i);  // strains [1/m] or [-] per s
  return v;
}

// BDF is slightly dissipative on undamped oscillations: the drift falls in proportion to the tolerance
// (measured: 6e-7 at rel_tol 1e-11, 1.1e-7 at 1e-12 over 5 s for the bending/torsion arm below), so the
// tight tolerances are part of the test. The six-strain arm adds undamped axial and shear modes near
// 1e3 rad/s that take ~4e4 steps per second to resolve: it is checked over 1 s.
double energy_drift(const std::shared_ptr<const rod::RodModel>& m, double duration, double rel_tol) {
  rod::RodData data(*m);
  Simulator sim(m, {.rel_tol = rel_tol, .abs_tol = rel_tol * 1e-2, .rate_abs_tol = rel_tol * 1e-2});
  sim.set_state(Eigen::VectorXd::Zero(m->n_q()), push(m->n_q()));
  const rod::Energy e0 = rod::energy(*m, sim.q(), sim.q_dot(), data);
  const double scale = std::abs(e0.kinetic) + std::abs(e0.elastic) + std::abs(e0.gravity);
  double worst = 0.0;
  for (int k = 0; k < static_cast<int>(std::lround(duration / 0.1)); ++k) {
    EXPECT_TRUE(sim.advance(0.1).ok());
    const rod::Energy e = rod::energy(*m, sim.q(), sim.q_dot(), data);
    worst = std::max(worst, std::abs(e.total() - e0.total()) / scale);
  }
  return worst;
}

TEST(Energy, ConservedWithoutDampingOrWater) {
  const auto kirchhoff = rod::parse_model(
      test::one_section(0.098, 0.0138, 1, "strains: [KAPPA_X, KAPPA_Y, KAPPA_Z]", "gravity { y: 9.81 }\n", 0.0), "energy");
  const double drift = energy_drift(kirchhoff, 5.0, 1e-12);
  std::printf("undamped energy drift over 5 s (bending + torsion): %.3g (relative)\n", drift);
  test::record("undamped_drift_bending", drift);
  EXPECT_LT(drift, 3 * 1.53e-7);  // the README: 1.53e-7
  const double drift6 = energy_drift(model(0.0, false, 2), 1.0, 1e-11);
  std::printf("undamped energy drift over 1 s (six strains, 2 pieces): %.3g (relative)\n", drift6);
  test::record("undamped_drift_six_strains", drift6);
  EXPECT_LT(drift6, 3 * 1.01e-7);  // the README: 1.01e-7
}

void check_balance(bool water) {
  const auto m = model(300.0, water);
  rod::RodData data(*m);
  Simulator sim(m, {.rel_tol = 1e-10, .abs_tol = 1e-12, .rate_abs_tol = 1e-12});
  sim.set_state(Eigen::VectorXd::Zero(m->n_q()), push(m->n_q()));
  const double E0 = rod::energy(*m, sim.q(), sim.q_dot(), data).total();
  // Simpson's rule on the dissipated power, 2 * 2000 intervals over 1 s
  const int intervals = 4000;
  const double h = 1.0 / intervals;
  double loss = 0.0;
  double P_prev = rod::dissipation(*m, sim.q(), sim.q_dot(), data);
  for (int k = 0; k < intervals / 2; ++k) {
    ASSERT_TRUE(sim.advance(h).ok());
    const double P_mid = rod::dissipation(*m, sim.q(), sim.q_dot(), data);
    ASSERT_TRUE(sim.advance(h).ok());
    const double P_end = rod::dissipation(*m, sim.q(), sim.q_dot(), data);
    loss += h / 3.0 * (P_prev + 4.0 * P_mid + P_end);
    P_prev = P_end;
  }
  const double E1 = rod::energy(*m, sim.q(), sim.q_dot(), data).total();
  EXPECT_GT(loss, 0.0);
  // the README: relative gap 2.1e-7 without water, 8.9e-6 with it
  const double gap = std::abs(E0 - E1 - loss) / loss;
  test::record("relative_gap", gap);
  EXPECT_LT(gap, 3 * (water ? 8.9e-6 : 2.1e-7)) << (water ? "with water" : "without water");
  std::printf("energy balance %s: lost %.9g J, dissipated %.9g J, relative gap %.3g\n", water ? "(water)" : "(no water)",
              E0 - E1, loss, std::abs(E0 - E1 - loss) / loss);
}

TEST(Energy, DampedLossEqualsDissipation) { check_balance(false); }
TEST(Energy, DampedLossEqualsDissipationInWater) { check_balance(true); }

}  // namespace
}  // namespace softloop::sim
