// The counting rules of the lockstep protocol (cosim/lockstep.hpp, rules 2, 3 and 5).
#include "cosim/lockstep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

namespace softloop::cosim {
namespace {

constexpr auto kPose = static_cast<std::size_t>(DataTopic::pose_measurement);
constexpr auto kCmd = static_cast<std::size_t>(DataTopic::tendon_command);
constexpr auto kModel = static_cast<std::size_t>(DataTopic::model_update);
constexpr auto kState = static_cast<std::size_t>(DataTopic::robot_state);

constexpr TopicMask kStateIn = mask_of(DataTopic::robot_state);
constexpr TopicMask kControllerIn = mask_of(DataTopic::pose_measurement) | mask_of(DataTopic::setpoint) |
                                    mask_of(DataTopic::model_update);
constexpr TopicMask kPoseOut = mask_of(DataTopic::pose_measurement);
constexpr TopicMask kCommandOut = mask_of(DataTopic::tendon_command);

// The demo's babbling and tracking participants: sensing (RobotState -> PoseMeasurement), controller
// (PoseMeasurement, Setpoint, ModelUpdate -> TendonCommand), trainer (PoseMeasurement -> ModelUpdate).
Clock clock_at(std::uint64_t k) {
  Clock c;
  c.step = k;
  c.state_count = k + 1;
  c.roster = {{"sensing", 1, kStateIn, mask_of(DataTopic::pose_measurement), {}},
              {"controller", 2, kControllerIn, mask_of(DataTopic::tendon_command), {}},
              {"trainer", 2, mask_of(DataTopic::pose_measurement), mask_of(DataTopic::model_update), {}}};
  c.roster[0].counts[kPose] = 10;
  c.roster[1].counts[kCmd] = 4;
  c.roster[2].counts[kModel] = 1;
  return c;
}

// The same Clock at step k.
Clock at_step(Clock c, std::uint64_t k) {
  c.step = k;
  return c;
}

StepAck ack(const std::string& who, std::uint64_t k, std::size_t topic, std::uint64_t n) {
  StepAck a;
  a.participant = who;
  a.step = k;
  a.counts[topic] = n;
  return a;
}

TEST(Lockstep, UpstreamMustAckTheCurrentStep) {
  const Clock c = clock_at(5);
  AckTable acks;
  EXPECT_TRUE(missing_acks(c, acks, 1, kStateIn, kPoseOut).empty());  // sensing waits for nobody
  EXPECT_EQ(missing_acks(c, acks, 2, kControllerIn, kCommandOut), std::vector<std::string>{"sensing"});
  acks["sensing"] = ack("sensing", 4, kPose, 10);  // the previous step's ack does not count
  EXPECT_EQ(missing_acks(c, acks, 2, kControllerIn, kCommandOut), std::vector<std::string>{"sensing"});
  acks["sensing"] = ack("sensing", 5, kPose, 11);
  EXPECT_TRUE(missing_acks(c, acks, 2, kControllerIn, kCommandOut).empty());
  EXPECT_EQ(missing_acks(c, acks), (std::vector<std::string>{"controller", "trainer"}));
}

TEST(Lockstep, ALowerStageThatPublishesNoneOfTheInputsIsNotWaitedFor) {
  Clock c = clock_at(5);
  c.roster.insert(c.roster.begin(), RosterEntry{"planner", 0, 0, mask_of(DataTopic::setpoint), {}});
  AckTable acks;
  EXPECT_TRUE(missing_acks(c, acks, 1, kStateIn, kPoseOut).empty());  // sensing acts in parallel with the planner
  EXPECT_EQ(missing_acks(c, acks, 2, kControllerIn, kCommandOut), (std::vector<std::string>{"planner", "sensing"}));
  const TopicMask shared = shared_outputs(c.roster);
  EXPECT_FALSE(is_upstream(c.roster[0], 1, kStateIn, kPoseOut, shared));
  EXPECT_TRUE(is_upstream(c.roster[0], 2, kControllerIn, kCommandOut, shared));
  EXPECT_FALSE(is_upstream(c.roster[2], 2, kControllerIn, kCommandOut, shared));  // the same stage is never upstream
  EXPECT_EQ(missing_acks(c, acks), (std::vector<std::string>{"planner", "sensing", "controller", "trainer"}));
}

TEST(Lockstep, ALowerStageThatReadsAnOutputOfItsOnlyWriterActsBesideIt) {
  // the demo's planner reads poses: it counts sensing's poses up to step k-1 and takes no more (rule 2), so
  // sensing's pose of step k may reach it early; sensing need not wait
  Clock c = clock_at(5);
  c.roster.insert(c.roster.begin(), RosterEntry{"planner", 0, kStateIn | kPoseOut, mask_of(DataTopic::setpoint), {}});
  AckTable acks;
  const TopicMask shared = shared_outputs(c.roster);
  EXPECT_EQ(shared, 0);
  EXPECT_FALSE(is_upstream(c.roster[0], 1, kStateIn, kPoseOut, shared));
  EXPECT_TRUE(missing_acks(c, acks, 1, kStateIn, kPoseOut).empty());
  EXPECT_EQ(critical_path_hops(c.roster), 3);  // Clock -> sensing -> controller -> physics; the planner beside
  EXPECT_EQ(required_counts(c, acks, 0, kStateIn | kPoseOut, mask_of(DataTopic::setpoint))[kPose], 10u);
}

TEST(Lockstep, ALowerStageThatReadsAnOutputOfTwoWritersActsFirst) {
  // with a second writer of poses, the planner could not tell sensing's pose of step k from the other's of k-1
  Clock c = clock_at(5);
  c.roster.insert(c.roster.begin(), RosterEntry{"planner", 0, kStateIn | kPoseOut, mask_of(DataTopic::setpoint), {}});
  c.roster.push_back(RosterEntry{"replayer", 3, 0, kPoseOut, {}});
  AckTable acks;
  const TopicMask shared = shared_outputs(c.roster);
  EXPECT_EQ(shared, kPoseOut);
  EXPECT_TRUE(is_upstream(c.roster[0], 1, kStateIn, kPoseOut, shared));
  EXPECT_EQ(missing_acks(c, acks, 1, kStateIn, kPoseOut), std::vector<std::string>{"planner"});
  EXPECT_FALSE(is_upstream(c.roster[0], 1, kStateIn, 0, shared));  // a sensing that publishes nothing need not wait
  EXPECT_EQ(critical_path_hops(c.roster), 5);  // Clock -> planner -> sensing -> controller -> replayer -> physics
}

TEST(Lockstep, CriticalPathCountsTheLongestChainOfMessages) {
  Clock c = clock_at(0);
  EXPECT_EQ(critical_path_hops(c.roster), 3);  // Clock -> sensing -> controller (or trainer) -> physics
  c.roster.insert(c.roster.begin(), RosterEntry{"planner", 0, 0, mask_of(DataTopic::setpoint), {}});
  EXPECT_EQ(critical_path_hops(c.roster), 3);  // the planner runs beside sensing
  c.roster[1].inputs |= mask_of(DataTopic::setpoint);  // a sensing that reads setpoints waits for the planner
  EXPECT_EQ(critical_path_hops(c.roster), 4);
  EXPECT_EQ(critical_path_hops({c.roster[0]}), 2);
  EXPECT_EQ(critical_path_hops({}), 0);
}

TEST(Lockstep, RequiredCountsUseThisStepForTheUpstreamAndTheRosterOtherwise) {
  const Clock c = clock_at(5);
  AckTable acks;
  acks["sensing"] = ack("sensing", 5, kPose, 11);
  acks["trainer"] = ack("trainer", 5, kModel, 2);  // same stage as the controller: not yet counted
  const TopicCounts controller = required_counts(c, acks, 2, kControllerIn, kCommandOut);
  EXPECT_EQ(controller[kState], 6u);
  EXPECT_EQ(controller[kPose], 11u);   // sensing acted before, in this step
  EXPECT_EQ(controller[kModel], 1u);   // the trainer's ModelUpdates up to step k-1
  EXPECT_EQ(controller[kCmd], 4u);
  const TopicCounts sensing = required_counts(c, acks, 1, kStateIn, kPoseOut);
  EXPECT_EQ(sensing[kPose], 10u);
}

TEST(Lockstep, PhysicsSumsEveryAckOfTheStep) {
  const Clock c = clock_at(5);
  AckTable acks;
  acks["controller"] = ack("controller", 5, kCmd, 5);
  acks["trainer"] = ack("trainer", 4, kCmd, 100);  // stale: ignored
  EXPECT_EQ(step_totals(at_step(c, 5), acks)[kCmd], 5u);
}

constexpr SimTime kH = 10'000'000;  // [ns] 10 ms macro steps

OutputCadence cadence(CadenceKind kind, double rate_hz, SimTime latency_ns) {
  return output_cadence(kind, RateGrid::from_hz(rate_hz, "rate"), latency_ns);
}

// What the participant publishes, simulated step by step as softloop-sensing (every instant, delivered after
// the latency) and softloop-controller (the newest instant of each step, delivered after the latency) do.
std::uint64_t simulated_count(CadenceKind kind, double rate_hz, SimTime latency_ns, std::uint64_t k) {
  const RateGrid grid = RateGrid::from_hz(rate_hz, "rate");
  std::vector<SimTime> due;  // [ns] when each sample decided by step k is delivered
  std::int64_t next = 0;
  for (std::uint64_t j = 0; j <= k; ++j) {
    const SimTime t_j = static_cast<SimTime>(j) * kH;
    if (kind == CadenceKind::every_instant) {
      for (; grid.time_of(next) <= t_j; ++next) due.push_back(grid.time_of(next) + latency_ns);
    } else if (grid.time_of(next) <= t_j) {
      const std::int64_t newest = grid.first_at_or_after(t_j + 1) - 1;
      due.push_back(grid.time_of(newest) + latency_ns);
      next = newest + 1;
    }
  }
  const SimTime t_k = static_cast<SimTime>(k) * kH;
  return static_cast<std::uint64_t>(std::ranges::count_if(due, [&](SimTime d) { return d <= t_k; }));
}

TEST(Lockstep, DeclaredCountsAreWhatTheParticipantPublishes) {
  for (const CadenceKind kind : {CadenceKind::every_instant, CadenceKind::newest_per_step}) {
    for (const double rate : {100.0, 50.0, 30.0, 300.0, 1000.0, 33.25}) {
      for (const SimTime latency : {SimTime{0}, SimTime{15'000'000}, SimTime{20'000'000}, SimTime{3}}) {
        for (std::uint64_t k = 0; k < 60; ++k) {
          ASSERT_EQ(declared_count(cadence(kind, rate, latency), kH, k), simulated_count(kind, rate, latency, k))
              << "kind " << static_cast<int>(kind) << ", " << rate << " Hz, latency " << latency << " ns, step " << k;
        }
      }
    }
  }
  // the two kinds differ above 1/h only: 1 kHz is 10 poses per step, but one command
  EXPECT_EQ(declared_count(cadence(CadenceKind::every_instant, 1000.0, 0), kH, 2), 21u);
  EXPECT_EQ(declared_count(cadence(CadenceKind::newest_per_step, 1000.0, 0), kH, 2), 3u);
  EXPECT_EQ(declared_count(cadence(CadenceKind::every_instant, 100.0, 20'000'000), kH, 1), 0u);  // not yet due
  EXPECT_EQ(declared_count(OutputCadence{}, kH, 7), 0u);
}

TEST(Lockstep, InvalidCadencesAreNamedAndCountNothing) {
  EXPECT_FALSE(cadence_problem(OutputCadence{}));
  EXPECT_FALSE(cadence_problem(cadence(CadenceKind::every_instant, 100.0, 0)));
  const auto problem = [](OutputCadence c) { return cadence_problem(c).value_or(""); };
  EXPECT_EQ(problem({CadenceKind::every_instant, 0, 1, 0}), "rate_numerator 0, must be > 0");
  EXPECT_EQ(problem({CadenceKind::every_instant, 100, -1, 0}), "rate_denominator -1, must be > 0");
  EXPECT_EQ(problem({CadenceKind::every_instant, 100, 1, -5}), "latency_ns -5, must be >= 0");
  EXPECT_EQ(problem({static_cast<CadenceKind>(7), 100, 1, 0}), "kind 7, not a CadenceKind");
  EXPECT_EQ(problem({CadenceKind::every_instant, 2'000'000'000, 1, 0}), "rate 2000000000/1 Hz, must be <= 1e9 Hz");
  EXPECT_FALSE(cadence_problem(cadence(CadenceKind::every_instant, 1e9, 0)));  // RateGrid::from_hz's largest rate
  EXPECT_EQ(declared_count({CadenceKind::every_instant, 0, 1, 0}, kH, 5), 0u);
  EXPECT_EQ(declared_count(cadence(CadenceKind::every_instant, 100.0, 0), 0, 5), 0u);  // h = 0 from a bad Clock
  EXPECT_GT(declared_count(cadence(CadenceKind::every_instant, 100.0, 0), INT64_MAX, UINT64_MAX), 0u);  // no overflow
  (void)declared_count(cadence(CadenceKind::newest_per_step, 1e9, 0), INT64_MAX, UINT64_MAX);  // nor UB (sanitizers)
}

// The demo's tracking roster: planner (stage 0, RobotState and poses -> Setpoint), sensing (1), controller (2).
Clock tracking_clock(std::uint64_t k, bool sensing_declares, bool controller_declares) {
  Clock c;
  c.step = k;
  c.step_ns = kH;
  c.state_count = k + 1;
  c.roster = {{"planner", 0, kStateIn | kPoseOut, mask_of(DataTopic::setpoint), {}},
              {"sensing", 1, kStateIn, kPoseOut, {}},
              {"controller", 2, kControllerIn, kCommandOut, {}}};
  if (sensing_declares) c.roster[1].cadence = cadence(CadenceKind::every_instant, 100.0, 0);
  if (controller_declares) c.roster[2].cadence = cadence(CadenceKind::newest_per_step, 100.0, 0);
  c.roster[1].counts[kPose] = k;  // by the end of step k-1
  c.roster[2].counts[kCmd] = k;
  return c;
}

TEST(Lockstep, ADeclaredUpstreamIsCountedWithoutItsAck) {
  const Clock c = tracking_clock(5, true, false);
  const AckTable none;
  EXPECT_EQ(missing_acks(c, none, 2, kControllerIn, kCommandOut), std::vector<std::string>{"planner"});
  EXPECT_EQ(required_counts(c, none, 2, kControllerIn, kCommandOut)[kPose], 6u);  // sensing's poses of steps 0..5
  // its ack, if it came, changes nothing: the declaration counts
  AckTable acks;
  acks["sensing"] = ack("sensing", 5, kPose, 6);
  EXPECT_EQ(required_counts(c, acks, 2, kControllerIn, kCommandOut)[kPose], 6u);
  // the physics needs neither: sensing's poses are the controller's input, and the controller acks
  EXPECT_EQ(missing_acks(c, none), (std::vector<std::string>{"planner", "controller"}));
  EXPECT_FALSE(acks_needed(at_step(c, 5), 1));
  EXPECT_TRUE(acks_needed(at_step(c, 5), 0));  // the controller waits for the planner's
}

TEST(Lockstep, TheDemosSensingAndControllerSendNoAcks) {
  const Clock c = tracking_clock(5, true, true);
  const AckTable none;
  EXPECT_EQ(missing_acks(c, none), std::vector<std::string>{"planner"});  // the planner's Setpoints are not declared
  EXPECT_EQ(step_totals(at_step(c, 5), none)[kCmd], 6u);  // the controller's commands of steps 0..5
  EXPECT_FALSE(acks_needed(at_step(c, 5), 1));
  EXPECT_FALSE(acks_needed(at_step(c, 5), 2));
  EXPECT_TRUE(acks_needed(at_step(c, 5), 0));
  const std::vector<TopicCounts> counts = step_counts(at_step(c, 5), none);
  EXPECT_EQ(counts[1][kPose], 6u);
  EXPECT_EQ(counts[2][kCmd], 6u);
  EXPECT_EQ(counts[0][static_cast<std::size_t>(DataTopic::setpoint)], 0u);  // no ack yet, not declared
}

TEST(Lockstep, ADeclaredParticipantThatNobodyDownstreamAcksForIsWaitedFor) {
  // sensing alone: the physics learns that its step ended only from its StepAck
  Clock c = tracking_clock(5, true, true);
  c.roster.erase(c.roster.begin() + 2);
  EXPECT_EQ(missing_acks(c, AckTable{}), (std::vector<std::string>{"planner", "sensing"}));
  EXPECT_TRUE(acks_needed(at_step(c, 5), 1));
  // with the declared controller back, its commands, which wait for the poses, tell the physics
  EXPECT_EQ(missing_acks(tracking_clock(5, true, true), AckTable{}), std::vector<std::string>{"planner"});
}

TEST(Lockstep, ADeclaredParticipantAcksTheStepsInWhichItPublishesNothing) {
  // a controller with 30 ms of actuation latency publishes its first command at step 3: before that the physics
  // would not wait for it, and it could fall behind by a Clock, so it acks steps 0, 1 and 2
  Clock c = tracking_clock(0, true, true);
  c.roster[2].cadence.latency_ns = 30'000'000;
  for (std::uint64_t k = 0; k < 6; ++k) {
    c.step = k;
    EXPECT_EQ(acks_needed(at_step(c, k), 2), k < 3) << "step " << k;
    EXPECT_EQ(master_needs_ack(at_step(c, k), 2), k < 3) << "step " << k;
    EXPECT_FALSE(acks_needed(at_step(c, k), 1)) << "step " << k;  // the controller waited for its poses
  }
  // a sensor at 50 Hz publishes every other step: it acks the others
  c.roster[2].cadence.latency_ns = 0;
  c.roster[1].cadence = cadence(CadenceKind::every_instant, 50.0, 0);
  EXPECT_FALSE(acks_needed(at_step(c, 4), 1));
  EXPECT_TRUE(acks_needed(at_step(c, 5), 1));
}

TEST(Lockstep, ADeclaredUpstreamThatReadsASharedOutputStillAcks) {
  // the planner reads poses that sensing and a replayer both publish: sensing must wait until the planner has
  // acted, declared or not (rule 2's order)
  Clock c = tracking_clock(5, false, false);
  c.roster[0].cadence = cadence(CadenceKind::every_instant, 100.0, 0);
  c.roster.push_back(RosterEntry{"replayer", 3, 0, kPoseOut, {}});
  const TopicMask shared = shared_outputs(c.roster);
  EXPECT_TRUE(needs_ack(c.roster[0], 1, kStateIn, kPoseOut, shared));
  EXPECT_EQ(missing_acks(c, AckTable{}, 1, kStateIn, kPoseOut), std::vector<std::string>{"planner"});
  // the controller reads the planner's Setpoints only: counted from the declaration
  EXPECT_FALSE(needs_ack(c.roster[0], 2, kControllerIn, kCommandOut, shared));
  EXPECT_TRUE(acks_needed(at_step(c, 5), 0));
}

// Rule 6: a state stamped t_k at every step needs every multiple of h on the state grid.
TEST(Lockstep, TheStateGridHoldsEveryStepOnlyWhenItsInstantsFallOnThem) {
  EXPECT_TRUE(state_grid_holds_steps(RateGrid(100), kH));
  EXPECT_TRUE(state_grid_holds_steps(RateGrid(300), kH));             // 3.33 ms: every third instant is a step
  EXPECT_TRUE(state_grid_holds_steps(RateGrid(100), 500'000'000));    // the demo's 0.5 s training steps
  EXPECT_FALSE(state_grid_holds_steps(RateGrid(50), kH));             // every other step has no state
  EXPECT_FALSE(state_grid_holds_steps(RateGrid(30), kH));             // 33.3 ms
  EXPECT_FALSE(state_grid_holds_steps(RateGrid(133, 4), kH));         // 33.25 Hz
  EXPECT_TRUE(state_grid_holds_steps(RateGrid(400, 3), 30'000'000));  // 133.3 Hz: 7.5 ms, 4 of them in 30 ms
  EXPECT_FALSE(state_grid_holds_steps(RateGrid(100), 0));
  EXPECT_TRUE(state_grid_holds_steps(RateGrid(1'000'000'000), INT64_MAX));  // no overflow
}

// Rule 6: who may take its steps from the data, and from which.
TEST(Lockstep, StepsFromTheDataNeedEveryOtherInputCountedWithoutTheClock) {
  using Kind = StepSource::Kind;
  const auto kind = [](const Clock& c, const std::string& name) { return step_source(c, name).kind; };
  Clock c = tracking_clock(0, true, true);
  c.lockstep = true;
  c.state_at_every_step = true;
  EXPECT_EQ(kind(c, "sensing"), Kind::states);  // reads the states only
  EXPECT_EQ(kind(c, "planner"), Kind::states);  // and poses of the declared sensing (its roster counts)
  EXPECT_EQ(kind(c, "nobody"), Kind::clocks);   // not in the roster
  // the controller reads no state, but waits for the planner's StepAck at every step
  EXPECT_EQ(kind(c, "controller"), Kind::upstream_acks);
  EXPECT_EQ(step_source(c, "controller").upstream, "planner");
  // without the planner it waits for nobody's StepAck (sensing declares): the Clocks
  Clock no_planner = c;
  no_planner.roster.erase(no_planner.roster.begin());
  EXPECT_EQ(kind(no_planner, "controller"), Kind::clocks);
  // the planner reads the poses of an undeclared sensing of a higher stage: those counts come with the Clock
  Clock undeclared = tracking_clock(0, false, true);
  undeclared.state_at_every_step = true;
  EXPECT_EQ(kind(undeclared, "planner"), Kind::clocks);
  EXPECT_EQ(kind(undeclared, "sensing"), Kind::states);
  EXPECT_EQ(kind(undeclared, "controller"), Kind::upstream_acks);  // planner's and sensing's acks: the first
  EXPECT_EQ(step_source(undeclared, "controller").upstream, "planner");
  // an undeclared writer upstream of the reader is counted by its StepAck: a stage-3 reader of the poses
  undeclared.roster.push_back(RosterEntry{"logger", 3, kStateIn | kPoseOut, 0, {}});
  EXPECT_EQ(kind(undeclared, "logger"), Kind::states);
  // a trainer of the controller's own stage publishes ModelUpdates the controller reads: counted by the Clock
  c.roster.push_back(RosterEntry{"trainer", 2, kPoseOut, mask_of(DataTopic::model_update), {}});
  EXPECT_EQ(kind(c, "controller"), Kind::clocks);
  // no state at every step, or real time: the Clocks
  c.state_at_every_step = false;
  EXPECT_EQ(kind(c, "sensing"), Kind::clocks);
  c.state_at_every_step = true;
  c.lockstep = false;
  EXPECT_EQ(kind(c, "sensing"), Kind::clocks);
}

// Rule 6: the Clock a participant makes from Clock(0) and the state count: the declared participants' counts of
// step k-1, the time k h.
TEST(Lockstep, TheClockAtAStateCountsTheDeclaredOutputOfTheStepBefore) {
  Clock first = tracking_clock(0, true, true);
  first.roster[1].counts = {};
  first.roster[2].counts = {};
  first.roster[2].cadence.latency_ns = 20'000'000;  // commands from step 2 on
  const Clock c = cosim::clock_at(first, 7, 8);
  EXPECT_EQ(c.step, 7u);
  EXPECT_EQ(c.sim_time_ns, 7 * kH);
  EXPECT_EQ(c.step_ns, kH);
  EXPECT_EQ(c.state_count, 8u);
  EXPECT_FALSE(c.end_of_run);
  EXPECT_EQ(c.roster[1].counts[kPose], 7u);  // steps 0..6
  EXPECT_EQ(c.roster[2].counts[kCmd], 5u);   // steps 2..6
  EXPECT_EQ(c.roster[0].counts, TopicCounts{});  // undeclared: the first Clock's
  EXPECT_EQ(cosim::clock_at(first, 1, 2).roster[1].counts[kPose], 1u);
  // a Clock from outside with any step length: the time saturates (found by the dds_sample fuzzer)
  EXPECT_EQ(step_time(412316860416u, 27021599600410632), INT64_MAX);
  EXPECT_EQ(step_time(UINT64_MAX, -1), INT64_MIN);
  EXPECT_EQ(step_time(7, kH), 7 * kH);
}

// Rule 6: the demo's planner steps on the states and only the downstream controller reads its Setpoints (through
// its StepAcks): the physics needs nothing of it, and counts it 0 whether its StepAck came or not.
TEST(Lockstep, AParticipantSteppingOnTheDataReadOnlyDownstreamIsNotWaitedFor) {
  Clock c = tracking_clock(5, true, true);
  c.lockstep = true;
  c.state_at_every_step = true;
  constexpr auto kSetpoint = static_cast<std::size_t>(DataTopic::setpoint);
  EXPECT_TRUE(missing_acks(c, AckTable{}).empty());
  EXPECT_FALSE(master_needs_ack(c, 0));
  EXPECT_TRUE(acks_needed(c, 0));  // the controller's
  AckTable acks;
  acks["planner"] = ack("planner", 5, kSetpoint, 6);
  EXPECT_EQ(step_counts(c, acks)[0], TopicCounts{});
  EXPECT_EQ(step_counts(c, AckTable{})[0], TopicCounts{});
  // every participant covered at every step from 0: the physics needs no StepAck again
  EXPECT_TRUE(master_needs_no_more_acks(at_step(c, 0)));
  // a controller with 30 ms of latency acks steps 0..2
  Clock late = c;
  late.roster[2].cadence.latency_ns = 30'000'000;
  for (std::uint64_t k = 0; k < 5; ++k) EXPECT_EQ(master_needs_no_more_acks(at_step(late, k)), k >= 3) << "step " << k;
  // a 50 Hz sensor acks every other step, forever
  Clock slow = c;
  slow.roster[1].cadence = cadence(CadenceKind::every_instant, 50.0, 0);
  EXPECT_FALSE(master_needs_no_more_acks(at_step(slow, 100)));
  // the planner stepping on the Clocks, a reader of its Setpoints that is not downstream, one of its
  // TendonCommands, or nobody reading its Setpoints: the physics waits for its StepAck
  Clock clocked = c;
  clocked.state_at_every_step = false;
  EXPECT_TRUE(master_needs_ack(clocked, 0));
  Clock beside = c;
  beside.roster.push_back(RosterEntry{"logger", 0, mask_of(DataTopic::setpoint), 0, {}});
  EXPECT_TRUE(master_needs_ack(beside, 0));
  Clock commanding = c;
  commanding.roster[0].outputs |= kCommandOut;
  EXPECT_TRUE(master_needs_ack(commanding, 0));
  Clock unread = c;
  unread.roster[2].inputs = kPoseOut;
  EXPECT_TRUE(master_needs_ack(unread, 0));
  EXPECT_FALSE(master_needs_no_more_acks(at_step(unread, 0)));
}

// Rule 7: the demo's planner, Setpoint's only writer, its Setpoints read by the controller that waits for its
// StepAck, the physics needing nothing of it (rule 6), lets its last Setpoint of a step stand for its StepAck.
TEST(Lockstep, ThePlannersLastSetpointCanStandForItsStepAck) {
  Clock c = tracking_clock(0, true, true);
  c.lockstep = true;
  c.state_at_every_step = true;
  EXPECT_TRUE(ack_in_setpoints(c, "planner"));
  EXPECT_FALSE(ack_in_setpoints(c, "sensing"));  // not a Setpoint writer
  EXPECT_FALSE(ack_in_setpoints(c, "nobody"));
  Clock clocked = c;  // the physics needs its StepAck
  clocked.state_at_every_step = false;
  EXPECT_FALSE(ack_in_setpoints(clocked, "planner"));
  Clock two = c;  // a second Setpoint writer
  two.roster.push_back(RosterEntry{"replayer", 3, 0, mask_of(DataTopic::setpoint), {}});
  EXPECT_FALSE(ack_in_setpoints(two, "planner"));
  Clock more = c;  // another output beside Setpoint
  more.roster[0].outputs |= mask_of(DataTopic::model_update);
  EXPECT_FALSE(ack_in_setpoints(more, "planner"));
  // a participant that waits for its StepAck without reading Setpoints: a declared replayer of poses beside
  // sensing, which the planner reads (a shared output: rule 2's order)
  Clock order = c;
  order.roster.push_back(RosterEntry{"replayer", 3, 0, kPoseOut, {}});
  order.roster.back().cadence = cadence(CadenceKind::every_instant, 100.0, 0);
  EXPECT_EQ(step_source(order, "planner").kind, StepSource::Kind::states);
  EXPECT_FALSE(master_needs_ack(order, 0));
  EXPECT_FALSE(ack_in_setpoints(order, "planner"));
}

TEST(Lockstep, DescribesTheRoster) {
  EXPECT_EQ(describe_roster(clock_at(0).roster), "sensing (stage 1), controller (stage 2), trainer (stage 2)");
  EXPECT_EQ(describe_roster({}), "nobody");
}

}  // namespace
}  // namespace softloop::cosim
