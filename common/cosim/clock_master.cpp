#include "cosim/clock_master.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>

#include <spdlog/spdlog.h>

namespace softloop::cosim {

using std::chrono::steady_clock;

namespace {
double seconds_since(steady_clock::time_point t0) {
  return std::chrono::duration<double>(steady_clock::now() - t0).count();
}
std::string seconds_text(std::chrono::milliseconds ms) {
  return std::to_string(ms.count() / 1000.0).substr(0, 5) + " s";
}
}  // namespace

ClockMaster::ClockMaster(std::unique_ptr<Transport> transport, MasterOptions options)
    : transport_(std::move(transport)), options_(std::move(options)), inbox_(options_.robot_id) {
  if (options_.step_ns <= 0) {
    throw std::invalid_argument("macro step = " + std::to_string(options_.step_ns) + " ns: must be positive");
  }
  if (options_.duration_ns < 0) {
    throw std::invalid_argument("duration = " + std::to_string(to_seconds(options_.duration_ns)) +
                                " s: must be >= 0 (0 runs until stopped)");
  }
  RateGrid::from_hz(options_.state_rate_hz, "state rate");
  if (options_.real_time_factor &&
      !(std::isfinite(*options_.real_time_factor) && *options_.real_time_factor >= kMinRealTimeFactor)) {
    throw std::invalid_argument("real-time factor = " + std::to_string(*options_.real_time_factor) +
                                ": must be a finite number >= " + std::to_string(kMinRealTimeFactor));
  }
  if (options_.relax_after.count() < 0) throw std::invalid_argument("relax after: must be >= 0");
  if (options_.participants.size() > kMaxParticipants) {
    throw std::invalid_argument("participants: " + std::to_string(options_.participants.size()) +
                                " named, at most " + std::to_string(kMaxParticipants));
  }
  std::set<std::string> unique;
  for (const auto& n : options_.participants) {
    if (n.empty() || n.size() >= kMaxNameLength || n == options_.name || !unique.insert(n).second) {
      throw std::invalid_argument("participants: \"" + n + "\": names must be unique, 1 to 31 characters, not \"" +
                                  options_.name + "\"");
    }
  }
  if (options_.timeout.count() <= 0) throw std::invalid_argument("timeout: must be positive");
  identity_ = new_identity();
  created_ = steady_clock::now();
  inbox_.peers.set_self(self_status(options_.robot_id, options_.name, identity_));
  transport_->advertise(Topic::robot_state);
  transport_->advertise(Topic::clock);
  transport_->advertise(Topic::status);
  const Topic subs[] = {Topic::step_ack, Topic::status};
  inbox_.attach(*transport_, subs);
  transport_->subscribe(Topic::tendon_command, [this](Message&& m) {
    if (options_.real_time_factor && robot_id_of(m) == options_.robot_id) {
      latency_.on_command(std::get<TendonCommand>(m).measurement_time_ns, steady_clock::now());
    }
    inbox_.receive(std::move(m));
  });
}

ClockMaster::~ClockMaster() {
  transport_->flush(std::chrono::milliseconds(200));
  transport_->close();
}

void ClockMaster::publish_status(ParticipantState state, const std::string& message) {
  Status s;
  s.robot_id = options_.robot_id;
  s.participant = options_.name;
  s.stage = -1;
  s.state = state;
  s.sim_time_ns = last_time_;
  s.samples_received = counters_.commands_received;
  s.commands_rejected = counters_.commands_rejected;
  s.commands_clamped = counters_.commands_clamped;
  s.deadline_misses = counters_.deadline_misses;
  s.solver_failures = counters_.solver_failures;
  s.message = message.substr(0, 255);
  stamp(s, identity_);
  counters_.dds_deadline_missed = transport_->deadline_misses();
  s.dds_deadline_missed = counters_.dds_deadline_missed;
  s.peers_lost = counters_.peers_lost;
  try {
    transport_->publish(Message(std::move(s)));
  } catch (const std::exception& e) {
    spdlog::warn("cannot publish Status: {}", e.what());
  }
}

RunResult ClockMaster::fail(std::string message) {
  publish_status(ParticipantState::failed, message);
  transport_->flush(std::chrono::milliseconds(500));
  return {RunOutcome::failed, std::move(message), counters_.steps};
}

// Another physics of this robot was there first: leave without a word on the wire (a Status failed under the
// shared key would end the other's run).
RunResult ClockMaster::refuse(std::string message) { return {RunOutcome::failed, std::move(message), counters_.steps}; }

RunResult ClockMaster::stop(std::uint64_t step) {
  std::string message = "stopped at step " + std::to_string(step);
  publish_status(ParticipantState::stopped, message);
  transport_->flush(std::chrono::milliseconds(500));
  return {RunOutcome::stopped, std::move(message), counters_.steps};
}

std::optional<std::string> ClockMaster::roster_failure() const {
  for (const RosterEntry& q : roster_) {
    const auto it = inbox_.statuses.find(q.name);
    if (it == inbox_.statuses.end()) continue;
    const Status& s = it->second;
    if (s.state == ParticipantState::failed || s.state == ParticipantState::stopped ||
        s.state == ParticipantState::finished) {
      return q.name + " " + std::string(state_name(s.state)) + (s.message.empty() ? "" : ": " + s.message);
    }
    if (auto why = inbox_.peers.down_reason(q.name)) return *why;
  }
  return std::nullopt;
}

void ClockMaster::publish_state(Plant& plant, SimTime t, const PlantStep& step) {
  state_.robot_id = options_.robot_id;
  state_.seq = counters_.states;
  state_.sim_time_ns = t;
  plant.read_state(state_);
  state_.solver_status = step.status;
  state_.solver_message = step.message.substr(0, 127);
  const auto sent = steady_clock::now();
  transport_->publish(Message(state_));
  if (options_.real_time_factor) latency_.on_state(t, sent);
  ++counters_.states;
  if (options_.on_state) options_.on_state(state_);
}

// Lockstep: the TendonCommands received from roster participants. A command from elsewhere (softloop-cmd not
// among --participants) is applied, with a warning, but does not count: the count the physics waits for is the
// roster's (rules 3, 5), which a stray sample must not make complete before a declared controller's command.
// Every received command is looked at once, in arrival order, while it is still queued (here or in
// apply_commands, which takes them off the queue).
std::uint64_t ClockMaster::roster_commands_received() {
  for (const Received& r : inbox_.data[static_cast<std::size_t>(DataTopic::tendon_command)]) {
    if (r.n < commands_scanned_) continue;
    commands_scanned_ = r.n + 1;
    const std::string& source = std::get<TendonCommand>(r.message).source;
    if (std::ranges::none_of(roster_, [&](const RosterEntry& e) { return e.name == source; })) ++commands_off_roster_;
  }
  return inbox_.received[static_cast<std::size_t>(DataTopic::tendon_command)] - commands_off_roster_;
}

// The latest valid command stamped <= t wins (zero-order hold); ties in time go to the greater source name.
void ClockMaster::apply_commands(Plant& plant, SimTime t) {
  std::vector<TendonCommand> commands;
  {
    std::lock_guard lock(inbox_.mutex);
    if (lockstep_) roster_commands_received();  // before they leave the queue
    auto& q = inbox_.data[static_cast<std::size_t>(DataTopic::tendon_command)];
    for (auto it = q.begin(); it != q.end();) {
      auto& c = std::get<TendonCommand>(it->message);
      if (c.sim_time_ns <= t) {
        commands.push_back(std::move(c));
        it = q.erase(it);
      } else {
        ++it;
      }
    }
  }
  if (commands.empty()) return;
  std::ranges::sort(commands, {}, [](const TendonCommand& c) { return std::tie(c.sim_time_ns, c.source, c.seq); });
  bool changed = false;
  for (const TendonCommand& c : commands) {
    ++counters_.commands_received;
    if (options_.real_time_factor == std::nullopt && !roster_.empty() &&
        std::ranges::none_of(roster_, [&](const RosterEntry& e) { return e.name == c.source; }) &&
        std::ranges::find(warned_sources_, c.source) == warned_sources_.end()) {
      warned_sources_.push_back(c.source);
      spdlog::warn("TendonCommand from \"{}\", which is not a lockstep participant: the run is not deterministic",
                   c.source);
    }
    const CommandCheck check = check_tensions(c.tension, range_, options_.out_of_range, scratch_);
    if (check.verdict == Verdict::rejected) {
      ++counters_.commands_rejected;
    } else {
      if (check.verdict == Verdict::clamped) ++counters_.commands_clamped;
      std::swap(applied_, scratch_);
      changed = true;
    }
    if (check.verdict != Verdict::accepted) {
      if (const auto suppressed = bad_command_log_.should_log(steady_clock::now())) {
        spdlog::warn("TendonCommand #{} from \"{}\" at t = {} s {}: {}{}", c.seq, c.source,
                     to_seconds(c.sim_time_ns), check.verdict == Verdict::rejected ? "rejected" : "clamped",
                     check.reason,
                     *suppressed ? " (" + std::to_string(*suppressed) + " similar messages suppressed)" : "");
      }
    }
  }
  if (changed) {
    plant.set_tensions(applied_);
    last_command_ = steady_clock::now();
    relaxed_ = false;
  }
}

// Every expected participant announced itself: Status of each => roster_ (sorted by stage, then name).
std::optional<RunResult> ClockMaster::await_roster(const std::function<bool()>& stop_requested) {
  publish_status(run_state_, "");
  std::vector<std::string> missing;
  std::optional<std::string> failure, refusal;
  const auto discovered = created_ + transport_->discovery_time();
  const auto all_present = [&] {
    refusal = inbox_.peers.refusal();
    if (refusal) return true;
    missing.clear();
    for (const auto& n : options_.participants) {
      const auto it = inbox_.statuses.find(n);
      if (it == inbox_.statuses.end()) {
        missing.push_back(n);
      } else if (it->second.state == ParticipantState::failed || it->second.state == ParticipantState::stopped) {
        failure = n + " " + std::string(state_name(it->second.state)) + ": " + it->second.message;
        return true;
      }
    }
    return missing.empty() && steady_clock::now() >= discovered;
  };
  switch (wait_on(inbox_, all_present, steady_clock::now() + options_.timeout, options_.heartbeat,
                  [this] { publish_status(run_state_, ""); }, stop_requested)) {
    case WaitEnd::stop: return stop(0);
    case WaitEnd::timeout: {
      std::string m;
      for (const auto& n : missing) m += (m.empty() ? "" : ", ") + n;
      return fail("no Status from " + m + " within " + seconds_text(options_.timeout) +
                  " (started on this domain with --robot-id " + options_.robot_id + "?)");
    }
    case WaitEnd::ready: break;
  }
  if (refusal) return refuse(*refusal);
  if (failure) return fail("stopping because " + *failure);
  {
    std::lock_guard lock(inbox_.mutex);
    for (const auto& n : options_.participants) {
      const Status& s = inbox_.statuses.at(n);
      roster_.push_back({n, s.stage, s.inputs, s.outputs, {}, s.cadence});
      if (const auto problem = cadence_problem(s.cadence)) {
        failure = n + " declares an invalid output cadence (Status.cadence_*): " + *problem;
      }
    }
  }
  if (failure) return fail(*failure);
  std::ranges::sort(roster_, {}, [](const RosterEntry& e) { return std::tie(e.stage, e.name); });
  spdlog::info("{} mode, h = {} ms, roster: {}",
               lockstep_ ? "lockstep" : "real-time x" + std::to_string(*options_.real_time_factor),
               options_.step_ns / 1e6, describe_roster(roster_));
  return std::nullopt;
}

// (k, t_k) => the Clock of step k on the wire
Clock ClockMaster::publish_clock(std::uint64_t k, SimTime t) {
  last_time_ = t;
  Clock clock;
  clock.robot_id = options_.robot_id;
  clock.step = k;
  clock.sim_time_ns = t;
  clock.step_ns = options_.step_ns;
  clock.lockstep = lockstep_;
  clock.end_of_run = options_.duration_ns != 0 && t >= options_.duration_ns;
  clock.state_at_every_step = lockstep_ && state_grid_holds_steps(*state_grid_, options_.step_ns);  // rule 6
  clock.state_count = counters_.states;
  clock.roster = roster_;
  clock.real_time_factor = lockstep_ ? 0.0 : *options_.real_time_factor;
  transport_->publish(Message(clock));
  return clock;
}

// The end-of-run Clock is out: the run is over once every participant has seen it (its Status says so), or
// after 2 s.
RunResult ClockMaster::finish() {
  counters_.loop_seconds = seconds_since(loop_start_);
  transport_->end_deadlines();
  publish_status(ParticipantState::finished, "");
  const auto all_done = [&] {
    return std::ranges::all_of(roster_, [&](const RosterEntry& q) {
      const auto it = inbox_.statuses.find(q.name);
      return it != inbox_.statuses.end() && it->second.state != ParticipantState::joining &&
             it->second.state != ParticipantState::running;
    });
  };
  if (lockstep_) wait_on(inbox_, all_done, steady_clock::now() + std::chrono::seconds(2), options_.heartbeat, nullptr, nullptr);
  return {RunOutcome::finished, "", counters_.steps};
}

// Lockstep: the StepAcks of step k the physics needs (rules 3, 5), and every TendonCommand the acks and the declared
// cadences announce => roster_ counts
std::optional<RunResult> ClockMaster::await_step(const Clock& clock, const std::function<bool()>& stop_requested) {
  const std::uint64_t k = clock.step;
  const auto t0 = steady_clock::now();
  if (!acks_dropped_ && master_needs_no_more_acks(clock)) {
    // rules 5, 6: no StepAck is needed again; deleting the reader spares every later one a delivery here
    transport_->unsubscribe(Topic::step_ack);
    acks_dropped_ = true;
  }
  std::vector<std::string> no_ack;
  std::optional<std::string> failure, refusal;
  std::uint64_t required = 0;
  std::uint64_t received = 0;
  const auto step_complete = [&] {
    // an older physics for this robot whose Status came only after the roster: its participants ack it, not us
    refusal = inbox_.peers.refusal();
    if (refusal) return true;
    failure = roster_failure();
    if (failure) return true;
    no_ack = missing_acks(clock, inbox_.acks);
    if (!no_ack.empty()) return false;
    required = step_totals(clock, inbox_.acks)[static_cast<std::size_t>(DataTopic::tendon_command)];
    received = roster_commands_received();
    return received >= required;
  };
  switch (wait_on(inbox_, step_complete, steady_clock::now() + options_.timeout, options_.heartbeat,
                  [this] { publish_status(run_state_, ""); }, stop_requested)) {
    case WaitEnd::stop: return stop(k);
    case WaitEnd::timeout: {
      std::string m;
      for (const auto& n : no_ack) m += (m.empty() ? "" : ", ") + n;
      return fail("step " + std::to_string(k) + " (t = " + std::to_string(to_seconds(clock.sim_time_ns)) + " s): " +
                  (no_ack.empty() ? "received only " + std::to_string(received) + " of " + std::to_string(required) +
                                        " TendonCommand samples"
                                  : "no StepAck from " + m) +
                  " within " + seconds_text(options_.timeout));
    }
    case WaitEnd::ready: break;
  }
  if (refusal) return refuse(*refusal);
  if (failure) return fail("stopping because " + *failure);
  {
    std::lock_guard lock(inbox_.mutex);
    const std::vector<TopicCounts> counts = step_counts(clock, inbox_.acks);
    for (std::size_t i = 0; i < roster_.size(); ++i) roster_[i].counts = counts[i];
  }
  counters_.wait_seconds += seconds_since(t0);
  return std::nullopt;
}

// The earliest stamp > t of a TendonCommand received and not yet applied; INT64_MAX without one.
SimTime ClockMaster::next_command_time(SimTime t) {
  SimTime next = INT64_MAX;
  std::lock_guard lock(inbox_.mutex);
  for (const auto& r : inbox_.data[static_cast<std::size_t>(DataTopic::tendon_command)]) {
    const SimTime c = std::get<TendonCommand>(r.message).sim_time_ns;
    if (c > t) next = std::min(next, c);
  }
  return next;
}

// (q, q_dot, tensions) over [t_k, t_{k+1}] => RobotStates at the state instants inside it. It goes in pieces that
// end at each state instant and at each command stamp inside the step (a command published ahead:
// StepOutputs::publish_at), and applies the commands stamped <= the piece's start before each piece. A solver
// failure stops the run or resets the plant to rest (on_solver_failure).
std::optional<RunResult> ClockMaster::integrate(Plant& plant, SimTime t, SimTime t_next) {
  const SimTime end = options_.duration_ns;
  SimTime t_cur = t;
  while (t_cur < t_next) {
    apply_commands(plant, t_cur);                                             // TendonCommands => held tensions
    const SimTime s = state_grid_->time_of(next_state_);
    const SimTime piece_end = std::min({s, t_next, next_command_time(t_cur)});
    const auto t0 = steady_clock::now();
    // t in seconds: n * (1 / rate) on the state grid (the arithmetic of softloop-sim's k * dt_out)
    const double t_seconds = piece_end == s ? static_cast<double>(next_state_) * state_period_s_ : to_seconds(piece_end);
    PlantStep result = plant.advance_to(piece_end, t_seconds);
    counters_.plant_seconds += seconds_since(t0);
    t_cur = piece_end;
    if (result.status != SolverStatus::ok) {
      ++counters_.solver_failures;
      const std::string why = "solver failure at t = " + std::to_string(to_seconds(t_cur)) + " s: " + result.message;
      spdlog::error("{}", why);
      publish_state(plant, t_cur, result);
      if (options_.on_solver_failure == SolverFailurePolicy::stop) return fail(why);
      plant.reset(t_cur);
      plant.set_tensions(applied_);
      publish_status(ParticipantState::running, why + "; reset to rest");
    }
    if (piece_end == s) {
      if (pacer_) pacer_->wait_until(s, stop_requested_);
      if ((end == 0 || s < end) && result.status == SolverStatus::ok) publish_state(plant, s, {});
      ++next_state_;
    }
  }
  return std::nullopt;
}

// Real time: wait for t_{k+1} on the wall clock (a late step counts as a deadline miss); a Status every second
void ClockMaster::pace(SimTime t_next) {
  if (pacer_) {
    const std::int64_t late = pacer_->wait_until(t_next, stop_requested_);
    if (static_cast<double>(late) > static_cast<double>(options_.step_ns) / pacer_->factor()) {
      ++counters_.deadline_misses;
      if (const auto suppressed = late_step_log_.should_log(steady_clock::now()))
        spdlog::warn("late step: t = {:.3f} s began {:.1f} ms of wall time late (deadline misses {}, {} not logged)",
                     to_seconds(t_next), 1e-6 * static_cast<double>(late), counters_.deadline_misses, *suppressed);
    }
  }
  if (steady_clock::now() - last_beat_ > std::chrono::seconds(1)) {
    publish_status(run_state_, "");
    last_beat_ = steady_clock::now();
  }
}

// Peers that died, stopped, came back or are duplicated => log lines and counters; in real time, the held
// tensions under on_command_loss. A physics that started before this one => refused.
std::optional<RunResult> ClockMaster::watch_peers(Plant& plant) {
  std::vector<PeerEvent> events;
  std::optional<std::string> refusal;
  {
    std::lock_guard lock(inbox_.mutex);
    events = inbox_.peers.take_events();
    refusal = inbox_.peers.refusal();
  }
  if (refusal) return refuse(*refusal);
  const auto now = steady_clock::now();
  const std::string at = "at t = " + std::to_string(to_seconds(last_time_)) + " s";
  for (const PeerEvent& e : events) {
    const bool source = (e.status.outputs & mask_of(DataTopic::tendon_command)) != 0;
    switch (e.kind) {
      case PeerEvent::Kind::lost:
      case PeerEvent::Kind::left:
      case PeerEvent::Kind::ended: {
        if (e.status.state == ParticipantState::finished) break;
        ++counters_.peers_lost;
        if (lockstep_ || !source) {
          spdlog::warn("{} {}", describe(e), at);
          break;
        }
        command_gaps_.emplace(e.name, e.when);
        std::string held;
        for (const double T : applied_) held += (held.empty() ? "" : ", ") + std::to_string(T).substr(0, 6);
        spdlog::warn("{} {}: it published TendonCommands; {}", describe(e), at,
                     options_.on_command_loss == CommandLossPolicy::hold
                         ? "holding the tensions (" + held + ") N"
                         : "holding (" + held + ") N, relaxing to the minimum after " +
                               seconds_text(options_.relax_after) + " without a command");
        break;
      }
      case PeerEvent::Kind::back:
        ++counters_.peers_back;
        spdlog::info("{} {}{}", describe(e), at,
                     command_gaps_.erase(e.name) ? ": its commands are applied again" : "");
        break;
      case PeerEvent::Kind::duplicate:
        spdlog::warn("{} {}: the later one refuses itself", describe(e), at);
        break;
    }
  }
  if (!lockstep_ && options_.on_command_loss == CommandLossPolicy::relax && !relaxed_ && !command_gaps_.empty()) {
    auto since = now;
    for (const auto& [name, t] : command_gaps_) since = std::min(since, t);
    // relax_after without a command, counted from the loss (a command already on its way may still land after it)
    since = std::max(since, last_command_);
    if (now - since >= options_.relax_after) {
      applied_ = range_.min;
      plant.set_tensions(applied_);
      relaxed_ = true;
      ++counters_.relaxations;
      std::string names;
      for (const auto& [name, t] : command_gaps_) names += (names.empty() ? "" : ", ") + name;
      spdlog::warn("tensions relaxed to each tendon's minimum {}: no TendonCommand for {:.3f} s since {} went away", at,
                   std::chrono::duration<double>(now - since).count(), names);
    }
  }
  return std::nullopt;
}

RunResult ClockMaster::run(Plant& plant, const std::function<bool()>& stop_requested) {
  stop_requested_ = stop_requested;
  range_ = plant.tension_range();
  applied_ = range_.min;  // before any command: every tendon at its minimum tension
  plant.set_tensions(applied_);
  lockstep_ = !options_.real_time_factor;
  state_grid_.emplace(RateGrid::from_hz(options_.state_rate_hz, "state rate"));
  state_period_s_ = 1.0 / options_.state_rate_hz;
  run_state_ = ParticipantState::joining;

  if (auto r = await_roster(stop_requested)) return *r;

  if (!lockstep_) {
    const double f = *options_.real_time_factor;
    try {
      transport_->set_deadline(Topic::clock, deadline_period(options_.step_ns, f));
      transport_->set_deadline(Topic::robot_state, deadline_period(state_grid_->time_of(1) - state_grid_->time_of(0), f));
    } catch (const std::exception& e) {
      return fail(std::string("transport failure: ") + e.what());
    }
    pacer_.emplace(f);
    pacer_->start();
  }
  run_state_ = ParticipantState::running;
  const SimTime h = options_.step_ns, end = options_.duration_ns;
  next_state_ = 0;
  last_beat_ = loop_start_ = steady_clock::now();
  try {
    if (state_grid_->time_of(next_state_) == 0 && (end == 0 || 0 < end)) {
      publish_state(plant, 0, {});
      ++next_state_;
    }
    SimTime t = 0;
    for (std::uint64_t k = 0;; ++k) {
      const Clock clock = publish_clock(k, t);                                // (k, t_k) => Clock
      if (clock.end_of_run) return finish();
      if (stop_requested && stop_requested()) return stop(k);
      if (lockstep_) {
        if (auto r = await_step(clock, stop_requested)) return *r;           // StepAcks, TendonCommands of step k
      }
      if (auto r = watch_peers(plant)) return *r;                             // peers lost or back => policy
      const SimTime t_next = end == 0 ? t + h : std::min(t + h, end);
      if (auto r = integrate(plant, t, t_next)) return *r;                    // TendonCommands, [t_k, t_{k+1}] => RobotStates
      ++counters_.steps;
      t = t_next;
      pace(t);
    }
  } catch (const std::exception& e) {
    return fail(std::string("transport failure: ") + e.what());
  }
}

}  // namespace softloop::cosim
