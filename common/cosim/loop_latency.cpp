#include "cosim/loop_latency.hpp"

#include <algorithm>
#include <cmath>

namespace softloop::cosim {

void LoopLatency::on_state(SimTime t, WallTime wall) {
  std::lock_guard lock(mutex_);
  published_.emplace_back(t, wall);
  if (published_.size() > history) published_.pop_front();
}

void LoopLatency::on_command(SimTime measurement_time, WallTime wall) {
  if (measurement_time < 0) return;
  std::lock_guard lock(mutex_);
  // the newest state stamped <= measurement_time
  const auto it = std::upper_bound(published_.begin(), published_.end(), measurement_time,
                                   [](SimTime t, const auto& entry) { return t < entry.first; });
  if (it == published_.begin()) return;
  const WallTime sent = std::prev(it)->second;
  latencies_us_.push_back(std::chrono::duration<double, std::micro>(wall - sent).count());
}

LatencySummary LoopLatency::summary() const {
  std::lock_guard lock(mutex_);
  LatencySummary s;
  s.samples = latencies_us_.size();
  if (latencies_us_.empty()) return s;
  std::vector<double> v = latencies_us_;
  std::sort(v.begin(), v.end());
  // nearest rank: the smallest value with at least p of the samples at or below it
  const auto rank = [&](double p) {
    const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
    return v[std::max<std::size_t>(k, 1) - 1];
  };
  s.p50_us = rank(0.50);
  s.p99_us = rank(0.99);
  s.max_us = v.back();
  return s;
}

}  // namespace softloop::cosim
