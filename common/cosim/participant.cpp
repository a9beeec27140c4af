#include "cosim/participant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

#include <spdlog/spdlog.h>

#include "cosim/pacer.hpp"
#include "cosim/time.hpp"

namespace softloop::cosim {

using std::chrono::steady_clock;

namespace {

// The simulation time a data sample is stamped with (inputs are taken when stamp <= t_k).
SimTime stamp_of(const Message& m) {
  switch (topic_of(m)) {
    case Topic::robot_state: return std::get<RobotState>(m).sim_time_ns;
    case Topic::pose_measurement: return std::get<PoseMeasurement>(m).delivery_time_ns;
    case Topic::tendon_command: return std::get<TendonCommand>(m).sim_time_ns;
    case Topic::setpoint: return std::get<Setpoint>(m).sim_time_ns;
    case Topic::model_update: return std::get<ModelUpdate>(m).sim_time_ns;
    default: return 0;
  }
}

// Takes the samples stamped <= t among the first `counted` received.
template <class T>
void take_stamped(std::deque<Received>& queue, SimTime t, std::uint64_t counted, std::vector<T>& out) {
  for (auto it = queue.begin(); it != queue.end() && it->n < counted;) {
    if (stamp_of(it->message) <= t) {
      out.push_back(std::move(std::get<T>(it->message)));
      it = queue.erase(it);
    } else {
      ++it;
    }
  }
}

std::string seconds_text(std::chrono::milliseconds ms) { return std::to_string(ms.count() / 1000.0).substr(0, 5) + " s"; }

}  // namespace

void StepOutputs::check(DataTopic topic) const {
  const auto& outs = options_->outputs;
  if (std::find(outs.begin(), outs.end(), topic) == outs.end()) {
    throw std::logic_error(options_->name + ": publishes " +
                           std::string(topic_name(static_cast<Topic>(topic))) + ", not among its outputs");
  }
}

void StepOutputs::publish(PoseMeasurement m) {
  check(DataTopic::pose_measurement);
  if (m.delivery_time_ns > t_) {
    throw std::logic_error(options_->name + ": PoseMeasurement delivered at " + std::to_string(m.delivery_time_ns) +
                           " ns, after the step time " + std::to_string(t_) + " ns");
  }
  m.robot_id = options_->robot_id;
  transport_->publish(Message(std::move(m)));
  sent(DataTopic::pose_measurement);
}

void StepOutputs::publish(TendonCommand m) { publish_at(std::move(m), t_); }

void StepOutputs::publish_at(TendonCommand m, SimTime at) {
  check(DataTopic::tendon_command);
  if (at < t_ || at >= t_ + std::max<SimTime>(h_, 1)) {
    throw std::logic_error(options_->name + ": TendonCommand stamped " + std::to_string(at) + " ns, outside the step [" +
                           std::to_string(t_) + ", " + std::to_string(t_ + h_) + ") ns");
  }
  m.robot_id = options_->robot_id;
  m.seq = next_seq(DataTopic::tendon_command);
  m.source = options_->name;
  m.sim_time_ns = at;
  transport_->publish(Message(std::move(m)));
  sent(DataTopic::tendon_command);
}

void StepOutputs::publish(Setpoint m) {
  check(DataTopic::setpoint);
  m.robot_id = options_->robot_id;
  m.seq = next_seq(DataTopic::setpoint);
  m.sim_time_ns = t_;
  m.ends_step = false;   // the participant's to set (rule 7), whatever a replayed sample said
  if (held_setpoint_) {  // rule 7: the step's last one goes out when the step ends, with ends_step
    if (*held_setpoint_) transport_->publish(Message(std::move(**held_setpoint_)));
    *held_setpoint_ = std::move(m);
  } else {
    transport_->publish(Message(std::move(m)));
  }
  sent(DataTopic::setpoint);
}

void StepOutputs::publish(ModelUpdate m) {
  check(DataTopic::model_update);
  m.robot_id = options_->robot_id;
  m.sim_time_ns = t_;
  transport_->publish(Message(std::move(m)));
  sent(DataTopic::model_update);
}

LockstepParticipant::LockstepParticipant(std::unique_ptr<Transport> transport, ParticipantOptions options)
    : transport_(std::move(transport)), options_(std::move(options)), inbox_(options_.robot_id) {
  if (options_.name.empty() || options_.name.size() >= kMaxNameLength) {
    throw std::invalid_argument("participant name = \"" + options_.name + "\": must have 1 to 31 characters");
  }
  if (options_.robot_id.empty() || options_.robot_id.size() >= kMaxNameLength) {
    throw std::invalid_argument("robot id = \"" + options_.robot_id + "\": must have 1 to 31 characters");
  }
  if (options_.stage < 0) {
    throw std::invalid_argument(options_.name + ": stage = " + std::to_string(options_.stage) + ": must be >= 0");
  }
  if (options_.rate_hz) RateGrid::from_hz(*options_.rate_hz, options_.name + ": rate");
  if (options_.output_rate_hz) RateGrid::from_hz(*options_.output_rate_hz, options_.name + ": output rate");
  if (options_.timeout.count() <= 0) {
    throw std::invalid_argument(options_.name + ": timeout = " + std::to_string(options_.timeout.count()) +
                                " ms: must be positive");
  }
  if (const auto problem = cadence_problem(options_.cadence)) {
    throw std::invalid_argument(options_.name + ": output cadence " + *problem);
  }
  for (const DataTopic t : options_.inputs) inputs_ |= mask_of(t);
  for (const DataTopic t : options_.outputs) outputs_ |= mask_of(t);
  identity_ = new_identity();
  created_ = steady_clock::now();
  inbox_.peers.set_self(self_status(options_.robot_id, options_.name, identity_));
  transport_->advertise(Topic::status);
  transport_->advertise(Topic::step_ack);
  for (const DataTopic t : options_.outputs) transport_->advertise(static_cast<Topic>(t));
  // StepAcks matter only to a participant that can have an upstream: a lower stage exists (stage > 0), and it
  // publishes or reads what others publish
  std::vector<Topic> subs{Topic::clock, Topic::status};
  if (options_.stage > 0 && ((inputs_ & ~mask_of(DataTopic::robot_state)) != 0 || outputs_ != 0)) {
    subs.push_back(Topic::step_ack);
  }
  for (const DataTopic t : options_.inputs) subs.push_back(static_cast<Topic>(t));
  inbox_.attach(*transport_, subs);
}

LockstepParticipant::~LockstepParticipant() {
  transport_->flush(std::chrono::milliseconds(200));
  transport_->close();
}

void LockstepParticipant::publish_status(ParticipantState state, const std::string& message) {
  Status s;
  s.robot_id = options_.robot_id;
  s.participant = options_.name;
  s.stage = options_.stage;
  s.inputs = inputs_;
  s.outputs = outputs_;
  s.cadence = options_.cadence;
  s.state = state;
  s.sim_time_ns = last_time_;
  {
    std::lock_guard lock(inbox_.mutex);
    for (const auto n : inbox_.received) s.samples_received += n;
  }
  s.samples_dropped = health_.samples_dropped;
  s.commands_rejected = health_.commands_rejected;
  s.commands_clamped = health_.commands_clamped;
  s.bad_messages = health_.bad_messages;
  s.deadline_misses = health_.deadline_misses;
  health_.dds_deadline_missed = transport_->deadline_misses();
  s.dds_deadline_missed = health_.dds_deadline_missed;
  s.peers_lost = health_.peers_lost;
  s.message = message.substr(0, 255);
  stamp(s, identity_);
  try {
    transport_->publish(Message(std::move(s)));
  } catch (const std::exception&) {
    // a transport that cannot send a Status cannot do anything else either; run() reports the cause
  }
}

// Lockstep: the physics or a roster peer failed, stopped or was lost. Real time: only the physics counts (the
// others may die and come back). Either way: a process with this participant's name that started earlier.
std::optional<std::string> LockstepParticipant::peer_failure() const {
  refusal_ = inbox_.peers.refusal();
  if (refusal_) return refusal_;
  const bool real_time = roster_clock_ && !roster_clock_->lockstep;
  for (const auto& [name, s] : inbox_.statuses) {
    if (name == options_.name) continue;
    const bool master = s.stage < 0;
    const bool in_roster = !real_time && roster_clock_ && find_in_roster(*roster_clock_, name) != nullptr;
    if (!master && !in_roster) continue;
    if (s.state == ParticipantState::failed || s.state == ParticipantState::stopped) {
      return name + " " + std::string(state_name(s.state)) + (s.message.empty() ? "" : ": " + s.message);
    }
    if (auto why = inbox_.peers.down_reason(name)) {
      return *why + (master ? " (a run ends with its physics; a restarted physics starts a new run)" : "");
    }
  }
  return std::nullopt;
}

RunResult LockstepParticipant::end_because(const std::string& failure) {
  // refused: leave without a Status (a failed Status under the shared key would end the other's run)
  if (refusal_) return {RunOutcome::failed, *refusal_, steps_};
  return fail("stopping because " + failure, steps_);
}

// Peers that died, stopped, came back or are duplicated => log lines and counters (the run goes on)
void LockstepParticipant::watch_peers() {
  std::vector<PeerEvent> events;
  {
    std::lock_guard lock(inbox_.mutex);
    events = inbox_.peers.take_events();
  }
  for (const PeerEvent& e : events) {
    const std::string at = " at t = " + std::to_string(to_seconds(last_time_)) + " s";
    switch (e.kind) {
      case PeerEvent::Kind::lost:
      case PeerEvent::Kind::left:
      case PeerEvent::Kind::ended:
        if (e.status.state == ParticipantState::finished) break;
        ++health_.peers_lost;
        spdlog::warn("{}{}", describe(e), at);
        break;
      case PeerEvent::Kind::back: spdlog::info("{}{}", describe(e), at); break;
      case PeerEvent::Kind::duplicate: spdlog::warn("{}{}: the later one refuses itself", describe(e), at); break;
    }
  }
}

// Real time, once: the DDS deadlines of the Clock read and of the periodic outputs (poses, tendon commands)
void LockstepParticipant::set_deadlines(const Clock& clock) {
  deadlines_set_ = true;
  const double f = clock.real_time_factor;
  if (!(std::isfinite(f) && f >= kMinRealTimeFactor) || clock.step_ns <= 0) return;
  transport_->set_deadline(Topic::clock, deadline_period(clock.step_ns, f));
  const std::optional<double> rate = options_.output_rate_hz ? options_.output_rate_hz : options_.rate_hz;
  if (!rate) return;
  const RateGrid grid = RateGrid::from_hz(*rate, options_.name + ": output rate");
  const SimTime period = grid.time_of(1) - grid.time_of(0);
  for (const DataTopic t : options_.outputs) {
    if (t == DataTopic::pose_measurement || t == DataTopic::tendon_command) {
      transport_->set_deadline(static_cast<Topic>(t), deadline_period(period, f));
    }
  }
}

StepInputs LockstepParticipant::take_inputs(const Clock& clock, SimTime due_time) {
  StepInputs in;
  in.step = clock.step;
  in.t = clock.sim_time_ns;
  in.step_ns = clock.step_ns;
  in.due_time = due_time;
  in.lockstep = clock.lockstep;
  {
    std::lock_guard lock(inbox_.mutex);
    // lockstep: only what this step counts (rule 2); real time: everything received
    const auto take = [&](DataTopic x, auto& out) {
      const auto i = static_cast<std::size_t>(x);
      const std::uint64_t counted = clock.lockstep ? required_[i] : std::numeric_limits<std::uint64_t>::max();
      take_stamped(inbox_.data[i], in.t, counted, out);
    };
    take(DataTopic::robot_state, in.robot_states);
    take(DataTopic::pose_measurement, in.poses);
    take(DataTopic::tendon_command, in.commands);
    take(DataTopic::setpoint, in.setpoints);
    take(DataTopic::model_update, in.model_updates);
  }
  if (!clock.lockstep) {  // real time: what is due next (await_inputs_briefly)
    const auto cadence = [&](DataTopic x, SimTime stamp) { cadence_[static_cast<std::size_t>(x)].taken(stamp); };
    for (const auto& s : in.robot_states) cadence(DataTopic::robot_state, s.sim_time_ns);
    for (const auto& p : in.poses) cadence(DataTopic::pose_measurement, p.delivery_time_ns);
    for (const auto& c : in.commands) cadence(DataTopic::tendon_command, c.sim_time_ns);
    for (const auto& s : in.setpoints) cadence(DataTopic::setpoint, s.sim_time_ns);
    for (const auto& u : in.model_updates) cadence(DataTopic::model_update, u.sim_time_ns);
  }
  std::ranges::sort(in.robot_states, {}, [](const RobotState& s) { return std::tie(s.sim_time_ns, s.seq); });
  std::ranges::sort(in.poses, {}, [](const PoseMeasurement& p) { return std::tie(p.delivery_time_ns, p.seq); });
  std::ranges::sort(in.commands, {},
                    [](const TendonCommand& c) { return std::tie(c.sim_time_ns, c.source, c.seq); });
  std::ranges::sort(in.setpoints, {}, [](const Setpoint& s) { return std::tie(s.sim_time_ns, s.seq); });
  std::ranges::sort(in.model_updates, {}, [](const ModelUpdate& m) { return std::tie(m.sim_time_ns, m.version); });
  return in;
}

RunResult LockstepParticipant::fail(std::string message, std::uint64_t steps) {
  publish_status(ParticipantState::failed, message);
  transport_->flush(std::chrono::milliseconds(500));
  return {RunOutcome::failed, std::move(message), steps};
}

RunResult LockstepParticipant::stopped(std::uint64_t step) {
  publish_status(ParticipantState::stopped, "stopped at step " + std::to_string(step));
  transport_->flush(std::chrono::milliseconds(500));
  return {RunOutcome::stopped, "stopped at step " + std::to_string(step), steps_};
}

// The next Clock (step >= next_step_), or a failed peer => clock
std::optional<RunResult> LockstepParticipant::await_clock(const std::function<bool()>& stop_requested, Clock& clock) {
  std::optional<std::string> failure;
  // before the first Clock: long enough on the domain to have seen a process of the same name already there
  const auto discovered = created_ + transport_->discovery_time();
  const auto got_clock = [&] {
    failure = peer_failure();
    return failure || (inbox_.clock && inbox_.clock->step >= next_step_ &&
                       (started_ || steady_clock::now() >= discovered));
  };
  switch (wait_on(inbox_, got_clock, steady_clock::now() + options_.timeout, options_.heartbeat,
                  [this] { publish_status(state_, ""); }, stop_requested)) {
    case WaitEnd::stop: return stopped(next_step_);
    case WaitEnd::timeout:
      return fail(started_ ? "no Clock for step " + std::to_string(next_step_) + " from the physics within " +
                                 seconds_text(options_.timeout)
                           : "no Clock from the physics within " + seconds_text(options_.timeout) +
                                 " (is softloop-physics running on this domain, for robot " + options_.robot_id +
                                 ", expecting " + options_.name + "?)",
                  steps_);
    case WaitEnd::ready: break;
  }
  if (failure) return end_because(*failure);
  std::lock_guard lock(inbox_.mutex);
  clock = *inbox_.clock;
  return std::nullopt;
}

// Rule 6: the step after the last one from the data (the RobotState stamped t_k = k h, or the upstream's
// StepAck(k)), or the physics' Status finished (the run's end), or a failed peer => clock
std::optional<RunResult> LockstepParticipant::await_step_in_data(const std::function<bool()>& stop_requested,
                                                                 Clock& clock) {
  const std::uint64_t k = next_step_;
  const SimTime t = step_time(k, first_clock_->step_ns);
  const bool from_states = step_source_.kind == StepSource::Kind::states;
  std::optional<std::string> failure;
  std::optional<std::uint64_t> state_count;  // of the state stamped t (0: an upstream's StepAck(k) is in)
  std::optional<SimTime> finished_at;        // the physics' end of run
  const auto got_step = [&] {
    failure = peer_failure();
    if (failure) return true;
    take_acks_from_setpoints(k, t);
    if (from_states) {
      for (const Received& r : inbox_.data[static_cast<std::size_t>(DataTopic::robot_state)]) {
        const auto& s = std::get<RobotState>(r.message);
        if (s.sim_time_ns == t) {
          state_count = s.seq + 1;
          return true;
        }
      }
    } else if (const auto it = inbox_.acks.find(step_source_.upstream); it != inbox_.acks.end() && it->second.step >= k) {
      state_count = 0;
      return true;
    }
    for (const auto& [name, s] : inbox_.statuses) {
      if (s.stage < 0 && s.state == ParticipantState::finished) finished_at = s.sim_time_ns;
    }
    return finished_at.has_value();
  };
  switch (wait_on(inbox_, got_step, steady_clock::now() + options_.timeout, options_.heartbeat,
                  [this] { publish_status(state_, ""); }, stop_requested)) {
    case WaitEnd::stop: return stopped(k);
    case WaitEnd::timeout:
      return fail("step " + std::to_string(k) + " (t = " + std::to_string(to_seconds(t)) + " s): no " +
                      (from_states ? std::string("RobotState from the physics") : "StepAck from " + step_source_.upstream) +
                      " within " + seconds_text(options_.timeout),
                  steps_);
    case WaitEnd::ready: break;
  }
  if (failure) return end_because(*failure);
  if (state_count) {
    clock = clock_at(*first_clock_, k, *state_count);
  } else {
    clock = *first_clock_;
    clock.step = k;
    clock.sim_time_ns = *finished_at;
    clock.end_of_run = true;
  }
  return std::nullopt;
}

// Lockstep: this participant is in the roster, joined at step 0 and sees every step in order
std::optional<RunResult> LockstepParticipant::check_clock(const Clock& clock) {
  if (!clock.lockstep) return std::nullopt;
  const std::string& me = options_.name;
  if (!find_in_roster(clock, me)) {
    return fail("not in the roster of the physics (" + describe_roster(clock.roster) + "); start softloop-physics with " +
                    me + " among --participants",
                steps_);
  }
  if (!started_ && clock.step != 0) return fail("joined a lockstep run already at step " + std::to_string(clock.step), steps_);
  if (clock.step_ns <= 0) return fail("a lockstep Clock with step_ns " + std::to_string(clock.step_ns), steps_);
  for (const RosterEntry& q : clock.roster) {
    if (const auto problem = cadence_problem(q.cadence)) {
      return fail("the Clock's roster gives " + q.name + " an invalid output cadence: " + *problem, steps_);
    }
  }
  if (clock.step != next_step_) {
    std::string why;
    {
      std::lock_guard lock(inbox_.mutex);
      for (const auto& [name, s] : inbox_.statuses) {
        if (s.stage < 0 && inbox_.peers.down_reason(name)) why = ": " + *inbox_.peers.down_reason(name);
      }
    }
    return fail("Clock jumped from step " + std::to_string(next_step_) + " to " + std::to_string(clock.step) + why,
                steps_);
  }
  return std::nullopt;
}

// Real time: the upstream's samples of this instant (stamped t_k) that are due (cosim/input_cadence.hpp), for at
// most half a step of wall time (h / 2F), so that a participant answers the measurement of this instant rather
// than the one before; a late upstream delays it at most that long, and it then acts on what has arrived
// (HealthCounters::inputs_late; that input is not awaited again until a newer sample of it comes). No StepAcks in
// real time: they would add a delivery per participant and step.
std::optional<RunResult> LockstepParticipant::await_inputs_briefly(const Clock& clock,
                                                                   const std::function<bool()>& stop_requested) {
  const double f = clock.real_time_factor;
  if (!(std::isfinite(f) && f >= kMinRealTimeFactor) || clock.step_ns <= 0) return std::nullopt;
  TopicMask awaited = 0;
  const TopicMask upstream = upstream_inputs(clock);
  for (const DataTopic x : options_.inputs) {
    if ((upstream & mask_of(x)) != 0 && cadence_[static_cast<std::size_t>(x)].due(clock.sim_time_ns)) {
      awaited |= mask_of(x);
    }
  }
  if (awaited == 0) return std::nullopt;
  const auto bound = std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(clock.step_ns) / (2 * f)));
  std::optional<std::string> failure;
  TopicMask missing = 0;  // awaited inputs without their sample of t_k
  const auto arrived = [&] {
    failure = peer_failure();
    if (failure) return true;
    missing = 0;
    for (const DataTopic x : options_.inputs) {
      if ((awaited & mask_of(x)) == 0) continue;
      const auto& queue = inbox_.data[static_cast<std::size_t>(x)];
      if (std::ranges::none_of(queue, [&](const Received& r) { return stamp_of(r.message) == clock.sim_time_ns; })) {
        missing |= mask_of(x);
      }
    }
    return missing == 0;
  };
  switch (wait_on(inbox_, arrived, steady_clock::now() + bound, options_.heartbeat, nullptr, stop_requested)) {
    case WaitEnd::stop: return stopped(clock.step);
    case WaitEnd::timeout:
      ++health_.inputs_late;
      for (const DataTopic x : options_.inputs) {
        if ((missing & mask_of(x)) != 0) cadence_[static_cast<std::size_t>(x)].missed();
      }
      break;
    case WaitEnd::ready: break;
  }
  if (failure) return end_because(*failure);
  return std::nullopt;
}

