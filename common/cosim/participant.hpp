#pragma once
// LockstepParticipant: everything a softloop process other than the physics needs to take part in a run
// (sensing, controller, planner, trainer, cmd), in lockstep or real time, over any Transport.
//
// Usage (a controller at stage 2 that reads poses and writes tendon commands):
//
//   cosim::ParticipantOptions o;
//   o.robot_id = "arm0"; o.name = "controller"; o.stage = 2;
//   o.inputs = {cosim::DataTopic::pose_measurement, cosim::DataTopic::setpoint};
//   o.outputs = {cosim::DataTopic::tendon_command};
//   o.rate_hz = 100.0;                                  // optional: act only at the 100 Hz instants
//   cosim::LockstepParticipant p(dds::make_transport(domain), o);
//   cosim::RunResult r = p.run([&](const cosim::StepInputs& in, cosim::StepOutputs& out) {
//     for (const auto& pose : in.poses) { ... }        // new since the last call, stamped <= in.t
//     cosim::TendonCommand c; c.tension = {...};       // robot_id, seq, source and sim_time_ns are filled in
//     out.publish(std::move(c));
//   }, [] { return app::stop_requested(); });
//   return r.outcome == cosim::RunOutcome::failed ? 1 : 0;
//
// Call order: construct -> run() once -> destroy. run() announces the participant (Status joining, with its
// stage, inputs and outputs), then per Clock(k) of the physics: [lockstep] waits for the StepAcks of its
// upstream and until every input of step k is in (see cosim/lockstep.hpp),
// (rule 6: when the data say all that its Clocks would, it reads Clock(0) only and steps on the RobotStates or
// an upstream's StepAcks; rule 7: a Setpoint-only writer's last Setpoint of a step may stand for its StepAck),
// calls on_step with every input stamped <= t_k that it has not seen yet, publishes what on_step published,
// then StepAck(k) with the cumulative counts (the caller never counts), unless it declared its output cadence and
// nobody needs that StepAck (rule 5). A declared cadence is checked after every step: publishing other than it
// declared fails the run. In real-time mode (Clock.lockstep
// false) it acts on the newest Clock, without acks: it waits for its upstream's samples stamped t_k that are due
// (cosim/input_cadence.hpp), for at most half a step of wall time, then acts on whatever has arrived.
//
// run() returns, never throws:
//   finished - the physics ended the run (Clock.end_of_run); Status finished was published;
//   stopped  - stop_requested() became true; Status stopped was published (the run fails for the others);
//   failed   - a timeout, a failed, stopped or lost peer (lockstep: the physics or a roster participant; real
//              time: the physics only), not being in the roster, or on_step threw; `message` says which, and
//              Status failed with that message was published. Also: refused, when another process with the same
//              name and robot id started before this one; then nothing more is published.
// In real time a peer other than the physics that dies (liveliness lease, cosim/peers.hpp) or stops is logged
// and counted (HealthCounters::peers_lost) and the run goes on; the physics lost ends the run: a run does not
// continue across a physics restart. Before acting on its first Clock a participant stays on the domain for
// Transport::discovery_time(), to see a duplicate of itself.
// on_step runs on the caller's thread. After a failure, the participant cannot be run again.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cosim/identity.hpp"
#include "cosim/input_cadence.hpp"
#include "cosim/inbox.hpp"
#include "cosim/messages.hpp"
#include "cosim/time.hpp"
#include "cosim/transport.hpp"

