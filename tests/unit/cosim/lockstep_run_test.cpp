// Whole lockstep runs over the in-memory bus: a clock master on an analytic plant, a sensor at stage 1 and a
// feedback controller at stage 2, each on its own thread, as the services run them over DDS.
#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

#include <cmath>

#include <gtest/gtest.h>

#include "cosim/clock_master.hpp"
#include "cosim/in_memory_bus.hpp"
#include "cosim/lockstep.hpp"
#include "cosim/participant.hpp"
#include "lag_plant.hpp"

namespace softloop::cosim {
namespace {

using namespace std::chrono_literals;

struct Recorded {
  std::vector<PoseMeasurement> poses;  // as the controller received them
  std::vector<SimTime> step_times;     // t_k of every controller step
  std::vector<std::size_t> poses_per_step;
};

struct Outcomes {
  RunResult master, sensor, controller;
  int sensor_acks = 0, controller_acks = 0;  // StepAcks each published
  int sensor_clocks = 0;                     // Clocks delivered to the sensor
  int physics_acks = 0;                      // StepAcks delivered to the physics
  bool physics_dropped_acks = false;         // the physics deleted its StepAck reader
  MasterCounters counters;
  Recorded recorded;
  std::vector<RobotState> states;
  std::vector<Clock> clocks;  // every Clock the physics published
};

struct Scenario {
  std::optional<std::uint64_t> shuffle;
  SimTime h = 10'000'000;
  SimTime duration = 500'000'000;
  double state_rate = 100.0;
  std::vector<std::string> expected{"sensor", "controller"};
  std::chrono::milliseconds timeout{5000};              // the master's
  std::optional<std::chrono::milliseconds> participant_timeout;  // default: the master's
  std::optional<std::chrono::milliseconds> sensor_timeout;       // default: participant_timeout
  std::optional<double> real_time_factor;
  int controller_stops_at = -1;            // step at which the controller's stop_requested turns true
  std::function<std::vector<double>(const PoseMeasurement&, SimTime)> law = [](const PoseMeasurement& p, SimTime) {
    // u = 1 + 0.5 (1 - x): feedback, so that any timing error changes the trajectory
    return std::vector<double>{1.0 + 0.5 * (1.0 - p.position[0]), 0.5, 2.0 - p.position[1]};
  };
  int plant_fails_at = -1;
  int plant_stalls_at = -1;  // this advance of the plant takes 1 s
  // rule 5: the sensor and the controller declare their output cadence (one sample per 10 ms step, the
  // controller's `controller_latency` after its instant; it then publishes from that step on)
  bool declare = false;
  SimTime controller_latency = 0;
  double controller_declared_hz = 100.0;
  std::chrono::milliseconds controller_first_step_delay{0};  // the controller's first step takes this long
  int stray_command_at = -1;  // at this step a writer outside the roster publishes a TendonCommand
  bool sensor_sees_state_at_every_step = true;  // false: its Clocks say otherwise, so it keeps reading them (rule 6)
};

// A transport that hands everything to another; the test transports below change what they need.
class Forwarding : public Transport {
 public:
  explicit Forwarding(std::unique_ptr<Transport> inner) : inner_(std::move(inner)) {}
  void advertise(Topic topic) override { inner_->advertise(topic); }
  void subscribe(Topic topic, Handler handler) override { inner_->subscribe(topic, std::move(handler)); }
  void unsubscribe(Topic topic) override { inner_->unsubscribe(topic); }
  void publish(const Message& message) override { inner_->publish(message); }
  bool flush(std::chrono::milliseconds timeout) override { return inner_->flush(timeout); }
  void close() override { inner_->close(); }

 private:
  std::unique_ptr<Transport> inner_;
};

// Counts the StepAcks a participant publishes.
class AckPublications final : public Forwarding {
 public:
  AckPublications(std::unique_ptr<Transport> inner, int& count) : Forwarding(std::move(inner)), count_(count) {}
  void publish(const Message& message) override {
    if (topic_of(message) == Topic::step_ack) ++count_;
    Forwarding::publish(message);
  }

 private:
  int& count_;
};

// Counts the Clocks delivered to a participant; with `hide_states` they say that no state comes at every step.
class ClockDeliveries final : public Forwarding {
 public:
  ClockDeliveries(std::unique_ptr<Transport> inner, int& count, bool hide_states)
      : Forwarding(std::move(inner)), count_(count), hide_states_(hide_states) {}
  void subscribe(Topic topic, Handler handler) override {
    if (topic != Topic::clock) return Forwarding::subscribe(topic, std::move(handler));
    Forwarding::subscribe(topic, [this, handler = std::move(handler)](Message&& m) {
      ++count_;
      if (hide_states_) std::get<Clock>(m).state_at_every_step = false;
      handler(std::move(m));
    });
  }

 private:
  int& count_;
  bool hide_states_;
};

// What a participant's transport saw of the StepAcks: those delivered after its first Clock, and unsubscribe().
struct AckCounts {
  std::atomic<int> clocks{0}, acks{0}, acks_after_step_0{0};
  std::atomic<bool> unsubscribed{false};
};

// Counts into `counts` (which outlives the participant that owns this transport).
class CountingAcks final : public Forwarding {
 public:
  CountingAcks(std::unique_ptr<Transport> inner, AckCounts& counts) : Forwarding(std::move(inner)), counts_(counts) {}
  void subscribe(Topic topic, Handler handler) override {
    if (topic != Topic::step_ack && topic != Topic::clock) return Forwarding::subscribe(topic, std::move(handler));
    Forwarding::subscribe(topic, [this, topic, handler = std::move(handler)](Message&& m) {
      if (topic == Topic::clock) counts_.clocks += 1;
      if (topic == Topic::step_ack) counts_.acks += 1;
      if (topic == Topic::step_ack && std::get<StepAck>(m).step > 0) counts_.acks_after_step_0 += 1;
      handler(std::move(m));
    });
  }
  void unsubscribe(Topic topic) override {
    if (topic == Topic::step_ack) counts_.unsubscribed = true;
    Forwarding::unsubscribe(topic);
  }