// The input topics that a roster participant acting before this one within a step publishes (rule 2).
TopicMask LockstepParticipant::upstream_inputs(const Clock& clock) const {
  const TopicMask shared = shared_outputs(clock.roster);
  TopicMask m = 0;
  for (const RosterEntry& q : clock.roster) {
    if (q.name != options_.name && is_upstream(q, options_.stage, inputs_, outputs_, shared)) m |= q.outputs & inputs_;
  }
  return m;
}

// Lockstep: the StepAcks of the lower stages and every input sample they announce for this step
std::optional<RunResult> LockstepParticipant::await_inputs(const Clock& clock,
                                                           const std::function<bool()>& stop_requested) {
  std::vector<std::string> missing;
  std::optional<std::string> failure;
  TopicCounts required{};
  TopicCounts received{};
  const auto inputs_complete = [&] {
    failure = peer_failure();
    if (failure) return true;
    take_acks_from_setpoints(clock.step, clock.sim_time_ns);
    missing = missing_acks(clock, inbox_.acks, options_.stage, inputs_, outputs_);
    if (!missing.empty()) return false;
    required = required_counts(clock, inbox_.acks, options_.stage, inputs_, outputs_);
    received = inbox_.received;
    for (const DataTopic x : options_.inputs) {
      const auto i = static_cast<std::size_t>(x);
      if (received[i] < required[i]) return false;
    }
    return true;
  };
  switch (wait_on(inbox_, inputs_complete, steady_clock::now() + options_.timeout, options_.heartbeat,
                  [this] { publish_status(state_, ""); }, stop_requested)) {
    case WaitEnd::stop: return stopped(clock.step);
    case WaitEnd::timeout: {
      std::string what;
      if (!missing.empty()) {
        for (const auto& n : missing) what += (what.empty() ? "" : ", ") + n;
        what = "no StepAck from " + what;
      } else {
        for (const DataTopic x : options_.inputs) {
          const auto i = static_cast<std::size_t>(x);
          if (received[i] < required[i]) {
            what += (what.empty() ? "" : ", ") + std::to_string(received[i]) + " of " + std::to_string(required[i]) +
                    " " + std::string(topic_name(static_cast<Topic>(x))) + " samples";
          }
        }
        what = "received only " + what;
      }
      return fail("step " + std::to_string(clock.step) + ": " + what + " within " + seconds_text(options_.timeout),
                  steps_);
    }
    case WaitEnd::ready: break;
  }
  if (failure) return end_because(*failure);
  required_ = required;
  return std::nullopt;
}

