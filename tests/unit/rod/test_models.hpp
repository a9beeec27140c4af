#pragma once
// Model texts shared by the rod and sim tests (Protobuf text format, idl/rod_model.proto).
#include "rod/config.hpp"

#include <Eigen/Core>

#include <memory>
#include <random>
#include <string>
#include <vector>

namespace softloop::test {

inline std::string config_path(const std::string& name) { return std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/configs/" + name; }

// One section of the reference material; `extra` is appended at top level, `section_extra` inside the section.
inline std::string one_section(double length, double radius, int pieces, const std::string& section_extra,
                               const std::string& extra, double eta = 300.0) {
  return "name: \"test\"\nsections { length: " + std::to_string(length) + " radius_base: " + std::to_string(radius) +
         " pieces: " + std::to_string(pieces) +
         " material { youngs_modulus: 110e3 poisson_ratio: 0.5 shear_viscosity: " + std::to_string(eta) +
         " density: 1080 } " + section_extra + " }\n" + extra;
}

inline const char* kWater = "water { density: 1022 drag_tangential: 0.01 drag_normal: 2.5 added_mass_normal: 1.5 }\n";
inline const char* kThreeTendons =
    "tendons { offset: 0.009 angle_deg: 0 tension_min: 0 tension_max: 3 }\n"
    "tendons { offset: 0.009 angle_deg: 90 tension_min: 0 tension_max: 3 }\n"
    "tendons { offset: 0.009 angle_deg: 180 tension_min: 0 tension_max: 3 }\n";

// Normal entries of standard deviation `scale`.
inline Eigen::VectorXd random_vector(int n, std::mt19937& rng, double scale) {
  std::normal_distribution<double> d(0.0, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = d(rng);
  return v;
}

// Arms with what the shipped ones leave out, for the force tests: gravity across a base turned 90° about y, a tip
// wrench of every component; in water with three pieces and four points, with a strain mask, and without water.
inline std::vector<std::shared_ptr<const rod::RodModel>> force_test_arms() {
  const std::string gravity =
      "gravity { x: 0 y: 0 z: -9.81 }\nbase_orientation { w: 0.7071067811865476 x: 0 y: 0.7071067811865476 z: 0 }\n";
  const std::string tip = "tip_force { x: 0.01 y: -0.02 z: 0.03 }\ntip_moment { x: 0.001 y: 0.002 z: -0.001 }\n";
  return {rod::parse_model(one_section(0.2, 0.01, 3, "", std::string(kWater) + gravity + tip + "quadrature_points: 4\n"),
                           "water"),
          rod::parse_model(one_section(0.2, 0.01, 2, "strains: [KAPPA_Y, KAPPA_Z, NU_X]", std::string(kWater) + gravity + tip),
                           "mask"),
          rod::parse_model(one_section(0.2, 0.01, 2, "", gravity + tip), "vacuum")};
}

}  // namespace softloop::test