 private:
  AckCounts& counts_;
};

// The in-memory bus's delivery: in publication order, and shuffled with two seeds.
const std::optional<std::uint64_t> kArrivalOrders[] = {std::nullopt, 1, 2};

ParticipantOptions sensor_options(std::chrono::milliseconds timeout) {
  ParticipantOptions o;
  o.name = "sensor";
  o.stage = 1;
  o.inputs = {DataTopic::robot_state};
  o.outputs = {DataTopic::pose_measurement};
  o.timeout = timeout;
  return o;
}

Outcomes run_scenario(const Scenario& s) {
  InMemoryBus bus(s.shuffle);
  const auto p_timeout = s.participant_timeout.value_or(s.timeout);
  Outcomes out;
  MasterOptions mo;
  mo.participants = s.expected;
  mo.step_ns = s.h;
  mo.duration_ns = s.duration;
  mo.state_rate_hz = s.state_rate;
  mo.timeout = s.timeout;
  mo.real_time_factor = s.real_time_factor;
  mo.on_state = [&](const RobotState& st) { out.states.push_back(st); };
  testing::LagPlant plant;
  plant.fail_at_advance = s.plant_fails_at;
  plant.stall_at_advance = s.plant_stalls_at;
  plant.stall = 1000ms;

  const RateGrid every_step(100);
  std::unique_ptr<Transport> stray = bus.connect("stray");  // a softloop-cmd not among the participants
  stray->advertise(Topic::tendon_command);
  std::mutex clocks_mutex;
  stray->subscribe(Topic::clock, [&](Message&& m) {
    std::lock_guard lock(clocks_mutex);
    out.clocks.push_back(std::get<Clock>(m));
  });
  std::thread sensor([&] {
    ParticipantOptions o = sensor_options(s.sensor_timeout.value_or(p_timeout));
    if (s.declare) o.cadence = output_cadence(CadenceKind::every_instant, every_step, 0);
    LockstepParticipant p(std::make_unique<AckPublications>(
                              std::make_unique<ClockDeliveries>(bus.connect("sensor"), out.sensor_clocks,
                                                                !s.sensor_sees_state_at_every_step),
                              out.sensor_acks),
                          o);
    std::uint64_t seq = 0;
    out.sensor = p.run(
        [&](const StepInputs& in, StepOutputs& o) {
          for (const RobotState& st : in.robot_states) {
            PoseMeasurement m;
            m.seq = seq++;
            m.sample_time_ns = st.sim_time_ns;
            m.delivery_time_ns = st.sim_time_ns;
            m.position = st.tip_position;
            o.publish(m);
          }
        },
        nullptr);
  });
  std::thread controller([&] {
    ParticipantOptions o;
    o.name = "controller";
    o.stage = 2;
    o.inputs = {DataTopic::pose_measurement};
    o.outputs = {DataTopic::tendon_command};
    o.timeout = p_timeout;
    if (s.declare) {
      o.cadence = output_cadence(CadenceKind::newest_per_step, RateGrid::from_hz(s.controller_declared_hz, "rate"),
                                 s.controller_latency);
    }
    LockstepParticipant p(std::make_unique<AckPublications>(bus.connect("controller"), out.controller_acks), o);
    std::uint64_t k_seen = 0;
    out.controller = p.run(
        [&](const StepInputs& in, StepOutputs& outputs) {
          k_seen = in.step;
          out.recorded.step_times.push_back(in.t);
          out.recorded.poses_per_step.push_back(in.poses.size());
          for (const auto& pose : in.poses) out.recorded.poses.push_back(pose);
          if (in.step == 0) std::this_thread::sleep_for(s.controller_first_step_delay);
          if (static_cast<int>(in.step) == s.stray_command_at) {
            TendonCommand c;
            c.robot_id = "arm0";
            c.source = "stray";
            c.sim_time_ns = in.t;
            c.tension = {1.0, 1.0, 1.0};
            stray->publish(Message(std::move(c)));
          }
          if (in.poses.empty() || in.t < s.controller_latency) return;
          TendonCommand c;
          c.tension = s.law(in.poses.back(), in.t);
          outputs.publish(std::move(c));
        },
        [&] { return s.controller_stops_at >= 0 && k_seen >= static_cast<std::uint64_t>(s.controller_stops_at); });
  });
  AckCounts physics_acks;
  {
    ClockMaster master(std::make_unique<CountingAcks>(bus.connect("physics"), physics_acks), mo);
    out.master = master.run(plant, nullptr);
    out.counters = master.counters();
  }
  sensor.join();
  controller.join();
  out.physics_acks = physics_acks.acks;
  out.physics_dropped_acks = physics_acks.unsubscribed;
  return out;
}

TEST(LockstepRun, ChainPhysicsSensorControllerClosesWithinOneStep) {
  const Outcomes o = run_scenario({});
  ASSERT_EQ(o.master.outcome, RunOutcome::finished) << o.master.message;
  ASSERT_EQ(o.sensor.outcome, RunOutcome::finished) << o.sensor.message;
  ASSERT_EQ(o.controller.outcome, RunOutcome::finished) << o.controller.message;
  EXPECT_EQ(o.counters.steps, 50u);
  EXPECT_EQ(o.states.size(), 50u);  // 100 Hz over [0, 0.5 s)
  ASSERT_EQ(o.recorded.step_times.size(), 50u);
  for (std::size_t k = 0; k < 50; ++k) {
    EXPECT_EQ(o.recorded.step_times[k], static_cast<SimTime>(k) * 10'000'000);
    ASSERT_EQ(o.recorded.poses_per_step[k], 1u) << "step " << k;
    EXPECT_EQ(o.recorded.poses[k].sample_time_ns, o.recorded.step_times[k]);  // the pose of t_k, at step k
  }
  EXPECT_EQ(o.counters.commands_received, 50u);
  EXPECT_EQ(o.counters.commands_rejected, 0u);
}

TEST(LockstepRun, CommandOfStepKActsOverStepK) {
  // the state at t_{k+1} is the exact lag response to the command computed from the pose at t_k
  const Outcomes o = run_scenario({});
  ASSERT_EQ(o.master.outcome, RunOutcome::finished) << o.master.message;
  double x = 0.0;
  for (std::size_t k = 0; k + 1 < o.states.size(); ++k) {
    EXPECT_EQ(o.states[k].tip_position[0], x) << "k = " << k;
    const double u = 1.0 + 0.5 * (1.0 - x);
    x = u + (x - u) * std::exp(-0.01 / testing::LagPlant::tau);
    EXPECT_EQ(o.states[k + 1].tension[0], u);
  }
}

TEST(LockstepRun, OutcomeDoesNotDependOnArrivalOrder) {
  Scenario s;
  s.duration = 200'000'000;
  const Outcomes a = run_scenario(s);
  s.shuffle = 1;
  const Outcomes b = run_scenario(s);
  s.shuffle = 2;
  const Outcomes c = run_scenario(s);
  for (const Outcomes* o : {&a, &b, &c}) ASSERT_EQ(o->master.outcome, RunOutcome::finished) << o->master.message;
  ASSERT_EQ(a.states.size(), b.states.size());
  ASSERT_EQ(a.states.size(), c.states.size());
  for (std::size_t i = 0; i < a.states.size(); ++i) {
    EXPECT_EQ(a.states[i].tip_position, b.states[i].tip_position);
    EXPECT_EQ(a.states[i].tip_position, c.states[i].tip_position);
  }
  EXPECT_EQ(a.recorded.poses_per_step, b.recorded.poses_per_step);
  EXPECT_EQ(a.recorded.poses_per_step, c.recorded.poses_per_step);
}

// Rule 5: with the sensor and the controller declaring one sample per step, neither publishes a StepAck, and the
// run is the one with their acks, whatever the arrival order.
TEST(LockstepRun, DeclaredCadencesGiveTheSameRunWithoutStepAcks) {
  Scenario s;
  s.duration = 200'000'000;
  const Outcomes acked = run_scenario(s);
  ASSERT_EQ(acked.master.outcome, RunOutcome::finished) << acked.master.message;
  EXPECT_EQ(acked.sensor_acks, 20);
  EXPECT_EQ(acked.controller_acks, 20);
  s.declare = true;
  for (const std::optional<std::uint64_t> shuffle : kArrivalOrders) {
    s.shuffle = shuffle;
    const Outcomes o = run_scenario(s);
    ASSERT_EQ(o.master.outcome, RunOutcome::finished) << o.master.message;
    ASSERT_EQ(o.controller.outcome, RunOutcome::finished) << o.controller.message;
    EXPECT_EQ(o.sensor_acks, 0);
    EXPECT_EQ(o.controller_acks, 0);
    ASSERT_EQ(o.states.size(), acked.states.size());
    for (std::size_t i = 0; i < o.states.size(); ++i) EXPECT_EQ(o.states[i].tip_position, acked.states[i].tip_position);
    EXPECT_EQ(o.recorded.poses_per_step, acked.recorded.poses_per_step);
  }
}

// A declared controller with 30 ms of actuation latency publishes nothing in steps 0-2: there it acks, so that
// the physics waits for it and it sees every Clock, however slow its first step (without those acks the physics
// ran ahead and the controller failed with "Clock jumped"); from step 3 on it sends none.
TEST(LockstepRun, ADeclaredParticipantAcksTheStepsItPublishesNothingIn) {
  Scenario s;
  s.duration = 200'000'000;
  s.declare = true;
  s.controller_latency = 30'000'000;
  s.controller_first_step_delay = 50ms;
  const Outcomes o = run_scenario(s);
  ASSERT_EQ(o.master.outcome, RunOutcome::finished) << o.master.message;
  ASSERT_EQ(o.controller.outcome, RunOutcome::finished) << o.controller.message;
  EXPECT_EQ(o.controller_acks, 3);
  EXPECT_EQ(o.sensor_acks, 0);
  EXPECT_EQ(o.counters.commands_received, 17u);
}

// Rules 5, 6: once every participant is covered at every later step, the physics deletes its StepAck reader: at
// step 0 with the declared sensor and controller; after the controller's three acks with 30 ms of latency. Not
// when the sensor is undeclared (it acks every step).
TEST(LockstepRun, ThePhysicsStopsReadingStepAcksWhenNoneIsNeededAgain) {
  Scenario s;
  s.duration = 200'000'000;
  s.declare = true;
  const Outcomes now = run_scenario(s);
  ASSERT_EQ(now.master.outcome, RunOutcome::finished) << now.master.message;
  EXPECT_TRUE(now.physics_dropped_acks);
  EXPECT_EQ(now.physics_acks, 0);
  s.controller_latency = 30'000'000;
  const Outcomes late = run_scenario(s);
  ASSERT_EQ(late.master.outcome, RunOutcome::finished) << late.master.message;
  EXPECT_TRUE(late.physics_dropped_acks);
  EXPECT_EQ(late.controller_acks, 3);
  EXPECT_EQ(late.physics_acks, 3);
  EXPECT_EQ(late.counters.commands_received, 17u);
  s.declare = false;
  s.controller_latency = 0;
  const Outcomes acked = run_scenario(s);
  ASSERT_EQ(acked.master.outcome, RunOutcome::finished) << acked.master.message;
  EXPECT_FALSE(acked.physics_dropped_acks);
  EXPECT_GE(acked.physics_acks, 40);  // the sensor's and the controller's, every step
}

// A TendonCommand from a writer outside the roster is applied (with a warning) but not counted: it must not make
// the count the physics waits for complete before the declared controller's command, or the physics would run a
// step ahead and the controller miss a Clock.
TEST(LockstepRun, ACommandFromOutsideTheRosterDoesNotCountForADeclaredController) {
  Scenario s;
  s.duration = 200'000'000;
  s.declare = true;
  s.stray_command_at = 3;
  s.controller_first_step_delay = 0ms;
  const Outcomes o = run_scenario(s);
  ASSERT_EQ(o.master.outcome, RunOutcome::finished) << o.master.message;
  ASSERT_EQ(o.controller.outcome, RunOutcome::finished) << o.controller.message;
  EXPECT_EQ(o.counters.commands_received, 21u);  // the controller's 20 and the stray one
  EXPECT_EQ(o.counters.steps, 20u);
}

// A participant that publishes other than it declared fails the run, naming the step, the topic and both counts.
TEST(LockstepRun, ADeclaredCadenceThatIsNotKeptFailsTheRun) {
  Scenario s;
  s.declare = true;
  s.controller_declared_hz = 50.0;  // a command every other step declared, one every step published
  s.timeout = 2000ms;
  const Outcomes o = run_scenario(s);
  EXPECT_EQ(o.controller.outcome, RunOutcome::failed);
  EXPECT_EQ(o.controller.message, "step 1: published 2 TendonCommand samples in all, but its declared output "
                                  "cadence makes 1");
  EXPECT_EQ(o.master.outcome, RunOutcome::failed);
}

// Rule 6: the sensor reads the states only, and a state comes at every step: it reads Clock(0) and takes every
// later step from the state stamped t_k; the run is the one in which it reads every Clock, whatever the arrival
// order, and it finishes with the physics.
TEST(LockstepRun, AParticipantTakesItsStepsFromTheStates) {
  Scenario s;
  s.duration = 200'000'000;
  s.sensor_sees_state_at_every_step = false;
  const Outcomes clocked = run_scenario(s);
  ASSERT_EQ(clocked.master.outcome, RunOutcome::finished) << clocked.master.message;
  EXPECT_EQ(clocked.sensor_clocks, 21);  // steps 0..19 and the end of the run
  s.sensor_sees_state_at_every_step = true;
  for (const bool declare : {false, true}) {
    s.declare = declare;
    for (const std::optional<std::uint64_t> shuffle : kArrivalOrders) {
      s.shuffle = shuffle;
      const Outcomes o = run_scenario(s);
      ASSERT_EQ(o.master.outcome, RunOutcome::finished) << o.master.message;
      ASSERT_EQ(o.sensor.outcome, RunOutcome::finished) << o.sensor.message;
      ASSERT_EQ(o.controller.outcome, RunOutcome::finished) << o.controller.message;
      EXPECT_EQ(o.sensor.steps, 20u);
      EXPECT_LE(o.sensor_clocks, 2);  // Clock(0), and Clock(1) if it was on its way before the reader went
      ASSERT_EQ(o.states.size(), clocked.states.size());
      for (std::size_t i = 0; i < o.states.size(); ++i) {
        EXPECT_EQ(o.states[i].tip_position, clocked.states[i].tip_position) << "state " << i;
      }
      EXPECT_EQ(o.recorded.poses_per_step, clocked.recorded.poses_per_step);
    }
  }
  // at 50 Hz there is no state at every other step: the sensor reads every Clock
  s.state_rate = 50.0;
  s.declare = false;
  s.shuffle.reset();
  const Outcomes half = run_scenario(s);
  ASSERT_EQ(half.master.outcome, RunOutcome::finished) << half.master.message;
  EXPECT_EQ(half.sensor_clocks, 21);
}

// Rule 6: the Clock a participant makes from Clock(0) and the state stamped t_k is the physics' Clock(k) in all
// it reads: the step, its time, the state count (that state's seq + 1) and the declared participants' counts.
TEST(LockstepRun, TheClockAtAStateIsThePhysicsClock) {
  Scenario s;
  s.duration = 200'000'000;
  s.declare = true;
  s.controller_latency = 20'000'000;  // its first command at step 2
  for (const double state_rate : {100.0, 300.0}) {  // 300 Hz: three or four states per step (undeclared sensor)
    s.state_rate = state_rate;
    s.declare = state_rate == 100.0;
    const Outcomes o = run_scenario(s);
    ASSERT_EQ(o.master.outcome, RunOutcome::finished) << o.master.message;
    ASSERT_EQ(o.clocks.size(), 21u);
    ASSERT_TRUE(o.clocks[0].state_at_every_step);
    for (std::size_t k = 1; k < 20; ++k) {
      const Clock& real = o.clocks[k];
      const auto state = std::ranges::find(o.states, real.sim_time_ns, &RobotState::sim_time_ns);
      ASSERT_NE(state, o.states.end()) << "step " << k;
      const Clock made = clock_at(o.clocks[0], k, state->seq + 1);
      EXPECT_EQ(made.step, real.step);
      EXPECT_EQ(made.sim_time_ns, real.sim_time_ns);
      EXPECT_EQ(made.state_count, real.state_count) << "step " << k;
      ASSERT_EQ(made.roster.size(), real.roster.size());
      for (std::size_t i = 0; i < made.roster.size() && s.declare; ++i) {
        EXPECT_EQ(made.roster[i].name, real.roster[i].name);
        EXPECT_EQ(made.roster[i].counts, real.roster[i].counts) << real.roster[i].name << ", step " << k;
      }
    }
    EXPECT_TRUE(o.clocks[20].end_of_run);
  }
}

// Rule 6: a participant stepping on the states names the step and the state it waited for when the physics hangs.
TEST(LockstepRun, AParticipantSteppingOnTheStatesTimesOutNamingTheStateItWaitsFor) {
  Scenario s;
  s.plant_stalls_at = 3;  // integrating step 3: the state of t = 0.04 s does not come
  s.sensor_timeout = 300ms;  // the controller, waiting for the sensor's StepAck, gives up later
  s.participant_timeout = 2000ms;
  const Outcomes o = run_scenario(s);
  EXPECT_EQ(o.sensor.outcome, RunOutcome::failed);
  EXPECT_EQ(o.sensor.message, "step 4 (t = 0.040000 s): no RobotState from the physics within 0.300 s") << o.sensor.message;
  EXPECT_EQ(o.master.outcome, RunOutcome::failed);
}

TEST(LockstepRun, StateRateThatDoesNotDivideTheMacroStep) {
  Scenario s;
  s.h = 10'000'000;
  s.state_rate = 300.0;  // 3.33 ms: three or four states per 10 ms step
  s.duration = 1'000'000'000;
  const Outcomes o = run_scenario(s);
  ASSERT_EQ(o.master.outcome, RunOutcome::finished) << o.master.message;
  ASSERT_EQ(o.states.size(), 300u);
  const RateGrid g(300);
  for (std::size_t n = 0; n < o.states.size(); ++n) EXPECT_EQ(o.states[n].sim_time_ns, g.time_of(static_cast<std::int64_t>(n)));
  // every state up to the last step acted on (t = 0.99 s) reached the controller; the two in (0.99 s, 1 s)
  // belong to the end-of-run Clock, on which nobody acts
  EXPECT_EQ(o.recorded.poses.size(), 298u);
  for (std::size_t k = 0; k < o.recorded.step_times.size(); ++k) {
    // the controller at t_k holds every state up to t_k
    const std::size_t expected = static_cast<std::size_t>(g.count_before(o.recorded.step_times[k] + 1) -
                                                          (k == 0 ? 0 : g.count_before(o.recorded.step_times[k - 1] + 1)));
    EXPECT_EQ(o.recorded.poses_per_step[k], expected) << "k = " << k;
  }
}

TEST(LockstepRun, MissingParticipantFailsNamingIt) {
  Scenario s;
  s.expected = {"sensor", "controller", "ghost"};
  s.timeout = 400ms;
  s.participant_timeout = 3000ms;  // the physics notices first and tells the others
  const auto t0 = std::chrono::steady_clock::now();
  const Outcomes o = run_scenario(s);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);
  EXPECT_EQ(o.master.outcome, RunOutcome::failed);
  EXPECT_NE(o.master.message.find("no Status from ghost"), std::string::npos) << o.master.message;
  EXPECT_EQ(o.sensor.outcome, RunOutcome::failed);
  EXPECT_NE(o.sensor.message.find("physics failed"), std::string::npos) << o.sensor.message;
}

TEST(LockstepRun, ParticipantThatStopsEndsTheRunForEveryone) {
  Scenario s;
  s.controller_stops_at = 10;
  s.timeout = 2000ms;
  const auto t0 = std::chrono::steady_clock::now();
  const Outcomes o = run_scenario(s);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1500ms);  // by Status, well before the timeout
  EXPECT_EQ(o.controller.outcome, RunOutcome::stopped);
  EXPECT_EQ(o.master.outcome, RunOutcome::failed);
  EXPECT_NE(o.master.message.find("controller stopped"), std::string::npos) << o.master.message;
  EXPECT_EQ(o.sensor.outcome, RunOutcome::failed);
  EXPECT_NE(o.sensor.message.find("stopped"), std::string::npos) << o.sensor.message;
}