// The inputs delivered at <= t => on_step => outputs published, if the participant's rate makes this step due
std::optional<RunResult> LockstepParticipant::act(const Clock& clock, const StepFunction& on_step) {
  last_time_ = clock.sim_time_ns;
  SimTime due_time = clock.sim_time_ns;
  bool due = true;
  if (grid_) {
    due = grid_->time_of(next_due_) <= clock.sim_time_ns;
    if (due) {
      due_time = grid_->time_of(next_due_);
      next_due_ = grid_->first_at_or_after(clock.sim_time_ns + 1);
    }
  }
  if (!due) return std::nullopt;
  StepInputs in = take_inputs(clock, due_time);
  StepOutputs out(*transport_, options_, published_, health_, clock.sim_time_ns, clock.step_ns,
                  ack_in_setpoints_ ? &held_setpoint_ : nullptr);
  try {
    on_step(in, out);
    if (held_setpoint_) {  // rule 7: the step's last Setpoint, for its StepAck
      held_setpoint_->ends_step = true;
      transport_->publish(Message(std::move(*held_setpoint_)));
      held_setpoint_.reset();
      acked_in_setpoint_ = true;
    }
  } catch (const std::exception& e) {
    return fail("step " + std::to_string(clock.step) + " at t = " + std::to_string(to_seconds(clock.sim_time_ns)) +
                    " s: " + e.what(),
                steps_);
  }
  ++steps_;
  return std::nullopt;
}

