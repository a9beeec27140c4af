#pragma once
// The controller as a co-simulation participant (cosim::LockstepParticipant step function): feeds the
// PoseMeasurements and Setpoints of each step to control::Controller, evaluates it on its own rate grid,
// delays each command by the actuation latency, and publishes TendonCommands. ModelUpdates of the kind the law
// runs on (law.hpp: required_model) are checked and taken into use at the next control step; a mismatched or
// corrupt one is refused (counted, logged) and the old law kept.
//
// Timing (simulation time, exact): at every control instant t_n = n / rate the controller computes
// tau_n = clamp(law(x^c, x^d)) from the inputs delivered at <= t_n; tau_n is published at the first step
// t_k >= t_n + latency (stamped t_k), and physics holds it from t_k on. With latency 0 the loop closes within the
// macro step: physics -> sensing -> controller -> physics.

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

#include "control/controller.hpp"
#include "control/command_delay.hpp"
#include "cosim/lockstep.hpp"
#include "cosim/participant.hpp"
#include "cosim/time.hpp"

namespace softloop::control {

struct ControllerNodeOptions {
  ControllerOptions control;     // period_ns = 1e9 / rate; actuation_latency_ns = latency_ns
  LawOptions law;                // the law built from each ModelUpdate
  double rate_hz = 100.0;        // [Hz] control rate
  cosim::SimTime latency_ns = 0; // [ns] actuation latency
};

struct NodeCounters {
  std::int64_t commands_published = 0;
  std::int64_t model_updates_accepted = 0;
  std::int64_t model_updates_refused = 0;
};

class ControllerNode {
 public:
  // `commands_csv` (may be null) receives one row per control instant: t_s, reason, x^c, x^d, tau.
  // `law` may be null (waiting for a ModelUpdate); it must be of kind options.law.kind.
  ControllerNode(std::shared_ptr<Law> law, TendonRange range, ControllerNodeOptions options,
                 std::ostream* commands_csv = nullptr);

  // The participant's step function.
  void on_step(const cosim::StepInputs& in, cosim::StepOutputs& out);

  const Controller& controller() const { return controller_; }
  const NodeCounters& counters() const { return counters_; }

  // The participant options this node needs (name "controller", stage 2, its inputs and outputs).
  static cosim::ParticipantOptions participant_options(const std::string& robot_id);
  // What it publishes, for the lockstep to count without StepAcks (cosim/lockstep.hpp, rule 5): one command per
  // step that holds control instants, for the newest, at the first step t_k >= t_n + latency.
  cosim::OutputCadence cadence() const;

 private:
  Controller controller_;
  ControllerNodeOptions options_;
  cosim::RateGrid grid_;
  std::int64_t next_ = 0;  // index of the next control instant
  CommandDelay pending_;
  cosim::SimTime newest_measurement_ = -1;  // [ns] sample time of the newest pose received
  std::ostream* csv_;
  NodeCounters counters_;
};

}  // namespace softloop::control