TEST(LockstepRun, ParticipantThatVanishesTimesOut) {
  // "controller" announces itself, then disappears without a word (a killed process)
  InMemoryBus bus;
  auto ghost = bus.connect("controller");
  ghost->advertise(Topic::status);
  Status st;
  st.robot_id = "arm0";
  st.participant = "controller";
  st.stage = 2;
  ghost->publish(Message(st));
  MasterOptions mo;
  mo.participants = {"sensor", "controller"};
  mo.duration_ns = 1'000'000'000;
  mo.timeout = 300ms;
  testing::LagPlant plant;
  RunResult sensor_result;
  std::thread sensor([&] {
    LockstepParticipant p(bus.connect("sensor"), sensor_options(3000ms));
    sensor_result = p.run([](const StepInputs&, StepOutputs&) {}, nullptr);
  });
  RunResult master_result;
  {
    ClockMaster master(bus.connect("physics"), mo);
    master_result = master.run(plant, nullptr);
  }
  sensor.join();
  EXPECT_EQ(master_result.outcome, RunOutcome::failed);
  EXPECT_NE(master_result.message.find("step 0 (t = 0.000000 s): no StepAck from controller within 0.3"),
            std::string::npos)
      << master_result.message;
  EXPECT_EQ(sensor_result.outcome, RunOutcome::failed);
  EXPECT_NE(sensor_result.message.find("physics failed"), std::string::npos) << sensor_result.message;
}

