// First bending frequency of the cylindrical 418 mm cantilever in vacuum: the PCS
// linearization at the straight state, K v = omega^2 M v, converges toward Euler-Bernoulli
// omega_1 = 1.8751^2 sqrt(E J / (rho A L^4)) as pieces increase.
#include "rod/config.hpp"
#include "rod/data.hpp"
#include "rod/dynamics.hpp"
#include "../rod/test_models.hpp"
#include "record.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>

namespace softloop::rod {
namespace {

double first_frequency(int pieces, const std::string& mask) {
  const auto m = parse_model(test::one_section(0.418, 0.0138, pieces, mask, ""), "cantilever");
  RodData data(*m);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m->n_q());
  dynamics(*m, zero, zero, data);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(m->K, data.M);
  return std::sqrt(eig.eigenvalues().minCoeff());
}

TEST(Frequency, ConvergesToEulerBernoulli) {
  // omega_1 = 1.8751^2 sqrt(E J / (rho A L^4)), from the parsed model's material and geometry
  const auto model = parse_model(test::one_section(0.418, 0.0138, 1, "", ""), "cantilever");
  const Section& sec = model->sections.front();
  const double R = sec.radius_base, L = sec.length, A = M_PI * R * R, J = M_PI * std::pow(R, 4) / 4;
  const double omega_eb = 1.8751 * 1.8751 * std::sqrt(sec.material.E * J / (sec.material.rho * A * std::pow(L, 4)));
  // The README's values (relative error against Euler-Bernoulli, %), each to its last printed digit:
  // bending-only (Kirchhoff) pieces converge to Euler-Bernoulli; all six strains to a Timoshenko beam with
  // rotary inertia, slightly below it (shear and rotary inertia lower it by about (R/L)^2 ~ 1e-3), so there
  // the error changes sign and the differences between successive refinements shrink instead.
  const int pieces[] = {1, 2, 4, 8, 16};
  const double kirchhoff_pct[] = {27.1, 5.01, 1.16, 0.24, 0.013};
  const double six_pct[] = {26.8, 4.81, 0.97, 0.05, -0.18};
  const double half_digit[] = {0.05, 0.005, 0.005, 0.005, 0.0005};
  const double half_digit6[] = {0.05, 0.005, 0.005, 0.005, 0.005};
  double previous = 1e9, previous6 = 0.0, previous_change = 1e9;
  for (int i = 0; i < 5; ++i) {
    const double omega = first_frequency(pieces[i], "strains: [KAPPA_X, KAPPA_Y, KAPPA_Z]");
    const double omega6 = first_frequency(pieces[i], "");
    const double error_pct = 100 * (omega - omega_eb) / omega_eb;
    const double error6_pct = 100 * (omega6 - omega_eb) / omega_eb;
    std::printf("pieces %2d: omega_1 = %.5f rad/s (Kirchhoff, error %.4f %%), %.5f rad/s (six strains, error %.4f %%); "
                "Euler-Bernoulli %.5f\n", pieces[i], omega, error_pct, omega6, error6_pct, omega_eb);
    test::record("kirchhoff_error_pct_" + std::to_string(pieces[i]), error_pct);
    test::record("six_strain_error_pct_" + std::to_string(pieces[i]), error6_pct);
    EXPECT_NEAR(error_pct, kirchhoff_pct[i], half_digit[i]) << pieces[i] << " pieces";
    EXPECT_NEAR(error6_pct, six_pct[i], half_digit6[i]) << pieces[i] << " pieces";
    EXPECT_LT(std::abs(error_pct), previous) << pieces[i] << " pieces";
    if (i > 0) {
      const double change = std::abs(omega6 - previous6);
      EXPECT_LT(change, previous_change) << pieces[i] << " pieces";
      previous_change = change;
    }
    previous = std::abs(error_pct);
    previous6 = omega6;
  }
  test::record("euler_bernoulli_rad_s", omega_eb);
  EXPECT_NEAR(omega_eb, 1.4013, 5e-5);  // the README's reference value, from the model's E, rho, R, L
}

}  // namespace
}  // namespace softloop::rod
