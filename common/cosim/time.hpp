#pragma once
// Simulation time as int64 nanoseconds, the unit that crosses process boundaries, and the exact
// arithmetic of rate grids: every process computes the same instants, with no floating-point drift.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace softloop::cosim {

using SimTime = std::int64_t;  // [ns] simulation time from t = 0 at the start of a run

inline constexpr SimTime kNanosecondsPerSecond = 1'000'000'000;

// [s] from [ns]; a quotient of exact integers, so 10'000'000 ns gives exactly the double nearest 0.01.
inline double to_seconds(SimTime t) { return static_cast<double>(t) / 1e9; }

// [ns] from [s], rounded to the nearest nanosecond. Throws std::invalid_argument naming `what` if not finite
// or out of the int64 range.
SimTime from_seconds(double seconds, const std::string& what);

// A periodic grid of instants t_n = floor(n * 1e9 / rate) [ns], n = 0, 1, 2, … for a rate given as a
// rational number of events per second (rate = numerator / denominator [Hz]). Rates that do not divide each
// other (300 Hz against a 1 kHz physics) keep their exact long-run count: t_n never drifts.
class RateGrid {
 public:
  // rate_hz = numerator / denominator [Hz]; both positive. Throws std::invalid_argument otherwise.
  RateGrid(std::int64_t numerator, std::int64_t denominator = 1);
  // From a decimal rate [Hz] (e.g. 100 or 33.25): represented exactly to 1e-6 Hz. Throws if not positive.
  static RateGrid from_hz(double rate_hz, const std::string& what);

  // t_n [ns]
  SimTime time_of(std::int64_t n) const;
  // The smallest n with t_n >= t.
  std::int64_t first_at_or_after(SimTime t) const;
  // The number of instants in [0, t): equals ceil(t * rate) for t >= 0.
  std::int64_t count_before(SimTime t) const { return first_at_or_after(t); }
  double rate_hz() const { return static_cast<double>(numerator_) / static_cast<double>(denominator_); }
  std::int64_t numerator() const { return numerator_; }      // in lowest terms
  std::int64_t denominator() const { return denominator_; }

 private:
  std::int64_t numerator_;    // events
  std::int64_t denominator_;  // per this many seconds
};

}  // namespace softloop::cosim