TEST(LockstepRun, ParticipantAloneTimesOutWaitingForThePhysics) {
  InMemoryBus bus;
  LockstepParticipant p(bus.connect("sensor"), sensor_options(200ms));
  const RunResult r = p.run([](const StepInputs&, StepOutputs&) {}, nullptr);
  EXPECT_EQ(r.outcome, RunOutcome::failed);
  EXPECT_NE(r.message.find("no Clock from the physics within 0.2"), std::string::npos) << r.message;
}

TEST(LockstepRun, ParticipantNotInTheRosterFails) {
  Scenario s;
  s.expected = {"controller"};  // the sensor is not expected
  s.timeout = 500ms;
  const Outcomes o = run_scenario(s);
  EXPECT_EQ(o.sensor.outcome, RunOutcome::failed);
  EXPECT_NE(o.sensor.message.find("not in the roster of the physics (controller (stage 2))"), std::string::npos)
      << o.sensor.message;
}

TEST(LockstepRun, BadCommandsAreCountedAndNeverReachThePlant) {
  Scenario s;
  s.duration = 100'000'000;
  s.law = [](const PoseMeasurement&, SimTime t) -> std::vector<double> {
    const int k = static_cast<int>(t / 10'000'000);
    if (k == 0) return {1.0, 1.0, 1.0};
    if (k == 3) return {std::nan(""), 1.0, 1.0};
    if (k == 4) return {1.0, 1.0};
    if (k == 5) return {5.0, 1.0, -1.0};  // clamped to {3, 1, 0}
    return {1.0, 1.0, 1.0};
  };
  const Outcomes o = run_scenario(s);
  ASSERT_EQ(o.master.outcome, RunOutcome::finished) << o.master.message;
  EXPECT_EQ(o.counters.commands_rejected, 2u);
  EXPECT_EQ(o.counters.commands_clamped, 1u);
  // the state at t_{k+1} reports the tensions applied over step k
  EXPECT_EQ(o.states[4].tension, (std::vector<double>{1.0, 1.0, 1.0}));  // NaN at k = 3 rejected: held
  EXPECT_EQ(o.states[5].tension, (std::vector<double>{1.0, 1.0, 1.0}));  // wrong length at k = 4 rejected
  EXPECT_EQ(o.states[6].tension, (std::vector<double>{3.0, 1.0, 0.0}));  // clamped at k = 5
  for (const auto& st : o.states) {
    for (const double x : st.tip_position) EXPECT_TRUE(std::isfinite(x));
  }
}