// StepAcks are read only from upstream participants (rule 2), and the roster is the run's: without an upstream in
// it, or in real time (nobody acks), the StepAck reader only costs deliveries (the lockstep is CPU-bound: each
// delivery wakes a transport thread), so it is deleted.
std::optional<RunResult> LockstepParticipant::drop_unneeded_acks(const Clock& clock) {
  if (clock.lockstep && !missing_acks(clock, AckTable{}, options_.stage, inputs_, outputs_).empty()) return std::nullopt;
  try {
    transport_->unsubscribe(Topic::step_ack);
  } catch (const std::exception& e) {
    return fail(std::string("transport failure: ") + e.what(), steps_);
  }
  return std::nullopt;
}

// Rule 7: the upstream's Setpoint of step k with ends_step stands for its StepAck(k), its counts that Setpoint's
// seq + 1 (Setpoint is its only output).
void LockstepParticipant::take_acks_from_setpoints(std::uint64_t k, SimTime t) {
  if (!setpoint_acker_) return;
  const auto it = inbox_.acks.find(*setpoint_acker_);
  if (it != inbox_.acks.end() && it->second.step >= k) return;
  for (const Received& r : inbox_.data[static_cast<std::size_t>(DataTopic::setpoint)]) {
    const auto& s = std::get<Setpoint>(r.message);
    if (!s.ends_step || s.sim_time_ns != t) continue;
    StepAck ack;
    ack.robot_id = options_.robot_id;
    ack.participant = *setpoint_acker_;
    ack.step = k;
    ack.counts[static_cast<std::size_t>(DataTopic::setpoint)] = s.seq + 1;
    inbox_.acks[*setpoint_acker_] = std::move(ack);
    return;
  }
}

