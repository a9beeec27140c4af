#pragma once
// The latency of the feedback loop in real time, measured by the physics on its own clock: from the wall time
// it published the RobotState a measurement was sampled from, to the wall time the TendonCommand reacting to
// that measurement arrived (TendonCommand.measurement_time_ns names the measurement). One sample per command:
//   latency = t_wall(command received) - t_wall(newest RobotState stamped <= measurement_time published)
// It spans sensing, the controller and three transport hops (state, pose, command); the command then takes
// effect at the next macro-step boundary. Thread-safe: states are recorded by the stepping thread, commands by
// the transport thread.

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "cosim/time.hpp"

namespace softloop::cosim {

// Upper edges of the histogram's bins [us], 1-2-5 steps from 10 us to 100 ms; a last bin holds what is above.
inline constexpr std::array<double, 13> kLatencyBinEdgesUs{10,   20,   50,    100,   200,   500,   1'000,
                                                            2'000, 5'000, 10'000, 20'000, 50'000, 100'000};

struct LatencySummary {
  std::uint64_t samples = 0;
  double p50_us = 0, p99_us = 0, max_us = 0;  // [us]
  // histogram[i]: samples in (edge[i-1], edge[i]] (edge[-1] = 0); histogram[13]: above the last edge
  std::array<std::uint64_t, kLatencyBinEdgesUs.size() + 1> histogram{};
};

// The report counter of histogram bin i: "loop_latency_le_10us" ... "loop_latency_above_100000us".
inline std::string latency_bin_counter(std::size_t i) {
  const bool last = i >= kLatencyBinEdgesUs.size();
  const auto edge = static_cast<long long>(kLatencyBinEdgesUs[last ? kLatencyBinEdgesUs.size() - 1 : i]);
  return std::string(last ? "loop_latency_above_" : "loop_latency_le_") + std::to_string(edge) + "us";
}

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