TEST(LockstepRun, SolverFailureIsReportedNotACrash) {
  Scenario s;
  s.plant_fails_at = 7;
  s.timeout = 1000ms;
  const Outcomes o = run_scenario(s);
  EXPECT_EQ(o.master.outcome, RunOutcome::failed);
  EXPECT_NE(o.master.message.find("solver failure at t = 0.08"), std::string::npos) << o.master.message;
  EXPECT_EQ(o.counters.solver_failures, 1u);
  ASSERT_FALSE(o.states.empty());
  EXPECT_EQ(o.states.back().solver_status, SolverStatus::solver_failure);
  EXPECT_EQ(o.states.back().solver_message, "test failure");
  EXPECT_EQ(o.controller.outcome, RunOutcome::failed);
  EXPECT_NE(o.controller.message.find("physics failed: solver failure"), std::string::npos) << o.controller.message;
}

TEST(LockstepRun, RealTimeModePacesAndNeedsNoAcks) {
  Scenario s;
  s.real_time_factor = 5.0;
  s.duration = 500'000'000;  // 0.5 s of simulation in 0.1 s of wall time
  const auto t0 = std::chrono::steady_clock::now();
  const Outcomes o = run_scenario(s);
  const auto wall = std::chrono::steady_clock::now() - t0;
  ASSERT_EQ(o.master.outcome, RunOutcome::finished) << o.master.message;
  EXPECT_EQ(o.controller.outcome, RunOutcome::finished) << o.controller.message;
  EXPECT_GE(wall, 100ms);
  EXPECT_LT(wall, 1500ms);
  EXPECT_EQ(o.states.size(), 50u);
  EXPECT_GT(o.recorded.poses.size(), 25u);  // most poses reach the controller in time (no guarantee in real time)
}

