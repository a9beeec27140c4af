// The model's strain domain (rod/strain_domain.hpp): the stretch of the centre line and of every tendon path at a
// state, and the check of a configuration's tension range against it on load.
#include "rod/strain_domain.hpp"

#include "rod/config.hpp"
#include "test_models.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace softloop::rod {
namespace {

// The reference section (E = 110 kPa, R = 13.8 mm) with one tendon at d = 9 mm on body +y: the static arc at
// tension T stretches the tendon's path to lambda = 1 - T (1/(E A) + d^2/(E J)), so the bound is
// T* = (1 - kMinStretch) / (1/(E A) + d^2/(E J)) = 12.18 N.
double one_tendon_bound() {
  const double E = 110e3, R = 0.0138, d = 0.009, A = M_PI * R * R, J = M_PI * std::pow(R, 4) / 4;
  return (1.0 - kMinStretch) / (1.0 / (E * A) + d * d / (E * J));
}

std::string one_tendon(double tension_max) {
  std::ostringstream t;
  t.precision(17);
  t << "tendons { offset: 0.009 angle_deg: 0 tension_min: 0 tension_max: " << tension_max << " }\n";
  return test::one_section(0.098, 0.0138, 1, "", t.str());
}

std::string error_of(const std::string& text) {
  try {
    parse_model(text, "arm.pbtxt");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(StrainDomain, MinStretchReadsTheCentreLineAndEveryTendonPath) {
  const auto m = parse_model(test::one_section(0.098, 0.0138, 1, "", test::kThreeTendons), "three");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  // lambda(r) = nu_x + kappa_y r_z - kappa_z r_y; T0 at (0, 9 mm, 0), T1 at (0, 0, 9 mm), T2 at (0, -9 mm, 0)
  q(3) = -0.1;  // nu_x = 0.9
  q(2) = 50.0;  // kappa_z [1/m]: T0's side shortened by 0.45, T2's lengthened
  Stretch s = min_stretch(*m, q);
  EXPECT_NEAR(s.lambda, 0.9 - 50.0 * 0.009, 1e-12);
  EXPECT_EQ(s.tendon, 0);
  EXPECT_EQ(s.piece, 0);
  EXPECT_FALSE(in_domain(s));
  EXPECT_NE(describe(*m, s).find("the path of tendon T0 in piece 0 (section 0) is at stretch 0.45"), std::string::npos)
      << describe(*m, s);
  q(2) = 0.0;
  q(1) = 50.0;  // kappa_y: lambda(T1) = 0.9 + 50 * 0.009, lambda(T0) = lambda(T2) = lambda(centre) = 0.9
  s = min_stretch(*m, q);
  EXPECT_NEAR(s.lambda, 0.9, 1e-12);
  EXPECT_TRUE(in_domain(s));
  q(1) = -50.0;  // T1's side shortened
  EXPECT_EQ(min_stretch(*m, q).tendon, 1);
  q.setZero();
  q(3) = -0.6;  // the centre line at 0.4 of its length
  s = min_stretch(*m, q);
  EXPECT_EQ(s.tendon, -1);
  EXPECT_FALSE(in_domain(s));
  EXPECT_NE(describe(*m, s).find("the centre line"), std::string::npos);
}

TEST(StrainDomain, ATensionRangePastTheStaticArcBoundIsRefusedOnLoad) {
  const double bound = one_tendon_bound();
  EXPECT_NEAR(bound, 12.18, 0.01);
  EXPECT_EQ(error_of(one_tendon(0.999 * bound)), "");
  const std::string e = error_of(one_tendon(1.001 * bound));
  EXPECT_NE(e.find("arm.pbtxt: tendons[0].tension_max = "), std::string::npos) << e;
  EXPECT_NE(e.find("outside the model's domain"), std::string::npos) << e;
  // the message gives the bound, to the digits app::number prints
  const auto at = e.find("may reach at most ");
  ASSERT_NE(at, std::string::npos) << e;
  EXPECT_NEAR(std::stod(e.substr(at + 18)), bound, 1e-9 * bound) << e;
}

TEST(StrainDomain, TheShippedArmWithFiftyNewtonsIsRefused) {
  // the probe of issue 14: tension_max 50 on the single section; 25 N already compresses T0's side to nothing
  std::ifstream in(test::config_path("octopus-1section.pbtxt"));
  std::stringstream text;
  text << in.rdbuf();
  std::string fifty = text.str();
  std::size_t n = 0;
  for (auto at = fifty.find("tension_max: 3"); at != std::string::npos; at = fifty.find("tension_max: 3", at)) {
    fifty.replace(at, 14, "tension_max: 50");
    ++n;
  }
  ASSERT_EQ(n, 3u);
  const std::string e = error_of(fifty);
  EXPECT_NE(e.find("tension_max = 50: outside the model's domain"), std::string::npos) << e;
  // the shipped ranges (0-3 N) are inside, every tendon at its maximum at once included
  EXPECT_EQ(error_of(text.str()), "");
}

TEST(StrainDomain, OpposedTendonsAreTakenAtTheirWorstCorner) {
  // T0 and T2 on opposite sides: for T0's path, T2's tension lengthens it (c_2 < 0) and is taken at its minimum,
  // so a large tension_min of T2 alone does not make T0's range acceptable. Bound for T0 alone: 12.18 N.
  const std::string both =
      "tendons { offset: 0.009 angle_deg: 0 tension_min: 0 tension_max: 12 }\n"
      "tendons { offset: 0.009 angle_deg: 180 tension_min: 0 tension_max: 12 }\n";
  EXPECT_EQ(error_of(test::one_section(0.098, 0.0138, 1, "", both)), "");
  // T1 at 90 degrees compresses the centre line and every path by T/(E A): 12 N on T0 and 12 N on T1 is outside
  const std::string crossed =
      "tendons { offset: 0.009 angle_deg: 0 tension_min: 0 tension_max: 12 }\n"
      "tendons { offset: 0.009 angle_deg: 90 tension_min: 0 tension_max: 12 }\n";
  EXPECT_NE(error_of(test::one_section(0.098, 0.0138, 1, "", crossed)).find("outside the model's domain"),
            std::string::npos);
}

}  // namespace
}  // namespace softloop::rod
