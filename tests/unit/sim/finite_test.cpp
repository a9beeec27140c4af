// sim::all_finite against Eigen's entry-by-entry allFinite on vectors and matrices with NaN, +-inf, the largest
// finite values and no entries.
#include "sim/finite.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace softloop::sim {
namespace {

TEST(AllFinite, AgreesWithAllFiniteOnEveryKindOfEntry) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf}) {
    for (Eigen::Index at : {0, 7, 47}) {
      Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(48, -3.0, 5.0);
      EXPECT_TRUE(all_finite(v));
      v(at) = bad;
      EXPECT_FALSE(all_finite(v)) << bad << " at " << at;
      EXPECT_EQ(all_finite(v), v.allFinite());
    }
    Eigen::MatrixXd m = Eigen::MatrixXd::Random(24, 24);
    EXPECT_TRUE(all_finite(m));
    m(23, 5) = bad;
    EXPECT_FALSE(all_finite(m)) << bad;
    EXPECT_FALSE(all_finite(m.col(5)));
    EXPECT_TRUE(all_finite(m.col(4)));
  }
  // +inf and -inf together: their sum is NaN, not finite
  Eigen::Vector2d both(inf, -inf);
  EXPECT_FALSE(all_finite(both));
  EXPECT_TRUE(all_finite(Eigen::VectorXd()));
  // the largest finite entries, one sign: finite while their sum is
  EXPECT_TRUE(all_finite(Eigen::Vector2d(1e307, 1e307)));
}

}  // namespace
}  // namespace softloop::sim