TEST(LockstepRun, InRealTimeTheControllerAnswersThePoseOfItsOwnInstant) {
  // real time at 1x, 10 ms steps: the controller waits (at most 5 ms) for the sensor's pose stamped t_k, so it
  // acts on it, not on the one of t_(k-1), which is all it has when it acts at once on the Clock
  Scenario s;
  s.real_time_factor = 1.0;
  s.duration = 300'000'000;
  const Outcomes o = run_scenario(s);
  ASSERT_EQ(o.master.outcome, RunOutcome::finished) << o.master.message;
  ASSERT_EQ(o.controller.outcome, RunOutcome::finished) << o.controller.message;
  const std::size_t n = o.recorded.step_times.size();
  std::size_t own = 0, taken = 0;  // steps whose newest pose is of their own instant; poses taken so far
  for (std::size_t i = 0; i < n; ++i) {
    taken += o.recorded.poses_per_step[i];
    own += o.recorded.poses_per_step[i] > 0 && o.recorded.poses[taken - 1].delivery_time_ns == o.recorded.step_times[i];
  }
  EXPECT_GE(n, 25u);
  EXPECT_GE(own, n * 9 / 10) << own << " of " << n << " steps on the pose of their own instant";
}

// Real time at 1x, 10 ms steps, 0.4 s: a planner (stage 0) publishes a setpoint at every step of its own rate until
// `stop_s`, a controller (stage 1) reads them. Returns the controller's inputs_late and the steps at which it had
// the setpoint of its own instant.
struct SetpointRun {
  std::uint64_t inputs_late = 0;
  std::size_t steps = 0, own = 0;
};
SetpointRun run_setpoints(double planner_hz, double stop_s) {
  InMemoryBus bus;
  MasterOptions mo;
  mo.participants = {"planner", "controller"};
  mo.duration_ns = 400'000'000;
  mo.real_time_factor = 1.0;
  testing::LagPlant plant;
  SetpointRun out;
  std::thread planner([&] {
    ParticipantOptions o;
    o.name = "planner";
    o.stage = 0;
    o.inputs = {DataTopic::robot_state};
    o.outputs = {DataTopic::setpoint};
    o.rate_hz = planner_hz;
    LockstepParticipant p(bus.connect("planner"), o);
    const RunResult r = p.run(
        [&](const StepInputs& in, StepOutputs& outputs) {
          if (to_seconds(in.due_time) < stop_s) outputs.publish(Setpoint{});
        },
        nullptr);
    EXPECT_EQ(r.outcome, RunOutcome::finished) << r.message;
  });
  std::thread controller([&] {
    ParticipantOptions o;
    o.name = "controller";
    o.stage = 1;
    o.inputs = {DataTopic::setpoint};
    o.outputs = {DataTopic::tendon_command};
    LockstepParticipant p(bus.connect("controller"), o);
    const RunResult r = p.run(
        [&](const StepInputs& in, StepOutputs&) {
          ++out.steps;
          out.own += !in.setpoints.empty() && in.setpoints.back().sim_time_ns == in.t;
        },
        nullptr);
    EXPECT_EQ(r.outcome, RunOutcome::finished) << r.message;
    out.inputs_late = p.health().inputs_late;
  });
  {
    ClockMaster master(bus.connect("physics"), mo);
    const RunResult r = master.run(plant, nullptr);
    EXPECT_EQ(r.outcome, RunOutcome::finished) << r.message;
  }
  planner.join();
  controller.join();
  return out;
}

TEST(LockstepRun, InRealTimeAnUpstreamThatStoppedIsAwaitedOnce) {
  // the planner's setpoints end at 0.1 s; the controller waited half a step at each of the 30 steps after that
  // (inputs_late 30) before it waited only for inputs that are due (cosim/input_cadence.hpp)
  const SetpointRun r = run_setpoints(100.0, 0.1);
  EXPECT_GE(r.steps, 35u);
  EXPECT_LE(r.inputs_late, 3u);
  EXPECT_GE(r.own, 7u) << "steps on the setpoint of their own instant, of the 10 with one";
}

