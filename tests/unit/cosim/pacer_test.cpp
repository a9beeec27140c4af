// Real-time pacing on an injected clock: wall(t) = wall_0 + t / factor.
#include "cosim/pacer.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace softloop::cosim {
namespace {

struct FakeWall {
  Pacer::Clock::time_point now{};
  std::vector<Pacer::Clock::time_point> sleeps;
};

TEST(Pacer, SleepsUntilScaledSimulationTime) {
  FakeWall w;
  Pacer p(
      2.0, [&] { return w.now; },
      [&](Pacer::Clock::time_point until) {
        w.sleeps.push_back(until);
        w.now = until;
      });
  p.start();
  EXPECT_EQ(p.wait_until(10'000'000), 0);  // 10 ms of simulation at x2 = 5 ms of wall time
  ASSERT_EQ(w.sleeps.size(), 1u);
  EXPECT_EQ(w.sleeps[0] - Pacer::Clock::time_point{}, std::chrono::milliseconds(5));
  EXPECT_EQ(p.now_sim(), 10'000'000);
}

TEST(Pacer, ReportsLatenessWithoutSleeping) {
  FakeWall w;
  Pacer p(
      1.0, [&] { return w.now; }, [&](Pacer::Clock::time_point until) { w.sleeps.push_back(until); });
  p.start();
  w.now += std::chrono::milliseconds(30);
  EXPECT_EQ(p.wait_until(10'000'000), 20'000'000);  // 20 ms late
  EXPECT_TRUE(w.sleeps.empty());
}

TEST(Pacer, RejectsNonPositiveFactor) {
  EXPECT_THROW(Pacer(0.0), std::invalid_argument);
  EXPECT_THROW(Pacer(-1.0), std::invalid_argument);
}

TEST(Pacer, RejectsNonFiniteAndTooSlowFactors) {
  EXPECT_THROW(Pacer(std::nan("")), std::invalid_argument);
  EXPECT_THROW(Pacer(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(Pacer(1e-9), std::invalid_argument);
  EXPECT_NO_THROW({ Pacer p(kMinRealTimeFactor); });
}

// At the slowest factor one 10 ms step is 10 s of wall time; a stop request ends the wait within one slice.
TEST(Pacer, AStopRequestEndsTheWaitWithinOneSlice) {
  FakeWall w;
  Pacer p(
      kMinRealTimeFactor, [&] { return w.now; },
      [&](Pacer::Clock::time_point until) {
        w.sleeps.push_back(until);
        w.now = until;
      });
  p.start();
  int polls = 0;
  EXPECT_EQ(p.wait_until(10'000'000, [&] { return ++polls > 3; }), 0);
  ASSERT_EQ(w.sleeps.size(), 3u);
  EXPECT_EQ(w.now - Pacer::Clock::time_point{}, 3 * Pacer::kStopPollPeriod);
  // without a stop request the same wait sleeps in slices up to the target
  w.sleeps.clear();
  EXPECT_EQ(p.wait_until(10'000'000, [] { return false; }), 0);
  EXPECT_EQ(w.now - Pacer::Clock::time_point{}, std::chrono::seconds(10));
  EXPECT_EQ(w.sleeps.size(), 200u - 3u);
}

TEST(Pacer, RealClockHoldsTheRate) {
  Pacer p(10.0);  // 100 ms of simulation in 10 ms of wall time
  p.start();
  const auto t0 = Pacer::Clock::now();
  for (int k = 1; k <= 10; ++k) p.wait_until(k * 10'000'000LL);
  const auto wall = Pacer::Clock::now() - t0;
  EXPECT_GE(wall, std::chrono::milliseconds(10));
  EXPECT_LT(wall, std::chrono::milliseconds(200));  // generous: a loaded 2-core machine
}

}  // namespace
}  // namespace softloop::cosim