namespace softloop::cosim {

struct ParticipantOptions {
  std::string robot_id = "arm0";            // the robot this participant serves (<= 31 characters)
  std::string name;                         // unique within the run (<= 31 characters); physics expects it
  std::int16_t stage = 1;                   // >= 0: lower stages act first within a step (sensing 1, controller 2)
  std::vector<DataTopic> inputs;            // data topics it subscribes to
  std::vector<DataTopic> outputs;           // data topics it may publish
  // [Hz] act only at steps where an instant of this rate grid is due: on_step runs at the first t_k >= t_n
  // (StepInputs::due_time = t_n), inputs of the steps in between are kept for it; a rate above 1/h acts at
  // every step. Unset: every step. The participant still acks every step.
  std::optional<double> rate_hz;
  // [Hz] real time: the rate at which its poses or tendon commands are published (the DDS deadline of those
  // writers: kDeadlineSlack periods, cosim/pacer.hpp). Unset: rate_hz, or no deadline.
  std::optional<double> output_rate_hz;
  // Lockstep: what it publishes on each of its outputs, declared to the others (rule 5 of cosim/lockstep.hpp) so
  // that nobody waits for its StepAcks to count them; checked after every step (a difference fails the run).
  // Not declared (kind none): its StepAcks carry its counts.
  OutputCadence cadence;
  std::chrono::milliseconds timeout{10'000};    // wall time without progress before the run fails
  std::chrono::milliseconds heartbeat{250};     // Status period while waiting
};

// Health counters a step function may raise; reported in the Status heartbeat.
struct HealthCounters {
  std::uint64_t samples_dropped = 0;    // [-] dropped on purpose (sensor drop model)
  std::uint64_t commands_rejected = 0;  // [-]
  std::uint64_t commands_clamped = 0;   // [-]
  std::uint64_t bad_messages = 0;       // [-] malformed inputs ignored
  std::uint64_t deadline_misses = 0;    // [-] real time: Clocks skipped because the participant was late
  std::uint64_t dds_deadline_missed = 0;  // [-] real time: DDS deadline misses (Clock read, periodic outputs)
  std::uint64_t peers_lost = 0;         // [-] other participants seen dying (liveliness) or stopping
  std::uint64_t inputs_late = 0;        // [-] real time: steps acted on before the upstream's inputs of the step
};

// The inputs of one call of the step function. Each vector holds the samples received since the previous
// call and stamped <= t, in a deterministic order (see each field).
struct StepInputs {
  std::uint64_t step = 0;        // [-] k
  SimTime t = 0;                 // [ns] t_k
  SimTime step_ns = 0;           // [ns] h
  SimTime due_time = 0;          // [ns] the rate-grid instant that made this call due (t when no rate_hz)
  bool lockstep = true;
  std::vector<RobotState> robot_states;       // by sim_time_ns, seq        (stamp: sim_time_ns)
  std::vector<PoseMeasurement> poses;         // by delivery_time_ns, seq   (stamp: delivery_time_ns)
  std::vector<TendonCommand> commands;        // by sim_time_ns, source, seq (stamp: sim_time_ns)
  std::vector<Setpoint> setpoints;            // by sim_time_ns, seq        (stamp: sim_time_ns)
  std::vector<ModelUpdate> model_updates;     // by sim_time_ns, version    (stamp: sim_time_ns)
};

// Where the step function publishes. robot_id is filled in; TendonCommand and Setpoint get seq (their count so
// far) and the stamp t_k, TendonCommand.source the participant name, ModelUpdate the stamp t_k. A
// PoseMeasurement keeps the seq and times the caller set (delivery_time_ns must be <= t_k). Publishing a topic not in ParticipantOptions::outputs throws
// std::logic_error.
class StepOutputs {
 public:
  void publish(PoseMeasurement m);
  void publish(TendonCommand m);
  // A command that takes effect at `at` in [t_k, t_k + h), stamped `at`: the physics applies it from `at` on,
  // inside the step. Only for commands that do not depend on what the step's inputs will be (motor babbling):
  // the step's states are integrated after they are sent. Throws std::logic_error outside [t_k, t_k + h).
  void publish_at(TendonCommand m, SimTime at);
  void publish(Setpoint m);
  void publish(ModelUpdate m);
  HealthCounters& health() { return *health_; }

 private:
  friend class LockstepParticipant;
  StepOutputs(Transport& transport, const ParticipantOptions& options, TopicCounts& counts,
              HealthCounters& health, SimTime t, SimTime h, std::optional<Setpoint>* held_setpoint)
      : transport_(&transport), options_(&options), counts_(&counts), health_(&health), t_(t), h_(h),
        held_setpoint_(held_setpoint) {}
  void check(DataTopic topic) const;
  void sent(DataTopic topic) { ++(*counts_)[static_cast<std::size_t>(topic)]; }
  std::uint64_t next_seq(DataTopic topic) const { return (*counts_)[static_cast<std::size_t>(topic)]; }

  Transport* transport_;
  const ParticipantOptions* options_;
  TopicCounts* counts_;
  HealthCounters* health_;
  SimTime t_;
  SimTime h_;  // [ns] the step's length
  std::optional<Setpoint>* held_setpoint_;  // rule 7: the newest Setpoint, held until the step ends; or null
};

enum class RunOutcome { finished, stopped, failed };

struct RunResult {
  RunOutcome outcome = RunOutcome::failed;
  std::string message;      // why it failed or stopped; empty when finished
  std::uint64_t steps = 0;  // [-] Clocks acted on
};

// A service's exit status for a run: 0 finished or stopped (the message logged as info), 1 failed (logged as error).
// Bad input before the run is exit status 2, the services' own business.
int exit_code(const RunResult& result);

class LockstepParticipant {
 public:
  using StepFunction = std::function<void(const StepInputs&, StepOutputs&)>;