TEST(LockstepRun, InRealTimeASlowerUpstreamIsAwaitedOnlyAtItsInstants) {
  // setpoints at 25 Hz, steps at 100 Hz: the 3 steps of 4 between two setpoints do not wait for one
  const SetpointRun r = run_setpoints(25.0, 1.0);
  EXPECT_LE(r.inputs_late, 4u);
  EXPECT_GE(r.own, 8u) << "steps on the setpoint of their own instant, of the 10 with one";
}

TEST(LockstepRunRates, RateDividerActsAtTheFirstStepAtOrAfterEachInstant) {
  // a 30 Hz participant (33.3 ms) under 10 ms macro steps, and a 300 Hz one (faster than the steps)
  InMemoryBus bus;
  MasterOptions mo;
  mo.participants = {"slow", "fast"};
  mo.duration_ns = 1'000'000'000;
  testing::LagPlant plant;
  std::vector<StepInputs> slow_calls, fast_calls;
  const auto participant = [&](const std::string& name, double rate, std::vector<StepInputs>& calls) {
    return std::thread([&, name, rate] {
      ParticipantOptions o;
      o.name = name;
      o.stage = 0;
      o.inputs = {DataTopic::robot_state};
      o.rate_hz = rate;
      LockstepParticipant p(bus.connect(name), o);
      const RunResult r = p.run([&](const StepInputs& in, StepOutputs&) { calls.push_back(in); }, nullptr);
      EXPECT_EQ(r.outcome, RunOutcome::finished) << r.message;
    });
  };
  std::thread slow = participant("slow", 30.0, slow_calls);
  std::thread fast = participant("fast", 300.0, fast_calls);
  {
    ClockMaster master(bus.connect("physics"), mo);
    const RunResult r = master.run(plant, nullptr);
    EXPECT_EQ(r.outcome, RunOutcome::finished) << r.message;
  }
  slow.join();
  fast.join();
  const RateGrid g(30);
  ASSERT_EQ(slow_calls.size(), 30u);  // every instant in [0, 0.99 s]
  std::size_t states = 0;
  for (std::size_t n = 0; n < slow_calls.size(); ++n) {
    const SimTime t_n = g.time_of(static_cast<std::int64_t>(n));
    EXPECT_EQ(slow_calls[n].due_time, t_n);
    EXPECT_EQ(slow_calls[n].t, (t_n + 9'999'999) / 10'000'000 * 10'000'000);  // the first t_k >= t_n
    states += slow_calls[n].robot_states.size();
  }
  // inputs of the skipped steps are kept for the next call, none lost: every state up to the last call (0.97 s)
  EXPECT_EQ(states, static_cast<std::size_t>(slow_calls.back().t / 10'000'000 + 1));
  EXPECT_EQ(fast_calls.size(), 100u);  // faster than the macro step: every step
}

}  // namespace
}  // namespace softloop::cosim

namespace softloop::cosim {
namespace {

// Delivers every Clock `delay` late (on the publisher's thread: the synchronous bus delivers to the other
// subscribers first), as a slow process does.
class SlowClock final : public Forwarding {
 public:
  SlowClock(std::unique_ptr<Transport> inner, std::chrono::milliseconds delay) : Forwarding(std::move(inner)), delay_(delay) {}
  void subscribe(Topic topic, Handler handler) override {
    if (topic != Topic::clock) return Forwarding::subscribe(topic, std::move(handler));
    Forwarding::subscribe(topic, [this, handler = std::move(handler)](Message&& m) {
      std::this_thread::sleep_for(delay_);
      handler(std::move(m));
    });
  }

