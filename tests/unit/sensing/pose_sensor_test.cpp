// The sensor model: exact sampling instants and latency, seeded noise with the configured statistics,
// drops at the configured rate, jitter within bounds and in order.
#include "sensing/pose_sensor.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "cosim/lockstep.hpp"

namespace softloop::sensing {
namespace {

using cosim::PoseMeasurement;
using cosim::RobotState;
using cosim::SimTime;

// Feeds a state every 1 ms with tip x = t [s] (so the sampled instant can be read back), y = 1, z = -1,
// and advances the sensor to each state time; returns every delivered measurement.
std::vector<PoseMeasurement> run(const SensorOptions& o, SimTime duration, SimTime state_period = 1'000'000) {
  PoseSensor sensor(o);
  std::vector<PoseMeasurement> out;
  for (SimTime t = 0; t < duration; t += state_period) {
    RobotState s;
    s.sim_time_ns = t;
    s.tip_position = {cosim::to_seconds(t), 1.0, -1.0};
    sensor.on_state(s);
    sensor.advance_to(t, out);
  }
  return out;
}

TEST(PoseSensor, SamplesAtItsRateWithZeroLatency) {
  SensorOptions o;
  o.rate_hz = 100;
  const auto out = run(o, 1'000'000'000);
  ASSERT_EQ(out.size(), 100u);  // duration x rate
  for (std::size_t n = 0; n < out.size(); ++n) {
    EXPECT_EQ(out[n].sample_time_ns, static_cast<SimTime>(n) * 10'000'000);
    EXPECT_EQ(out[n].delivery_time_ns, out[n].sample_time_ns);
    EXPECT_EQ(out[n].position[0], cosim::to_seconds(out[n].sample_time_ns));  // noise-free: the exact state
    EXPECT_EQ(out[n].seq, n);
  }
}

TEST(PoseSensor, RateThatDoesNotDivideTheStateRateSamplesAndHolds) {
  SensorOptions o;
  o.rate_hz = 300;  // instants every 3.333 ms against states every 1 ms
  const auto out = run(o, 1'000'000'000);
  ASSERT_EQ(out.size(), 300u);
  const cosim::RateGrid g(300);
  for (std::size_t n = 0; n < out.size(); ++n) {
    const SimTime t_n = g.time_of(static_cast<std::int64_t>(n));
    EXPECT_EQ(out[n].sample_time_ns, t_n);
    // the newest state at or before t_n: floor to the 1 ms state grid
    EXPECT_EQ(out[n].position[0], cosim::to_seconds(t_n / 1'000'000 * 1'000'000));
  }
}

TEST(PoseSensor, FixedLatencyDelaysEverySampleExactly) {
  SensorOptions o;
  o.rate_hz = 100;
  o.latency_ns = 30'000'000;
  PoseSensor sensor(o);
  std::vector<PoseMeasurement> out;
  for (SimTime t = 0; t < 1'000'000'000; t += 1'000'000) {
    RobotState s;
    s.sim_time_ns = t;
    s.tip_position = {cosim::to_seconds(t), 0, 0};
    sensor.on_state(s);
    const std::size_t before = out.size();
    sensor.advance_to(t, out);
    for (std::size_t i = before; i < out.size(); ++i) {
      EXPECT_EQ(out[i].delivery_time_ns, out[i].sample_time_ns + o.latency_ns);
      EXPECT_EQ(out[i].delivery_time_ns, t);  // delivered at exactly sample + L, not a step later
    }
  }
  EXPECT_EQ(out.size(), 97u);  // the last three are still in flight at t = 0.999 s
  EXPECT_EQ(sensor.in_flight(), 3u);
}

TEST(PoseSensor, NoiseHasZeroMeanAndTheConfiguredSigma) {
  SensorOptions o;
  o.rate_hz = 1000;
  o.noise_sigma = 0.002;
  o.seed = 42;
  const auto out = run(o, 20'000'000'000);  // 20000 samples
  ASSERT_EQ(out.size(), 20000u);
  const double truth[3] = {0, 1.0, -1.0};
  for (int axis = 0; axis < 3; ++axis) {
    double sum = 0, sum2 = 0;
    for (const auto& m : out) {
      const double e = m.position[axis] - (axis == 0 ? cosim::to_seconds(m.sample_time_ns) : truth[axis]);
      sum += e;
      sum2 += e * e;
    }
    const double n = static_cast<double>(out.size());
    const double mean = sum / n;
    const double sigma = std::sqrt(sum2 / n - mean * mean);
    // mean ~ N(0, sigma^2/n): 5 standard errors; sigma within 5 % (its standard error is sigma/sqrt(2n) = 0.5 %)
    EXPECT_LT(std::abs(mean), 5 * o.noise_sigma / std::sqrt(n)) << "axis " << axis;
    EXPECT_NEAR(sigma, o.noise_sigma, 0.05 * o.noise_sigma) << "axis " << axis;
  }
}

TEST(PoseSensor, SameSeedSameSamplesOtherSeedOtherSamples) {
  SensorOptions o;
  o.rate_hz = 100;
  o.noise_sigma = 0.001;
  o.drop_probability = 0.2;
  o.jitter_ns = 5'000'000;
  o.seed = 7;
  const auto a = run(o, 2'000'000'000);
  const auto b = run(o, 2'000'000'000);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position);
    EXPECT_EQ(a[i].delivery_time_ns, b[i].delivery_time_ns);
    EXPECT_EQ(a[i].seq, b[i].seq);
  }
  o.seed = 8;
  const auto c = run(o, 2'000'000'000);
  EXPECT_NE(a.front().position, c.front().position);
}

TEST(PoseSensor, DropsAtTheConfiguredRateAndKeepsTheNoiseStream) {
  SensorOptions o;
  o.rate_hz = 1000;
  o.noise_sigma = 0.001;
  o.drop_probability = 0.25;
  o.seed = 3;
  const auto out = run(o, 10'000'000'000);  // 10000 instants
  const double kept = static_cast<double>(out.size()) / 10000.0;
  // binomial: standard error sqrt(p(1-p)/n) = 0.43 %; allow 5 of them
  EXPECT_NEAR(kept, 0.75, 5 * std::sqrt(0.25 * 0.75 / 10000));
  // seq counts dropped samples too: it increases strictly, and its gaps are the drops
  for (std::size_t i = 1; i < out.size(); ++i) ASSERT_GT(out[i].seq, out[i - 1].seq);
  EXPECT_LE(out.back().seq, 9999u);
  // the noise of a kept sample does not depend on the drop probability
  SensorOptions no_drop = o;
  no_drop.drop_probability = 0;
  const auto all = run(no_drop, 10'000'000'000);
  for (const auto& m : out) EXPECT_EQ(m.position, all[m.seq].position);
}

TEST(PoseSensor, JitterStaysWithinBoundsAndInOrder) {
  SensorOptions o;
  o.rate_hz = 100;
  o.latency_ns = 20'000'000;
  o.jitter_ns = 15'000'000;  // more than a sampling period: order must still hold
  o.seed = 5;
  const auto out = run(o, 5'000'000'000);
  ASSERT_GT(out.size(), 400u);
  SimTime max_extra = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const SimTime delay = out[i].delivery_time_ns - out[i].sample_time_ns;
    EXPECT_GE(delay, o.latency_ns);
    if (i > 0) {
      EXPECT_GE(out[i].delivery_time_ns, out[i - 1].delivery_time_ns);
    }
    max_extra = std::max(max_extra, delay - o.latency_ns);
  }
  EXPECT_GT(max_extra, 10'000'000);  // the jitter is really there
}

// The cadence the sensor declares to the lockstep (cosim/lockstep.hpp, rule 5) is what it delivers, step by step,
// with a state per 10 ms step as the physics sends; with drops or jitter it declares nothing.
TEST(PoseSensor, DeclaredCadenceIsWhatItDelivers) {
  constexpr SimTime h = 10'000'000;
  for (const double rate : {100.0, 50.0, 1000.0, 33.25, 300.0}) {
    for (const SimTime latency : {SimTime{0}, SimTime{15'000'000}, SimTime{20'000'000}}) {
      SensorOptions o;
      o.rate_hz = rate;
      o.latency_ns = latency;
      o.noise_sigma = 0.001;
      PoseSensor sensor(o);
      ASSERT_EQ(sensor.cadence().kind, cosim::CadenceKind::every_instant);
      std::vector<PoseMeasurement> out;
      for (std::uint64_t k = 0; k < 80; ++k) {
        RobotState s;
        s.sim_time_ns = static_cast<SimTime>(k) * h;
        sensor.on_state(s);
        sensor.advance_to(s.sim_time_ns, out);
        ASSERT_EQ(out.size(), cosim::declared_count(sensor.cadence(), h, k))
            << rate << " Hz, latency " << latency << " ns, step " << k;
      }
    }
  }
  SensorOptions drops;
  drops.drop_probability = 0.1;
  EXPECT_FALSE(PoseSensor(drops).cadence().declared());
  SensorOptions jitter;
  jitter.jitter_ns = 1'000'000;
  EXPECT_FALSE(PoseSensor(jitter).cadence().declared());
}

TEST(PoseSensor, RejectsBadOptionsNamingThem) {
  const auto expect_bad = [](SensorOptions o, const std::string& fragment) {
    try {
      PoseSensor s(o);
      FAIL() << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  SensorOptions o;
  o.rate_hz = 0;
  expect_bad(o, "rate = 0");
  o = {};
  o.noise_sigma = -1;
  expect_bad(o, "noise sigma = -1");
  o = {};
  o.drop_probability = 1;
  expect_bad(o, "drop probability = 1");
  o = {};
  o.latency_ns = -1'000'000;
  expect_bad(o, "latency = -0.001");
}

}  // namespace
}  // namespace softloop::sensing
