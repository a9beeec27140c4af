#pragma once
// The tip-position sensor of softloop-sensing: samples the physics' tip pose on its own rate grid, adds
// zero-mean Gaussian noise, drops samples at random, and delivers each after a latency (fixed, plus optional
// uniform jitter), all in simulation time and all seeded, so that a run is reproducible sample for sample.
//
//   sample n at t_n = floor(n * 1e9 / rate) [ns]: the newest RobotState with sim_time <= t_n (sample and hold)
//   p_n = x_tip(t_n) + sigma * [z_x, z_y, z_z],  z ~ N(0, 1) independent        (noise stream)
//   dropped with probability p_drop                                             (drop stream)
//   delivered at d_n = max(t_n + L + j_n, d_{n-1}),  j_n ~ U{0, …, J} [ns]         (jitter stream; FIFO)
// The three streams are derived from one seed, so that changing the drop probability leaves the noise alone.

#include <cstdint>
#include <optional>
#include <vector>

#include "cosim/delay_line.hpp"
#include "cosim/messages.hpp"
#include "random/random.hpp"
#include "cosim/time.hpp"

namespace softloop::sensing {

struct SensorOptions {
  double rate_hz = 100.0;          // [Hz] sampling rate
  double noise_sigma = 0.0;        // [m] standard deviation of the noise on each axis, >= 0
  double drop_probability = 0.0;   // [-] in [0, 1)
  cosim::SimTime latency_ns = 0;   // [ns] L >= 0
  cosim::SimTime jitter_ns = 0;    // [ns] J >= 0: extra delay uniform in [0, J]
  std::uint64_t seed = 1;          // [-]
};

// Throws std::invalid_argument naming the field and value if an option is out of range.
void validate(const SensorOptions& options);

class PoseSensor {
 public:
  explicit PoseSensor(SensorOptions options);

  // The newest physics state (states must come in time order); samples every instant before its time first.
  void on_state(const cosim::RobotState& state);
  // Samples every instant <= t not sampled yet, then moves the measurements due at <= t to `delivered`
  // (robot_id and seq left for the publisher; seq here counts every sample, dropped ones included).
  void advance_to(cosim::SimTime t, std::vector<cosim::PoseMeasurement>& delivered);

  // What it publishes, for the lockstep to count without StepAcks (cosim/lockstep.hpp, rule 5): every instant's
  // sample at the first step t_k >= t_n + L, if it neither drops nor jitters; not declared otherwise.
  cosim::OutputCadence cadence() const;

  std::uint64_t sampled() const { return sampled_; }   // [-] instants sampled, dropped included
  std::uint64_t dropped() const { return dropped_; }   // [-]
  std::size_t in_flight() const { return line_.size(); }

 private:
  void sample_until(cosim::SimTime t);  // samples every instant <= t with the held state

  SensorOptions options_;
  cosim::RateGrid grid_;
  random::Stream noise_;
  random::Stream drop_;
  random::Stream jitter_;
  std::optional<cosim::RobotState> held_;
  std::int64_t next_ = 0;  // index of the next instant on grid_
  cosim::DelayLine<cosim::PoseMeasurement> line_;
  cosim::SimTime last_delivery_ = INT64_MIN;
  std::uint64_t sampled_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace softloop::sensing