 private:
  std::chrono::milliseconds delay_;
};

// What a reader took at each of its steps while a writer published one sample stamped t_k at every step k (a
// PoseMeasurement or a Setpoint, the writer's first output), over 30 macro steps of 10 ms.
struct Taken {
  std::vector<SimTime> step_times;            // t_k of each reader step
  std::vector<std::vector<SimTime>> stamps;   // per reader step: the stamps of the samples it took
};

Taken run_writer_and_reader(std::unique_ptr<Transport> writer_transport, const ParticipantOptions& writer,
                            std::unique_ptr<Transport> reader_transport, const ParticipantOptions& reader,
                            std::unique_ptr<Transport> physics_transport, std::uint64_t every = 1) {
  MasterOptions mo;
  mo.participants = {writer.name, reader.name};
  mo.duration_ns = 300'000'000;
  testing::LagPlant plant;
  Taken taken;
  std::thread reading([&] {
    LockstepParticipant p(std::move(reader_transport), reader);
    const RunResult r = p.run(
        [&](const StepInputs& in, StepOutputs&) {
          taken.step_times.push_back(in.t);
          auto& stamps = taken.stamps.emplace_back();
          for (const auto& m : in.poses) stamps.push_back(m.delivery_time_ns);
          for (const auto& m : in.setpoints) stamps.push_back(m.sim_time_ns);
        },
        nullptr);
    EXPECT_EQ(r.outcome, RunOutcome::finished) << r.message;
  });
  std::thread writing([&] {
    LockstepParticipant p(std::move(writer_transport), writer);
    const RunResult r = p.run(
        [&](const StepInputs& in, StepOutputs& out) {
          if (in.step % every != 0) return;
          if (writer.outputs.front() == DataTopic::pose_measurement) {
            PoseMeasurement m;
            m.sample_time_ns = in.t;
            m.delivery_time_ns = in.t;
            out.publish(m);
          } else {
            Setpoint m;
            m.sim_time_ns = in.t;
            out.publish(m);
          }
        },
        nullptr);
    EXPECT_EQ(r.outcome, RunOutcome::finished) << r.message;
  });
  {
    ClockMaster master(std::move(physics_transport), mo);
    const RunResult r = master.run(plant, nullptr);
    EXPECT_EQ(r.outcome, RunOutcome::finished) << r.message;
  }
  reading.join();
  writing.join();
  return taken;
}

// At step k the reader took exactly the writer's sample of step k-1.
void expect_the_step_before(const Taken& taken, const std::string& label) {
  ASSERT_EQ(taken.step_times.size(), 30u) << label;
  EXPECT_TRUE(taken.stamps[0].empty()) << label;
  for (std::size_t k = 1; k < taken.stamps.size(); ++k) {
    ASSERT_EQ(taken.stamps[k].size(), 1u) << label << ", step " << k;
    EXPECT_EQ(taken.stamps[k][0], taken.step_times[k - 1]) << label << ", step " << k;
  }
}

// A lower stage that reads a higher stage's output sees, at step k, only what was published before step k: it
// takes only the samples the step counts (cosim/lockstep.hpp, rule 2), however late it gets the Clock.
TEST(LockstepRunStages, ALowerStageReaderNeverSeesTheOutputOfTheStepItIsActingOn) {
  InMemoryBus bus;
  auto sensor_transport = bus.connect("sensor");  // subscribed first: gets each Clock before the planner
  auto planner_transport = std::make_unique<SlowClock>(bus.connect("planner"), 3ms);
  ParticipantOptions planner;
  planner.name = "planner";
  planner.stage = 0;
  planner.inputs = {DataTopic::pose_measurement};
  planner.outputs = {DataTopic::setpoint};
  expect_the_step_before(run_writer_and_reader(std::move(sensor_transport), sensor_options(5000ms),
                                               std::move(planner_transport), planner, bus.connect("physics")),
                         "planner");
}

// The same for a reader of the same stage (the controller reading the trainer's ModelUpdates): at step k it sees
// exactly the writer's output up to step k-1, though the writer may act on step k before the reader gets the
// Clock (samples delivered in a random order across publishers, 8 seeds).
TEST(LockstepRunStages, ASameStageReaderSeesTheOutputOfTheStepBefore) {
  ParticipantOptions writer, reader;
  writer.name = "writer";
  writer.stage = 2;
  writer.outputs = {DataTopic::setpoint};
  reader.name = "reader";
  reader.stage = 2;
  reader.inputs = {DataTopic::setpoint};
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    InMemoryBus bus(seed);
    auto writer_transport = bus.connect("writer");
    auto reader_transport = bus.connect("reader");
    expect_the_step_before(run_writer_and_reader(std::move(writer_transport), writer, std::move(reader_transport),
                                                 reader, bus.connect("physics")),
                           "seed " + std::to_string(seed));
  }
}

// Rule 7: a planner that steps on the states and publishes Setpoints only, read by a downstream reader only, lets
// its last Setpoint of a step stand for its StepAck: none at all when it publishes at every step, one in each step
// without a Setpoint when it publishes at every other; the reader takes the planner's Setpoint of its own step.
TEST(LockstepRunStages, ThePlannersLastSetpointOfAStepStandsForItsStepAck) {
  for (const std::uint64_t every : {1u, 2u}) {
    InMemoryBus bus(every);  // shuffled delivery
    int planner_acks = 0;
    auto planner_transport = std::make_unique<AckPublications>(bus.connect("planner"), planner_acks);
    ParticipantOptions planner, reader;
    planner.name = "planner";
    planner.stage = 0;
    planner.inputs = {DataTopic::robot_state};
    planner.outputs = {DataTopic::setpoint};
    reader.name = "controller";
    reader.stage = 2;
    reader.inputs = {DataTopic::setpoint};
    const Taken taken = run_writer_and_reader(std::move(planner_transport), planner, bus.connect("controller"), reader,
                                              bus.connect("physics"), every);
    ASSERT_EQ(taken.step_times.size(), 30u);
    for (std::size_t k = 0; k < taken.stamps.size(); ++k) {
      ASSERT_EQ(taken.stamps[k].size(), k % every == 0 ? 1u : 0u) << "step " << k;
      if (k % every == 0) EXPECT_EQ(taken.stamps[k][0], taken.step_times[k]) << "step " << k;
    }
    EXPECT_EQ(planner_acks, every == 1 ? 0 : 15) << "every " << every;
  }
}

// A participant without an upstream in the run's roster (the sensor: nobody below it publishes its inputs or shares
// its outputs) drops its StepAck reader at the first Clock and gets no StepAck after it; the controller, whose
// upstream the sensor is, keeps reading them. What each step takes is unchanged (the step before, as above).
TEST(LockstepRunStages, AParticipantWithoutUpstreamStopsReadingStepAcks) {
  InMemoryBus bus;
  AckCounts s, c;
  auto sensor = std::make_unique<CountingAcks>(bus.connect("sensor"), s);
  auto controller = std::make_unique<CountingAcks>(bus.connect("controller"), c);
  ParticipantOptions reader;
  reader.name = "controller";
  reader.stage = 2;
  reader.inputs = {DataTopic::pose_measurement};
  const Taken taken =
      run_writer_and_reader(std::move(sensor), sensor_options(5000ms), std::move(controller), reader, bus.connect("physics"));
  ASSERT_EQ(taken.step_times.size(), 30u);
  for (std::size_t k = 0; k < taken.stamps.size(); ++k) {
    ASSERT_EQ(taken.stamps[k].size(), 1u) << "step " << k;  // the sensor's sample of this very step (it is upstream)
    EXPECT_EQ(taken.stamps[k][0], taken.step_times[k]) << "step " << k;
  }
  EXPECT_TRUE(s.unsubscribed);
  EXPECT_EQ(s.acks_after_step_0, 0);
  EXPECT_FALSE(c.unsubscribed);
  EXPECT_GE(c.acks_after_step_0, 29);  // the sensor's acks of steps 1..29 (and its own)
  // rule 6: the sensor steps on the states, the controller on the sensor's StepAcks: Clock(0) is all they read
  // (and Clock(1), if it was on its way before the reader went)
  EXPECT_LE(s.clocks, 2);
  EXPECT_LE(c.clocks, 2);
}

}  // namespace
}  // namespace softloop::cosim
