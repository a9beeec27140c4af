#pragma once
// ClockMaster: the physics side of a run. It waits for the expected participants, then steps a Plant in
// macro steps of h, publishing RobotState on its own rate grid and Clock(k) at every t_k = k h, applying
// validated TendonCommands with zero-order hold (cosim/tendon_validation.hpp). In lockstep mode it waits
// for every StepAck(k) and every announced command before integrating [t_k, t_{k+1}] (cosim/lockstep.hpp);
// in real-time mode it paces t_k to the wall clock (cosim/pacer.hpp) and waits for nobody.
//
// Call order: construct -> run() once -> destroy. run() never throws; it returns
//   finished - t reached the duration; the end-of-run Clock and Status finished were published;
//   stopped  - stop_requested() became true (the others then fail: the run is incomplete);
//   failed   - a participant was missing, failed, lost or timed out (lockstep), the solver failed under policy
//              stop, or another physics for the same robot started before this one (refused: this one then
//              publishes nothing more, so the first run goes on undisturbed).
// Real time: a participant that dies (its liveliness lease expires) or stops does not end the run: it is
// logged and counted (peers_lost); if it published TendonCommands the held tensions follow on_command_loss;
// a restarted process is logged (peers_back) and its commands are applied again.
// Time: RobotStates are published at the instants of the state grid in [0, duration); a macro step is split
// at those instants, so any state rate works with any h. Commands take effect at macro-step boundaries.

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cosim/identity.hpp"
#include "cosim/inbox.hpp"
#include "cosim/loop_latency.hpp"
#include "cosim/pacer.hpp"
#include "cosim/participant.hpp"
#include "cosim/plant.hpp"
#include "cosim/rate_limited_log.hpp"
#include "cosim/tendon_validation.hpp"
#include "cosim/time.hpp"

namespace softloop::cosim {

enum class SolverFailurePolicy { stop, reset };
// Real time, a command source lost: keep the last applied tensions, or relax them to each tendon's minimum.
enum class CommandLossPolicy { hold, relax };

struct MasterOptions {
  std::string robot_id = "arm0";
  std::string name = "physics";
  std::vector<std::string> participants;   // lockstep participants to wait for before step 0
  SimTime step_ns = 10'000'000;            // [ns] macro step h
  SimTime duration_ns = 0;                 // [ns] end of the run; 0 = until stopped
  double state_rate_hz = 100.0;            // [Hz] RobotState rate
  std::optional<double> real_time_factor;  // set: real-time mode at this factor; unset: lockstep
  OutOfRangePolicy out_of_range = OutOfRangePolicy::clamp;
  SolverFailurePolicy on_solver_failure = SolverFailurePolicy::stop;
  std::chrono::milliseconds timeout{10'000};   // wall time without progress before the run fails
  std::chrono::milliseconds heartbeat{250};    // Status period while waiting
  std::function<void(const RobotState&)> on_state;  // called with every published state (recording)
  // Real time: when a participant that publishes TendonCommand is lost or stops, hold the tensions, or relax
  // them to each tendon's minimum once `relax_after` of wall time has passed without any command.
  CommandLossPolicy on_command_loss = CommandLossPolicy::hold;
  std::chrono::milliseconds relax_after{500};
};

struct MasterCounters {
  std::uint64_t steps = 0;              // [-] macro steps integrated
  std::uint64_t states = 0;             // [-] RobotStates published
  std::uint64_t commands_received = 0;  // [-]
  std::uint64_t commands_rejected = 0;  // [-]
  std::uint64_t commands_clamped = 0;   // [-]
  std::uint64_t solver_failures = 0;    // [-]
  std::uint64_t deadline_misses = 0;    // [-] real time: steps begun more than h/factor late (pacing)
  std::uint64_t dds_deadline_missed = 0;  // [-] real time: DDS deadline misses of Clock and RobotState
  std::uint64_t peers_lost = 0;         // [-] participants that died (liveliness lease) or stopped
  std::uint64_t peers_back = 0;         // [-] participants that came back after that
  std::uint64_t relaxations = 0;        // [-] times the tensions were relaxed under on_command_loss relax
  double wait_seconds = 0.0;            // [s] wall time spent waiting for acks and commands (lockstep)
  double plant_seconds = 0.0;           // [s] wall time spent in Plant::advance_to
  double loop_seconds = 0.0;            // [s] wall time from Clock(0) to the end-of-run Clock
};

class ClockMaster {
 public:
  // Throws std::invalid_argument naming the option if `options` is invalid.
  ClockMaster(std::unique_ptr<Transport> transport, MasterOptions options);
  ~ClockMaster();
  ClockMaster(const ClockMaster&) = delete;
  ClockMaster& operator=(const ClockMaster&) = delete;

