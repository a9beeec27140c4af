#pragma once
// The latency of the feedback loop in real time, measured by the physics on its own clock: from the wall time
// it published the RobotState a measurement was sampled from, to the wall time the TendonCommand reacting to
// that measurement arrived (TendonCommand.measurement_time_ns names the measurement). One sample per command:
//   latency = t_wall(command received) - t_wall(newest RobotState stamped <= measurement_time published)
// It spans sensing, the controller and three transport hops (state, pose, command); the command then takes
// effect at the next macro-step boundary. Thread-safe: states are recorded by the stepping thread, commands by
// the transport thread.

#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <utility>
#include <vector>

#include "cosim/time.hpp"

namespace softloop::cosim {

struct LatencySummary {
  std::uint64_t samples = 0;
  double p50_us = 0, p99_us = 0, max_us = 0;  // [us]
};

class LoopLatency {
 public:
  using WallTime = std::chrono::steady_clock::time_point;

  // The RobotState of simulation time t [ns] was published at `wall`. Keeps the newest `history` states.
  void on_state(SimTime t, WallTime wall);
  // A command reacting to the measurement sampled at `measurement_time` [ns] arrived at `wall`. Ignored if
  // measurement_time < 0 (a command that reacts to no measurement) or older than every state kept.
  void on_command(SimTime measurement_time, WallTime wall);

  LatencySummary summary() const;

 private:
  static constexpr std::size_t history = 4096;
  mutable std::mutex mutex_;
  std::deque<std::pair<SimTime, WallTime>> published_;  // by simulation time
  std::vector<double> latencies_us_;                    // [us]
};

}  // namespace softloop::cosim