// Rule 7, on the first Clock: whether this participant's last Setpoint of a step stands for its StepAck, and whose
// Setpoints stand for the StepAck of the upstream it reads them from.
void LockstepParticipant::use_acks_in_setpoints(const Clock& clock) {
  if (!clock.lockstep) return;
  ack_in_setpoints_ = ack_in_setpoints(clock, options_.name);
  if (ack_in_setpoints_) spdlog::info("{}: its last Setpoint of a step stands for its StepAck (lockstep rule 7)", options_.name);
  if ((inputs_ & mask_of(DataTopic::setpoint)) == 0) return;
  std::lock_guard lock(inbox_.mutex);
  for (const RosterEntry& q : clock.roster) {
    if (q.name != options_.name && ack_in_setpoints(clock, q.name)) setpoint_acker_ = q.name;
  }
}

// Rule 6: a participant whose data tell it all that its Clocks would deletes its Clock reader (one delivery less
// per step) and takes its steps from the data.
std::optional<RunResult> LockstepParticipant::take_steps_from_data(const Clock& clock) {
  step_source_ = step_source(clock, options_.name);
  if (step_source_.kind == StepSource::Kind::clocks) return std::nullopt;
  try {
    transport_->unsubscribe(Topic::clock);
  } catch (const std::exception& e) {
    return fail(std::string("transport failure: ") + e.what(), steps_);
  }
  first_clock_ = clock;
  spdlog::info("{}: takes its steps from {} (lockstep rule 6): reads Clock(0) only", options_.name,
               step_source_.kind == StepSource::Kind::states ? std::string("the RobotStates")
                                                              : "the StepAcks of " + step_source_.upstream);
  return std::nullopt;
}