  RunResult run(Plant& plant, const std::function<bool()>& stop_requested);
  const MasterCounters& counters() const { return counters_; }
  // [ns] the newest Clock's t_k
  SimTime sim_time() const { return last_time_; }
  // Real time: sense -> control -> command latency of the loop (cosim/loop_latency.hpp); empty in lockstep.
  LatencySummary loop_latency() const { return latency_.summary(); }
  // The participants of the run, by stage then name (empty before the roster is complete).
  const std::vector<RosterEntry>& roster() const { return roster_; }

 private:
  void publish_status(ParticipantState state, const std::string& message);
  void publish_state(Plant& plant, SimTime t, const PlantStep& step);
  void apply_commands(Plant& plant, SimTime t);
  SimTime next_command_time(SimTime t);
  RunResult fail(std::string message);
  RunResult refuse(std::string message);
  RunResult stop(std::uint64_t step);
  std::optional<std::string> roster_failure() const;  // requires inbox_.mutex
  std::uint64_t roster_commands_received();           // requires inbox_.mutex

  // The stages of run(), in order. Each returns the run's result when the run ends there.
  std::optional<RunResult> await_roster(const std::function<bool()>& stop_requested);
  Clock publish_clock(std::uint64_t k, SimTime t);
  RunResult finish();
  std::optional<RunResult> await_step(const Clock& clock, const std::function<bool()>& stop_requested);
  std::optional<RunResult> integrate(Plant& plant, SimTime t, SimTime t_next);
  void pace(SimTime t_next);
  std::optional<RunResult> watch_peers(Plant& plant);

  std::unique_ptr<Transport> transport_;
  MasterOptions options_;
  Inbox inbox_;
  MasterCounters counters_;
  std::vector<RosterEntry> roster_;
  std::vector<double> applied_;   // [N] the command being held
  std::vector<double> scratch_;   // [N]
  TensionRange range_;
  RobotState state_;
  SimTime last_time_ = 0;
  RateLimitedLog bad_command_log_;
  RateLimitedLog late_step_log_;
  LoopLatency latency_;
  std::vector<std::string> warned_sources_;
  std::uint64_t commands_scanned_ = 0;       // [-] TendonCommands received and looked at by roster_commands_received
  std::uint64_t commands_off_roster_ = 0;    // [-] of them, from a source not in the roster
  // the run in progress
  bool lockstep_ = true;
  bool acks_dropped_ = false;  // the StepAck reader was deleted: no StepAck is needed again (rules 5, 6)
  ParticipantState run_state_ = ParticipantState::joining;
  std::optional<RateGrid> state_grid_;  // RobotState instants
  double state_period_s_ = 0.0;         // [s]
  std::int64_t next_state_ = 0;         // index of the next RobotState instant on state_grid_
  std::optional<Pacer> pacer_;          // real time only
  std::chrono::steady_clock::time_point loop_start_, last_beat_;
  std::function<bool()> stop_requested_;
  // who this process is; peers that left
  Identity identity_;
  std::chrono::steady_clock::time_point created_;
  std::map<std::string, std::chrono::steady_clock::time_point> command_gaps_;  // lost command sources => since
  std::chrono::steady_clock::time_point last_command_{};  // wall time a command last changed the tensions
  bool relaxed_ = false;
};

}  // namespace softloop::cosim
