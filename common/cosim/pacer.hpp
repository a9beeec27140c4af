#pragma once
// Real-time pacing: holds simulation time to wall time x a real-time factor.
//   wall(t) = wall_0 + t / factor     (t simulation time since the start, factor > 0)
// The clock and the sleep are injectable so that the pacing is unit-tested without sleeping. A wait sleeps in
// slices of at most kStopPollPeriod and ends early when asked to stop, so that a signal is served within that
// slice whatever the factor (at 0.001 a 10 ms macro step lasts 10 s of wall time).

#include <chrono>
#include <functional>

#include "cosim/time.hpp"

namespace softloop::cosim {

// The slowest pacing accepted: one simulated millisecond per wall-clock second.
inline constexpr double kMinRealTimeFactor = 1e-3;

// Real time: the DDS deadline of a topic published every `sim_period` of simulation time at `factor`: the
// wall period times kDeadlineSlack (a sample may come one period late before it counts as a miss).
inline constexpr double kDeadlineSlack = 2.0;
std::chrono::nanoseconds deadline_period(SimTime sim_period, double factor);

class Pacer {
 public:
  static constexpr std::chrono::milliseconds kStopPollPeriod{50};
  using Clock = std::chrono::steady_clock;
  using NowFn = std::function<Clock::time_point()>;
  using SleepFn = std::function<void(Clock::time_point)>;

  // factor finite and >= kMinRealTimeFactor (1 = real time, 2 = twice as fast). Throws std::invalid_argument
  // otherwise.
  explicit Pacer(double factor, NowFn now = Clock::now, SleepFn sleep_until = default_sleep);

  // Starts the wall clock: simulation time 0 is now.
  void start();
  // Sleeps until wall(t), or until stop_requested() (polled every kStopPollPeriod) is true. Returns how late
  // [ns of wall time] the call came (0 when on time or stopped).
  std::int64_t wait_until(SimTime t, const std::function<bool()>& stop_requested = nullptr);
  // The simulation time that corresponds to now.
  SimTime now_sim() const;
  double factor() const { return factor_; }

 private:
  static void default_sleep(Clock::time_point until);
  Clock::time_point wall_of(SimTime t) const;

  double factor_;
  NowFn now_;
  SleepFn sleep_until_;
  Clock::time_point start_{};
};

}  // namespace softloop::cosim
