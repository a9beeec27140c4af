#pragma once
// The actuation latency of a commanding participant (controller, trainer): tension commands decided at t_n are
// published as TendonCommands at the first step t_k >= t_n + latency, in order (cosim::DelayLine); or, for
// commands decided ahead of time (motor babbling), at the step t_k <= t_n + latency < t_k + h, stamped with
// t_n + latency itself (or t_k, for one due before: a participant that joined late or missed steps).

#include <algorithm>
#include <cstdint>
#include <vector>

#include "cosim/delay_line.hpp"
#include "cosim/participant.hpp"

namespace softloop::control {

class CommandDelay {
 public:
  // tau [N] (one per tendon) takes effect at `due` [ns]; due must not decrease. `measurement_time` [ns] is the
  // sample time of the newest measurement tau reacts to (-1: none), carried in the TendonCommand.
  void push(cosim::SimTime due, std::vector<double> tau, cosim::SimTime measurement_time = -1) {
    line_.push(due, {std::move(tau), measurement_time, due});
  }

  // Publishes every command due before end = t_k + h [ns], each stamped with its due time, at least t_k
  // (StepOutputs::publish_at); returns how many.
  std::int64_t publish_before(cosim::SimTime t, cosim::SimTime end, cosim::StepOutputs& out) {
    due_.clear();
    line_.pop_due(end - 1, due_);
    for (auto& d : due_) {
      cosim::TendonCommand c;
      c.tension = std::move(d.tau);
      c.measurement_time_ns = d.measurement_time;
      out.publish_at(std::move(c), std::max(d.due, t));
    }
    return static_cast<std::int64_t>(due_.size());
  }

  // Publishes every command due at or before t [ns]; returns how many.
  std::int64_t publish_due(cosim::SimTime t, cosim::StepOutputs& out) {
    due_.clear();
    line_.pop_due(t, due_);
    for (auto& d : due_) {
      cosim::TendonCommand c;
      c.tension = std::move(d.tau);
      c.measurement_time_ns = d.measurement_time;
      out.publish(std::move(c));
    }
    return static_cast<std::int64_t>(due_.size());
  }

  bool empty() const { return line_.empty(); }

 private:
  struct Decided {
    std::vector<double> tau;        // [N]
    cosim::SimTime measurement_time;  // [ns]
    cosim::SimTime due;             // [ns]
  };
  cosim::DelayLine<Decided> line_;
  std::vector<Decided> due_;
};

}  // namespace softloop::control
