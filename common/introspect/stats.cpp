#include "introspect/stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace softloop::introspect {

PeriodStats period_stats(const std::vector<std::int64_t>& t) {
  PeriodStats s;
  std::vector<double> periods;
  periods.reserve(t.size());
  for (std::size_t i = 1; i < t.size(); ++i) {
    const std::int64_t d = t[i] - t[i - 1];
    if (d > 0) periods.push_back(static_cast<double>(d) * 1e-9);
  }
  if (periods.empty()) return s;
  s.periods = periods.size();
  double sum = 0.0;
  for (const double p : periods) sum += p;
  s.mean_s = sum / static_cast<double>(s.periods);
  s.min_s = *std::min_element(periods.begin(), periods.end());
  s.max_s = *std::max_element(periods.begin(), periods.end());
  double ss = 0.0;
  for (const double p : periods) ss += (p - s.mean_s) * (p - s.mean_s);
  s.std_s = std::sqrt(ss / static_cast<double>(s.periods));
  s.rate_hz = 1.0 / s.mean_s;
  return s;
}

Bandwidth bandwidth(const std::vector<std::uint64_t>& bytes, const std::vector<std::int64_t>& reception_ns) {
  if (bytes.size() != reception_ns.size()) throw std::invalid_argument("bandwidth: bytes and times differ in length");
  Bandwidth b;
  if (bytes.empty()) return b;
  for (const auto n : bytes) b.bytes += n;
  b.bytes_per_message = static_cast<double>(b.bytes) / static_cast<double>(bytes.size());
  const auto [lo, hi] = std::minmax_element(reception_ns.begin(), reception_ns.end());
  const double span = static_cast<double>(*hi - *lo) * 1e-9;
  // n messages span n - 1 periods: the rate of bytes over the window counts the first message's bytes out.
  if (span > 0 && bytes.size() > 1) b.bytes_per_second = static_cast<double>(b.bytes - bytes.front()) / span;
  return b;
}

}  // namespace softloop::introspect