// Lockstep, a declared cadence (rule 5): what this participant published by the end of this step is what it
// declared, which the others count on without its StepAck
std::optional<RunResult> LockstepParticipant::check_cadence(const Clock& clock) {
  if (!clock.lockstep || !options_.cadence.declared()) return std::nullopt;
  const std::uint64_t declared = declared_count(options_.cadence, clock.step_ns, clock.step);
  for (const DataTopic x : options_.outputs) {
    const std::uint64_t published = published_[static_cast<std::size_t>(x)];
    if (published != declared) {
      return fail("step " + std::to_string(clock.step) + ": published " + std::to_string(published) + " " +
                      std::string(topic_name(static_cast<Topic>(x))) + " samples in all, but its declared output " +
                      "cadence makes " + std::to_string(declared),
                  steps_);
    }
  }
  return std::nullopt;
}

// Lockstep: the StepAck of this step, with the counts of everything published so far, if anyone waits for it
std::optional<RunResult> LockstepParticipant::acknowledge(const Clock& clock) {
  if (!clock.lockstep) return std::nullopt;
  if (acked_in_setpoint_) {  // rule 7: its last Setpoint said it
    acked_in_setpoint_ = false;
    return std::nullopt;
  }
  const auto me = std::ranges::find(clock.roster, options_.name, &RosterEntry::name);  // there: check_clock
  if (me != clock.roster.end() &&
      !acks_needed(clock, static_cast<std::size_t>(me - clock.roster.begin()))) {
    return std::nullopt;
  }
  StepAck ack;
  ack.robot_id = options_.robot_id;
  ack.participant = options_.name;
  ack.step = clock.step;
  ack.counts = published_;
  try {
    transport_->publish(Message(std::move(ack)));
  } catch (const std::exception& e) {
    return fail(std::string("cannot publish StepAck: ") + e.what(), steps_);
  }
  return std::nullopt;
}

