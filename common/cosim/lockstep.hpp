#pragma once
// The rules of the lockstep protocol, as pure functions over what a participant has received.
//
// Protocol (physics is the clock master; everything else is a participant with a name and a stage):
//  1. Every participant announces itself with Status{state = joining, stage, inputs, outputs}. Once every
//     expected name has announced, physics publishes RobotState for t_0 and Clock(0), whose roster lists every
//     participant with its stage, the data topics it subscribes to and publishes, and its cumulative published
//     sample counts per data topic as of the end of step k-1.
//  2. A participant p of stage s, on Clock(k): waits for StepAck(k) from its upstream, every roster participant
//     q of a stage below s that publishes one of p's inputs (q's step-k output is p's input) or subscribes to one
//     of p's outputs that another roster participant publishes too (p's step-k output must not reach q before q
//     has acted on step k: q could not tell it from the other writer's step k-1 output); p acts in parallel with
//     the other lower stages, which can neither change nor see what p does in step k. It then waits until it
//     has received, per subscribed data topic X,
//         required[X] = clock.state_count (X = RobotState) + sum over roster q of c_q[X],
//         c_q = StepAck_q(k).counts     if q is upstream of p (q acted before us in step k; rule 5: or its
//                                       declared counts, without its StepAck),
//         c_q = clock.roster[q].counts  otherwise         (q's output up to step k-1).
//     DDS orders samples only per writer; counting makes the inputs of every step exactly the same set in
//     every run, whatever the arrival order. It then acts on every input stamped <= t_k among the first
//     required[X] samples received of each topic X (a later sample is output of a step p must not see yet, which
//     a topic's only writer may already have sent), publishes its outputs stamped <= t_k, and publishes
//     StepAck(k, its cumulative counts) (rule 5: if anyone needs it).
//  3. physics waits for StepAck(k) from the whole roster (rule 5: but the covered) and for sum_q c_q[TendonCommand]
//     commands, applies the latest valid command stamped <= t_k, integrates [t_k, t_{k+1}], publishes the
//     RobotStates due in (t_k, t_{k+1}], then Clock(k+1) with the roster counts c_q of step k. A command stamped
//     inside (t_k, t_{k+1}) (published ahead: StepOutputs::publish_at, motor babbling) takes effect at its stamp:
//     the integration is split there.
//  4. No progress for longer than the wall-clock timeout -> the waiting side fails, naming what it waits for.
//     A participant that fails or stops publishes Status{failed|stopped}; everyone else then fails at once.
//  5. A participant may declare in its Status what it will publish (OutputCadence: one sample per instant of a
//     rate grid, a latency after it). Its counts at the end of step k are then declared_counts(), and it fails the
//     run if what it published differs. Nobody needs its StepAck to count its samples: a participant p waits for
//     its StepAck(k) only if it also reads one of p's shared outputs (the order of rule 2), and the physics only
//     if it is not covered at step k: covered when it publishes a sample in step k and that sample is a
//     TendonCommand (whose count the physics waits for) or an input of a downstream participant r, which waited
//     for it, and whose end of step k the physics knows (by r's StepAck, or r is covered itself). The physics
//     must know that every participant ended step k before Clock(k+1), or a late one would miss a Clock. A
//     participant sends StepAck(k) only if someone needs it (the demo's sensing and controller at 100 Hz without
//     latency send none; with a latency of L, the controller acks the steps before its first command).
//  6. A participant may take its steps from the data instead of the Clocks, when the data tell it all that a
//     Clock would (step_source): every other writer of its inputs is upstream of it (counted by its StepAck or
//     declaration) or declared (its counts up to step k-1 are declared_counts), and either
//       states:        the physics publishes a state stamped t_k before Clock(k) at every step
//                      (Clock.state_at_every_step) and the participant reads RobotState: it acts on step k once
//                      the state stamped t_k = k h is in, or
//       upstream acks: it waits for the StepAck of an upstream participant at every step anyway: it acts on step
//                      k once that StepAck(k) is in.
//     It reads Clock(0) only (the roster), and its Clock(k) is clock_at(Clock(0), k, the state's seq + 1), the
//     same Clock the physics publishes as far as the participant reads it. It cannot miss a step: it takes the
//     states in order from its queue, and no upstream can ack step k+1 before the physics has step k of this
//     participant (its command, or its StepAck or that of one downstream that waited for it). The physics'
//     Status finished ends its run. One delivery less per step (the demo's sensing, planner and controller).
//     So the physics need not know when such a participant q ended step k, if it publishes no TendonCommand and
//     every reader of its outputs is downstream of it (waits for its StepAck, so nobody reads q's counts from
//     the Clock; they are 0 there): q is covered (rule 5) once one such reader exists. When every participant is
//     covered at every later step (master_needs_no_more_acks), the physics deletes its StepAck reader (the demo's
//     planner then sends its StepAcks to the controller only).
//  7. A participant whose only output is Setpoint, of which it is the only writer, may let its last Setpoint of
//     step k stand for its StepAck(k) (Setpoint.ends_step; counts: that Setpoint's seq + 1), when everyone who
//     waits for its StepAck reads Setpoints and the physics needs nothing of it (rule 6): ack_in_setpoints. In
//     a step in which it publishes no Setpoint it sends its StepAck. The demo's planner then sends none while
//     it plans.
//  The last Clock has end_of_run = true (t_K = duration): nobody acts on it; participants finish.
// Data from participants of the same or a higher stage is counted through the roster counts of the Clock
// (their output of earlier steps): a stage-2 controller learns that way how many ModelUpdates a stage-2
// trainer has sent, and takes the trainer's step-k update at step k+1. That needs the topic's samples in one
// order: a topic that a participant of the reader's own stage publishes beside another writer can interleave
// differently from run to run (no shipped process set has one: TendonCommand's several writers are read by the
// physics only).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cosim/messages.hpp"
#include "cosim/time.hpp"

