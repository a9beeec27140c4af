#include "cosim/loop_latency.hpp"

#include <algorithm>

#include "app/percentiles.hpp"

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
  const app::Percentiles p = app::percentiles(latencies_us_);
  LatencySummary s{p.count, p.p50, p.p99, p.max, {}};
  for (const double l : latencies_us_) {
    const auto bin = std::lower_bound(kLatencyBinEdgesUs.begin(), kLatencyBinEdgesUs.end(), l);
    ++s.histogram[static_cast<std::size_t>(bin - kLatencyBinEdgesUs.begin())];
  }
  return s;
}

}  // namespace softloop::cosim