RunResult LockstepParticipant::run(const StepFunction& on_step, const std::function<bool()>& stop_requested) {
  grid_.reset();
  if (options_.rate_hz) grid_ = RateGrid::from_hz(*options_.rate_hz, options_.name + ": rate");
  next_due_ = 0;
  next_step_ = 0;
  steps_ = 0;
  started_ = false;
  deadlines_set_ = false;
  state_ = ParticipantState::joining;
  last_beat_ = steady_clock::now();
  publish_status(state_, "");
  while (true) {
    if (stop_requested && stop_requested()) return stopped(next_step_);
    Clock clock;
    if (first_clock_) {
      if (auto r = await_step_in_data(stop_requested, clock)) return *r;  // => the Clock of step k, from the data
    } else {
      if (auto r = await_clock(stop_requested, clock)) return *r;      // => the Clock of step k
    }
    if (auto r = check_clock(clock)) return *r;
    if (clock.end_of_run) {
      last_time_ = clock.sim_time_ns;
      transport_->end_deadlines();
      publish_status(ParticipantState::finished, "");
      transport_->flush(std::chrono::milliseconds(1000));
      return {RunOutcome::finished, "", steps_};
    }
    if (!clock.lockstep && started_ && clock.step > next_step_) health_.deadline_misses += clock.step - next_step_;
    if (!clock.lockstep && !deadlines_set_) {
      try {
        set_deadlines(clock);
      } catch (const std::exception& e) {
        return fail(std::string("transport failure: ") + e.what(), steps_);
      }
    }
    if (!acks_needed_checked_) {
      acks_needed_checked_ = true;
      if (auto r = drop_unneeded_acks(clock)) return *r;
      if (auto r = take_steps_from_data(clock)) return *r;
      use_acks_in_setpoints(clock);
    }
    watch_peers();
    if (!clock.lockstep && steady_clock::now() - last_beat_ > std::chrono::seconds(1)) {
      publish_status(ParticipantState::running, "");
      last_beat_ = steady_clock::now();
    }
    started_ = true;
    state_ = ParticipantState::running;
    roster_clock_ = clock;
    if (clock.lockstep) {
      if (auto r = await_inputs(clock, stop_requested)) return *r;     // lower stages' acks and samples of step k
    } else {
      if (auto r = await_inputs_briefly(clock, stop_requested)) return *r;  // upstream samples of t_k, briefly
    }
    if (auto r = act(clock, on_step)) return *r;                       // inputs at <= t_k => on_step => outputs
    if (auto r = check_cadence(clock)) return *r;                      // as declared
    if (auto r = acknowledge(clock)) return *r;                        // => StepAck of step k
    next_step_ = clock.step + 1;
  }
}

int exit_code(const RunResult& result) {
  switch (result.outcome) {
    case RunOutcome::finished: return 0;
    case RunOutcome::stopped: spdlog::info("{}", result.message); return 0;
    case RunOutcome::failed: spdlog::error("{}", result.message); return 1;
  }
  return 1;
}

}  // namespace softloop::cosim
