// The counting rules of the lockstep protocol (cosim/lockstep.hpp, rule 2 and 3).
#include "cosim/lockstep.hpp"

#include <gtest/gtest.h>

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
  EXPECT_EQ(acked_counts(c.roster, acks, 5)[kCmd], 5u);
}

TEST(Lockstep, DescribesTheRoster) {
  EXPECT_EQ(describe_roster(clock_at(0).roster), "sensing (stage 1), controller (stage 2), trainer (stage 2)");
  EXPECT_EQ(describe_roster({}), "nobody");
}

}  // namespace
}  // namespace softloop::cosim