  // Throws std::invalid_argument naming the option if `options` is invalid (empty or long name, stage < 0,
  // non-positive rate, non-positive timeout).
  LockstepParticipant(std::unique_ptr<Transport> transport, ParticipantOptions options);
  ~LockstepParticipant();
  LockstepParticipant(const LockstepParticipant&) = delete;
  LockstepParticipant& operator=(const LockstepParticipant&) = delete;

  RunResult run(const StepFunction& on_step, const std::function<bool()>& stop_requested);

  const TopicCounts& published() const { return published_; }
  const HealthCounters& health() const { return health_; }

 private:
  void publish_status(ParticipantState state, const std::string& message);
  std::optional<std::string> peer_failure() const;  // requires inbox_.mutex
  RunResult end_because(const std::string& failure);
  void watch_peers();
  void set_deadlines(const Clock& clock);
  StepInputs take_inputs(const Clock& clock, SimTime due_time);
  TopicMask upstream_inputs(const Clock& clock) const;
  RunResult fail(std::string message, std::uint64_t steps);
  RunResult stopped(std::uint64_t step);

  // The stages of run(), in order. Each returns the run's result when the run ends there.
  std::optional<RunResult> await_clock(const std::function<bool()>& stop_requested, Clock& clock);
  std::optional<RunResult> check_clock(const Clock& clock);
  std::optional<RunResult> await_inputs(const Clock& clock, const std::function<bool()>& stop_requested);
  std::optional<RunResult> await_inputs_briefly(const Clock& clock, const std::function<bool()>& stop_requested);
  std::optional<RunResult> act(const Clock& clock, const StepFunction& on_step);
  std::optional<RunResult> check_cadence(const Clock& clock);
  std::optional<RunResult> acknowledge(const Clock& clock);
  std::optional<RunResult> drop_unneeded_acks(const Clock& clock);  // on the first Clock
  std::optional<RunResult> take_steps_from_data(const Clock& clock);  // on the first Clock (rule 6)
  std::optional<RunResult> await_step_in_data(const std::function<bool()>& stop_requested, Clock& clock);  // rule 6
  void use_acks_in_setpoints(const Clock& clock);             // on the first Clock (rule 7)
  void take_acks_from_setpoints(std::uint64_t k, SimTime t);  // rule 7; requires inbox_.mutex

  std::unique_ptr<Transport> transport_;
  ParticipantOptions options_;
  TopicMask inputs_ = 0, outputs_ = 0;  // options_.inputs and outputs as sets
  Inbox inbox_;
  TopicCounts published_{};
  HealthCounters health_;
  SimTime last_time_ = 0;
  std::optional<Clock> roster_clock_;  // the newest Clock acted on (roster for failure detection)
  TopicCounts required_{};             // lockstep: [-] how many samples of each topic this step counts (rule 2)
  std::array<InputCadence, kDataTopicCount> cadence_{};  // real time: which inputs are due at a step
  // the run in progress
  ParticipantState state_ = ParticipantState::joining;
  std::optional<RateGrid> grid_;  // own rate, if any
  std::int64_t next_due_ = 0;     // index on grid_
  std::uint64_t next_step_ = 0;   // the Clock step expected next
  std::uint64_t steps_ = 0;       // Clocks acted on
  bool started_ = false;          // a Clock was taken
  bool deadlines_set_ = false;    // real time: set_deadlines() done
  bool acks_needed_checked_ = false;  // the first Clock's roster was asked whether StepAcks are needed
  StepSource step_source_;             // rule 6: where the steps after Clock(0) come from
  std::optional<Clock> first_clock_;  // rule 6: Clock(0), when the steps come from the data
  bool ack_in_setpoints_ = false;     // rule 7: its last Setpoint of a step stands for its StepAck
  std::optional<Setpoint> held_setpoint_;  // rule 7: this step's newest Setpoint, not yet published
  bool acked_in_setpoint_ = false;    // rule 7: this step's last Setpoint went out with ends_step
  std::optional<std::string> setpoint_acker_;  // rule 7: the upstream whose last Setpoints stand for its StepAcks
  std::chrono::steady_clock::time_point last_beat_{};
  // who this process is
  Identity identity_;
  std::chrono::steady_clock::time_point created_{};
  mutable std::optional<std::string> refusal_;  // set by peer_failure(): why this process must not join
};

}  // namespace softloop::cosim
