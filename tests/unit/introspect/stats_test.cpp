#include "introspect/stats.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace softloop::introspect {
namespace {

TEST(PeriodStats, ExactGridGivesItsRateAndNoSpread) {
  std::vector<std::int64_t> t;
  for (int i = 0; i <= 1000; ++i) t.push_back(5'000'000'000LL + i * 1'000'000LL);  // 1 kHz
  const auto s = period_stats(t);
  EXPECT_EQ(s.periods, 1000u);
  EXPECT_NEAR(s.rate_hz, 1000.0, 1e-9);
  EXPECT_NEAR(s.min_s, 1e-3, 1e-15);
  EXPECT_NEAR(s.max_s, 1e-3, 1e-15);
  EXPECT_NEAR(s.std_s, 0.0, 1e-15);
}

TEST(PeriodStats, AlternatingPeriodsGiveMeanMinMaxAndStd) {
  // periods 1 ms, 3 ms, 1 ms, 3 ms: mean 2 ms, std 1 ms
  const auto s = period_stats({0, 1'000'000, 4'000'000, 5'000'000, 8'000'000});
  EXPECT_NEAR(s.mean_s, 2e-3, 1e-15);
  EXPECT_NEAR(s.rate_hz, 500.0, 1e-9);
  EXPECT_NEAR(s.min_s, 1e-3, 1e-15);
  EXPECT_NEAR(s.max_s, 3e-3, 1e-15);
  EXPECT_NEAR(s.std_s, 1e-3, 1e-15);
}

TEST(PeriodStats, FewerThanTwoTimestampsOrRepeatsGiveNothing) {
  EXPECT_EQ(period_stats({}).periods, 0u);
  EXPECT_EQ(period_stats({7}).rate_hz, 0.0);
  EXPECT_EQ(period_stats({7, 7}).periods, 0u);  // non-positive periods are skipped
}

TEST(Percentiles, NearestRank) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);  // 1..100, unsorted
  const auto p = percentiles(v);
  EXPECT_EQ(p.count, 100u);
  EXPECT_EQ(p.p50, 50.0);
  EXPECT_EQ(p.p90, 90.0);
  EXPECT_EQ(p.p99, 99.0);
  EXPECT_EQ(p.max, 100.0);
  EXPECT_EQ(percentiles({4.0}).p50, 4.0);
  EXPECT_EQ(percentiles({}).count, 0u);
}

TEST(Bandwidth, BytesPerSecondOverTheWindow) {
  // 11 messages of 100 B, 10 ms apart: 10 periods of 0.1 s in all carry 1000 B after the first
  std::vector<std::uint64_t> b(11, 100);
  std::vector<std::int64_t> t;
  for (int i = 0; i <= 10; ++i) t.push_back(i * 10'000'000LL);
  const auto bw = bandwidth(b, t);
  EXPECT_EQ(bw.bytes, 1100u);
  EXPECT_DOUBLE_EQ(bw.bytes_per_message, 100.0);
  EXPECT_NEAR(bw.bytes_per_second, 10000.0, 1e-6);
  EXPECT_THROW(bandwidth({1}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace softloop::introspect