namespace softloop::cosim {

// The newest StepAck per participant name.
using AckTable = std::map<std::string, StepAck>;

// The data topics that more than one roster participant publishes.
TopicMask shared_outputs(const std::vector<RosterEntry>& roster);

// True if q acts before a participant of this stage, inputs and outputs within a step (q is upstream of it:
// rule 2); `shared` = shared_outputs(roster).
bool is_upstream(const RosterEntry& q, std::int16_t stage, TopicMask inputs, TopicMask outputs, TopicMask shared);

// The cadence of `kind` on this rate grid, each instant's sample published latency_ns [ns] after it.
OutputCadence output_cadence(CadenceKind kind, const RateGrid& grid, SimTime latency_ns);

// Why a declared cadence is invalid ("rate_numerator 0, must be > 0"), or nullopt if it is valid (kind none is).
std::optional<std::string> cadence_problem(const OutputCadence& cadence);

// The samples a participant with this declared cadence has published on each output by the end of step k, for
// macro steps of h [ns] (t_k = k h): every_instant #{n : t_n + L <= t_k}; newest_per_step the number of steps
// j <= k whose newest instant d_j (one in (t_{j-1}, t_j]) has d_j + L <= t_k (equal to every_instant when the
// grid's period is at least h). rule 5
std::uint64_t declared_count(const OutputCadence& cadence, SimTime h, std::uint64_t k);
// declared_count on each of q's outputs, 0 elsewhere.
TopicCounts declared_counts(const RosterEntry& q, SimTime h, std::uint64_t k);

// True if a participant of this stage, inputs and outputs must wait for q's StepAck (rules 2 and 5).
bool needs_ack(const RosterEntry& q, std::int16_t stage, TopicMask inputs, TopicMask outputs, TopicMask shared);
// True if the physics must wait for the StepAck(k) of clock.roster[i] at k = clock.step (rules 3, 5 and 6).
bool master_needs_ack(const Clock& clock, std::size_t i);
// True if anyone in the run (the physics or a roster participant) waits for the StepAck(k) of clock.roster[i].
bool acks_needed(const Clock& clock, std::size_t i);
// True if the physics needs no StepAck at step clock.step or later (rules 5, 6): every participant is covered
// at every later step. It then deletes its StepAck reader.
bool master_needs_no_more_acks(const Clock& clock);

// Counts a participant of stage `stage` must have received at step clock.step before acting (rule 2).
// Upstream participants without StepAck(k) yet count with their roster counts; call missing_acks() first.
TopicCounts required_counts(const Clock& clock, const AckTable& acks, std::int16_t stage, TopicMask inputs,
                            TopicMask outputs);

// The upstream participants of a participant of this stage, inputs and outputs whose StepAck(clock.step) has
// not arrived (rule 2), in roster order.
std::vector<std::string> missing_acks(const Clock& clock, const AckTable& acks, std::int16_t stage, TopicMask inputs,
                                      TopicMask outputs);
// Every roster participant whose StepAck(clock.step) the physics needs and has not received (rules 3, 5).
std::vector<std::string> missing_acks(const Clock& clock, const AckTable& acks);

// The roster entry for `name`, or nullptr.
const RosterEntry* find_in_roster(const Clock& clock, const std::string& name);

// Each roster participant's counts at the end of step clock.step (rules 3, 5, 6): declared_counts if it declares a
// cadence, else those of its StepAck(step); a participant without either, and one the physics does not hear from
// (rule 6: nobody reads its counts from the Clock), counts zero.
std::vector<TopicCounts> step_counts(const Clock& clock, const AckTable& acks);
// Sums step_counts over the roster.
TopicCounts step_totals(const Clock& clock, const AckTable& acks);

// True if a RobotState stamped t_k exists at every step k: the state grid holds every multiple of h [ns] > 0.
bool state_grid_holds_steps(const RateGrid& state_grid, SimTime h);

// Where a roster participant takes its steps from after Clock(0) (rule 6).
struct StepSource {
  enum class Kind { clocks, states, upstream_acks };
  Kind kind = Kind::clocks;
  std::string upstream;  // upstream_acks: the participant whose StepAck(k) starts step k
};
StepSource step_source(const Clock& first, const std::string& name);

// True if the roster participant `name` lets its last Setpoint of a step stand for its StepAck (rule 7).
bool ack_in_setpoints(const Clock& first, const std::string& name);

// t_k = k h [ns], saturated at INT64_MAX (a Clock from outside may carry any h; no state is stamped there).
SimTime step_time(std::uint64_t k, SimTime h);

// The Clock of step k >= 1 as a participant of rule 6 reads it, from the first Clock and the number of states
// published up to t_k = k h (the state stamped t_k included; 0 for a participant that reads no state): the declared
// participants' roster counts are those of step k-1; the others' stay those of the first Clock (such a participant
// reads none of their topics).
Clock clock_at(const Clock& first, std::uint64_t k, std::uint64_t state_count);

// The number of messages in the longest chain a macro step waits for (rules 2-3): Clock(k) to a participant
// without upstream, a StepAck from each participant to the next one downstream, the last one's StepAck to the
// physics; 0 without participants.
int critical_path_hops(const std::vector<RosterEntry>& roster);

// "sensing (stage 1), cmd (stage 2)"
std::string describe_roster(const std::vector<RosterEntry>& roster);

}  // namespace softloop::cosim
