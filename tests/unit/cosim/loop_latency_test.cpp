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

// Bins of 1-2-5 steps: (0, 10], (10, 20], ... (50 ms, 100 ms], then above; an edge belongs to the bin it closes.
TEST(LoopLatency, TheHistogramBinsEverySampleByItsUpperEdge) {
  LoopLatency l;
  const LoopLatency::WallTime w0{};
  l.on_state(0, w0);
  for (const int us : {5, 10, 11, 150, 200, 201, 99'999, 100'000, 100'001, 2'000'000}) {
    l.on_command(0, w0 + microseconds(us));
  }
  const LatencySummary s = l.summary();
  ASSERT_EQ(s.histogram.size(), kLatencyBinEdgesUs.size() + 1);
  EXPECT_EQ(s.histogram[0], 2u);   // 5, 10 us: <= 10 us
  EXPECT_EQ(s.histogram[1], 1u);   // 11 us: <= 20 us
  EXPECT_EQ(s.histogram[4], 2u);   // 150, 200 us: <= 200 us
  EXPECT_EQ(s.histogram[5], 1u);   // 201 us: <= 500 us
  EXPECT_EQ(s.histogram[12], 2u);  // 99.999, 100 ms: <= 100 ms
  EXPECT_EQ(s.histogram[13], 2u);  // above 100 ms
  std::uint64_t total = 0;
  for (const auto n : s.histogram) total += n;
  EXPECT_EQ(total, s.samples);
  EXPECT_EQ(latency_bin_counter(0), "loop_latency_le_10us");
  EXPECT_EQ(latency_bin_counter(12), "loop_latency_le_100000us");
  EXPECT_EQ(latency_bin_counter(13), "loop_latency_above_100000us");
}

}  // namespace
}  // namespace softloop::cosim
