// The loop latency: from the state a measurement was sampled from to the command reacting to it.
#include "cosim/loop_latency.hpp"

#include <gtest/gtest.h>

namespace softloop::cosim {
namespace {

using std::chrono::microseconds;

TEST(LoopLatency, CountsFromTheNewestStateAtOrBeforeTheMeasurement) {
  LoopLatency l;
  const LoopLatency::WallTime w0{};
  l.on_state(0, w0);
  l.on_state(10'000'000, w0 + microseconds(10'000));
  l.on_state(20'000'000, w0 + microseconds(20'000));
  l.on_command(10'000'000, w0 + microseconds(10'300));  // reacts to the state of t = 10 ms: 300 us
  l.on_command(15'000'000, w0 + microseconds(10'500));  // a sample between states: the state of 10 ms, 500 us
  l.on_command(20'000'000, w0 + microseconds(20'100));  // 100 us
  l.on_command(-1, w0 + microseconds(30'000));          // reacts to no measurement: ignored
  l.on_command(-5, w0);
  const LatencySummary s = l.summary();
  EXPECT_EQ(s.samples, 3u);
  EXPECT_DOUBLE_EQ(s.p50_us, 300.0);
  EXPECT_DOUBLE_EQ(s.p99_us, 500.0);
  EXPECT_DOUBLE_EQ(s.max_us, 500.0);
}

TEST(LoopLatency, IgnoresAMeasurementOlderThanEveryStateKept) {
  LoopLatency l;
  const LoopLatency::WallTime w0{};
  l.on_state(10'000'000, w0);
  l.on_command(5'000'000, w0 + microseconds(1));
  EXPECT_EQ(l.summary().samples, 0u);
  EXPECT_EQ(l.summary().p99_us, 0.0);
}

TEST(LoopLatency, PercentilesAreNearestRank) {
  LoopLatency l;
  const LoopLatency::WallTime w0{};
  l.on_state(0, w0);
  for (int i = 1; i <= 200; ++i) l.on_command(0, w0 + microseconds(i));
  const LatencySummary s = l.summary();
  EXPECT_EQ(s.samples, 200u);
  EXPECT_DOUBLE_EQ(s.p50_us, 100.0);
  EXPECT_DOUBLE_EQ(s.p99_us, 198.0);
  EXPECT_DOUBLE_EQ(s.max_us, 200.0);
}

}  // namespace
}  // namespace softloop::cosim
