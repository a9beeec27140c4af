#include "cosim/pacer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

namespace softloop::cosim {

Pacer::Pacer(double factor, NowFn now, SleepFn sleep_until)
    : factor_(factor), now_(std::move(now)), sleep_until_(std::move(sleep_until)) {
  if (!std::isfinite(factor) || !(factor >= kMinRealTimeFactor)) {
    throw std::invalid_argument("real-time factor = " + std::to_string(factor) + ": must be a finite number >= " +
                                std::to_string(kMinRealTimeFactor));
  }
}

std::chrono::nanoseconds deadline_period(SimTime sim_period, double factor) {
  return std::chrono::nanoseconds(std::llround(kDeadlineSlack * static_cast<double>(sim_period) / factor));
}

void Pacer::default_sleep(Clock::time_point until) { std::this_thread::sleep_until(until); }

void Pacer::start() { start_ = now_(); }

Pacer::Clock::time_point Pacer::wall_of(SimTime t) const {
  // wall(t) = wall_0 + t / factor
  return start_ + std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(static_cast<double>(t) / factor_)));
}

std::int64_t Pacer::wait_until(SimTime t, const std::function<bool()>& stop_requested) {
  const auto target = wall_of(t);
  const auto now = now_();
  if (now >= target) return std::chrono::duration_cast<std::chrono::nanoseconds>(now - target).count();
  if (!stop_requested) {
    sleep_until_(target);
    return 0;
  }
  for (auto at = now; at < target && !stop_requested(); at = now_()) sleep_until_(std::min(target, at + kStopPollPeriod));
  return 0;
}

SimTime Pacer::now_sim() const {
  const auto dt = std::chrono::duration_cast<std::chrono::nanoseconds>(now_() - start_).count();
  return static_cast<SimTime>(std::llround(static_cast<double>(dt) * factor_));
}

}  // namespace softloop::cosim
