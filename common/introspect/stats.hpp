#pragma once
// The statistics of softloop-topic hz / delay / bw as pure functions of reception records (no DDS), so that
// they are tested on known streams.
//
// hz: from consecutive timestamps t_0 < t_1 < ... of one writer, the periods T_i = t_i - t_{i-1} [s]:
//   mean T̄ = (t_n - t_0) / n, min, max, standard deviation sqrt(Σ (T_i - T̄)² / n); rate = 1 / T̄.
// delay: latency d_i = reception_i - source_i [s]; percentiles by nearest rank on the sorted d.
// bw: bytes / (t_last - t_first) over the window (source timestamps), and bytes per message.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "app/percentiles.hpp"

namespace softloop::introspect {

struct PeriodStats {
  std::size_t periods = 0;   // [-] n
  double mean_s = 0.0;       // [s] T̄
  double min_s = 0.0;        // [s]
  double max_s = 0.0;        // [s]
  double std_s = 0.0;        // [s]
  double rate_hz = 0.0;      // [Hz] 1 / T̄ (0 with fewer than two timestamps)
};

// Timestamps in ns, in arrival order (periods that are not positive, e.g. from two writers, are skipped).
PeriodStats period_stats(const std::vector<std::int64_t>& timestamps_ns);

// delay's percentiles (app/percentiles.hpp)
using app::Percentiles;
using app::percentiles;

struct Bandwidth {
  double bytes_per_second = 0.0;   // [B/s]
  double bytes_per_message = 0.0;  // [B]
  std::uint64_t bytes = 0;         // [B]
};

// bytes[i] of the sample stamped times_ns[i] (same length; softloop-topic passes the source timestamps).
Bandwidth bandwidth(const std::vector<std::uint64_t>& bytes, const std::vector<std::int64_t>& times_ns);

}  // namespace softloop::introspect
