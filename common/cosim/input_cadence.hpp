#pragma once
// Real time: whether an upstream's input is due at t_k, from the stamps of the samples of it taken so far, so
// that a participant waits (briefly, participant.cpp) only for samples that are coming:
//   period p = newest - before            (the two newest stamps taken)
//   due(t_k) <=> t_k - newest is a whole number of periods (within the rounding of a rate grid)
// A topic with fewer than two stamps is due at every step (nothing is known of it yet). After a wait for it ends
// without its sample (missed()), it is not due again until a newer sample of it is taken: an upstream that has
// stopped (a planner at the end of its paths) or fallen behind costs one wait, not one per step. An upstream slower
// than the participant (poses at 25 Hz, control at 100 Hz) is awaited only at its own instants. After a gap the
// period is the gap until the next sample is taken: one instant may then go unawaited.

#include <optional>

#include "cosim/time.hpp"

namespace softloop::cosim {

class InputCadence {
 public:
  // A sample stamped `stamp` was taken.
  void taken(SimTime stamp) {
    if (newest_ && stamp <= *newest_) return;
    before_ = newest_;
    newest_ = stamp;
    suspended_ = false;
  }
  // The wait for this topic at some step ended without its sample.
  void missed() { suspended_ = true; }

  bool due(SimTime t) const {
    if (suspended_) return false;
    if (!newest_ || !before_) return true;
    const SimTime p = *newest_ - *before_;
    const SimTime d = t - *newest_;
    if (d <= 0) return false;  // a sample stamped t or later was taken already
    // a rate grid's instants are rounded to the nanosecond: allow 1 us, plus 1 ns per period elapsed
    const SimTime tolerance = 1'000 + d / p;
    const SimTime r = d % p;
    return r <= tolerance || p - r <= tolerance;
  }

 private:
  std::optional<SimTime> newest_, before_;  // [ns] the two newest stamps taken
  bool suspended_ = false;
};

}  // namespace softloop::cosim
