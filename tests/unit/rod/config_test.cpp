// Loading the shipped models, and bad files rejected with a message naming the file, the field and the value.
#include "rod/config.hpp"

#include "test_models.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace softloop::rod {
namespace {

TEST(Config, LoadsTheShippedReferenceArms) {
  const auto one = load_model(test::config_path("octopus-1section.pbtxt"));
  EXPECT_EQ(one->n_q(), 6);
  EXPECT_EQ(one->n_tendons(), 3);
  EXPECT_NEAR(one->length(), 0.098, 1e-15);
  EXPECT_EQ(one->tendon(0).tension_max, 3.0);
  EXPECT_NEAR(one->sections[0].material.G, 110e3 / 3, 1e-9);
  // gravity along body +y of the straight arm: the base frame maps body +y to world -z (down)
  const Eigen::Vector3d g_body = one->base.topLeftCorner<3, 3>().transpose() * one->gravity;
  EXPECT_NEAR(g_body.y(), 9.81, 1e-12);
  EXPECT_NEAR(g_body.x(), 0.0, 1e-12);
  EXPECT_NEAR(g_body.z(), 0.0, 1e-12);
  for (const char* name : {"octopus-4section-tapered.pbtxt", "octopus-4section-cylindrical.pbtxt"}) {
    const auto four = load_model(test::config_path(name));
    EXPECT_EQ(four->n_q(), 24) << name;
    EXPECT_NEAR(four->length(), 0.418, 1e-12) << name;
    for (const auto& p : four->pieces) EXPECT_EQ(p.tendons.size(), p.section == 0 ? 3u : 0u) << name;
  }
  const auto tapered = load_model(test::config_path("octopus-4section-tapered.pbtxt"));
  EXPECT_NEAR(tapered->sections[3].radius_base, 0.0054, 1e-15);
}

TEST(Config, StiffnessAndDampingOfAPiece) {
  const auto m = parse_model(test::one_section(0.1, 0.01, 2, "", ""), "inline");
  const double A = M_PI * 1e-4, J = M_PI * 1e-8 / 4, I = 2 * J, E = 110e3, G = E / 3, L = 0.05;
  ASSERT_EQ(m->pieces.size(), 2u);
  EXPECT_NEAR(m->pieces[0].K(0, 0), L * G * I, 1e-15);
  EXPECT_NEAR(m->pieces[0].K(1, 1), L * E * J, 1e-15);
  EXPECT_NEAR(m->pieces[1].K(3, 3), L * E * A, 1e-12);
  EXPECT_NEAR(m->pieces[1].D(4, 4), L * 300 * A, 1e-12);
  EXPECT_NEAR(m->pieces[1].D(2, 2), L * 300 * 3 * J, 1e-15);
}

TEST(Config, TaperIntegratesStiffnessExactly) {
  // R(s) = R0 + (R1 - R0) s / L: int E pi R^4 / 4 ds has a closed form
  const auto m = parse_model(test::one_section(0.1, 0.01, 1, "radius_tip: 0.005", ""), "inline");
  const double R0 = 0.01, R1 = 0.005, L = 0.1;
  const double int_R4 = L * (std::pow(R1, 5) - std::pow(R0, 5)) / (5 * (R1 - R0));
  EXPECT_NEAR(m->pieces[0].K(1, 1), 110e3 * M_PI / 4 * int_R4, 1e-14);
}

TEST(Config, StrainMaskSelectsCoordinates) {
  const auto m = parse_model(test::one_section(0.1, 0.01, 3, "strains: [KAPPA_Y, KAPPA_Z, NU_X]", ""), "inline");
  EXPECT_EQ(m->n_q(), 9);
  EXPECT_EQ(m->pieces[1].q_offset, 3);
  EXPECT_EQ(m->pieces[1].B(1, 0), 1.0);
  EXPECT_EQ(m->pieces[1].B(3, 2), 1.0);
}

void expect_error(const std::string& text, const std::string& field, const std::string& value) {
  try {
    parse_model(text, "bad.pbtxt");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.pbtxt"), std::string::npos) << msg;
    EXPECT_NE(msg.find(field), std::string::npos) << msg;
    EXPECT_NE(msg.find(value), std::string::npos) << msg;
  }
}

TEST(Config, RejectsBadFields) {
  expect_error("name: \"x\"", "sections", "[]");
  expect_error(test::one_section(-0.1, 0.01, 1, "", ""), "sections[0].length", "-0.1");
  expect_error(test::one_section(0.1, 0.0, 1, "", ""), "sections[0].radius_base", "0");
  expect_error(test::one_section(0.1, 0.01, 0, "", ""), "sections[0].pieces", "0");
  expect_error(test::one_section(0.1, 0.01, 1, "radius_tip: -1", ""), "sections[0].radius_tip", "-1");
  expect_error(test::one_section(0.1, 0.01, 1, "strains: [KAPPA_Y, KAPPA_Y]", ""), "sections[0].strains[1]", "KAPPA_Y");
  expect_error("sections { length: 0.1 radius_base: 0.01 material { youngs_modulus: 1e5 poisson_ratio: 0.6 density: 1000 } }",
               "sections[0].material.poisson_ratio", "0.6");
  expect_error("sections { length: 0.1 radius_base: 0.01 material { youngs_modulus: 1e5 poisson_ratio: -1 density: 1000 } }",
               "sections[0].material.poisson_ratio", "-1");
  expect_error("sections { length: 0.1 radius_base: 0.01 material { youngs_modulus: 0 density: 1000 } }",
               "sections[0].material.youngs_modulus", "0");
  expect_error("sections { length: 0.1 radius_base: 0.01 material { youngs_modulus: 1e5 density: 1000 shear_viscosity: -3 } }",
               "sections[0].material.shear_viscosity", "-3");
  expect_error("sections { length: 0.1 radius_base: 0.01 }", "sections[0].material", "<absent>");
  expect_error(test::one_section(0.1, 0.01, 1, "", "tendons { offset: 0.012 tension_max: 1 }"), "tendons[0].offset", "0.012");
  expect_error(test::one_section(0.1, 0.01, 1, "", "tendons { offset: 0.005 tension_min: 2 tension_max: 1 }"),
               "tendons[0].tension_max", "1");
  expect_error(test::one_section(0.1, 0.01, 1, "", "tendons { offset: 0.005 tension_min: -1 tension_max: 1 }"),
               "tendons[0].tension_min", "-1");
  expect_error(test::one_section(0.1, 0.01, 1, "", "tendons { offset: 0.005 sections: 2 tension_max: 1 }"),
               "tendons[0].sections", "2");
  expect_error(test::one_section(0.1, 0.01, 1, "", "water { density: -1 }"), "water.density", "-1");
  expect_error(test::one_section(0.1, 0.01, 1, "", "base_orientation { w: 2 }"), "base_orientation", "2");
  expect_error(test::one_section(0.1, 0.01, 1, "", "quadrature_points: 0"), "quadrature_points", "0");
  expect_error(test::one_section(0.1, 0.01, 1, "", "gravity { x: nan }"), "gravity.x", "nan");
  expect_error("sections { length: 0.1 ", "parse error", "line 1");
  expect_error("sections { lenght: 0.1 }", "parse error", "lenght");
  // found with the fuzz target: 5 sections of 1000 pieces took 4 s and 255 MB to build, more ran out of memory
  expect_error(test::one_section(0.1, 0.01, 17, "", ""), "sections = 102 coordinates", "at most 96");
  EXPECT_NO_THROW(parse_model(test::one_section(0.1, 0.01, 16, "", ""), "ok.pbtxt"));
}

TEST(Config, MissingFileNamesThePath) {
  try {
    load_model("/nonexistent/arm.pbtxt");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/arm.pbtxt"), std::string::npos);
  }
}

}  // namespace
}  // namespace softloop::rod
