// Faults in real time over the in-memory bus: a participant killed (InMemoryBus::lose) and restarted, the
// physics' policy for the tensions while its command source is gone, the physics itself lost, duplicates.
#include <atomic>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "cosim/clock_master.hpp"
#include "cosim/in_memory_bus.hpp"
#include "cosim/participant.hpp"
#include "lag_plant.hpp"

namespace softloop::cosim {
namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

// A command source that publishes `tension` at every step until stop is set.
struct Source {
  Source(InMemoryBus& bus, std::vector<double> tension) {
    thread = std::thread([this, &bus, tension] {
      ParticipantOptions o;
      o.name = "controller";
      o.stage = 2;
      o.outputs = {DataTopic::tendon_command};
      o.timeout = 3000ms;
      LockstepParticipant p(bus.connect("controller"), o);
      result = p.run(
          [&](const StepInputs&, StepOutputs& out) {
            TendonCommand c;
            c.tension = tension;
            out.publish(std::move(c));
            ++steps;
          },
          [this] { return stop.load(); });
    });
  }
  ~Source() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
  std::atomic<bool> stop{false};
  std::atomic<int> steps{0};
  RunResult result;
  std::thread thread;
};

struct StateLog {
  std::mutex mutex;
  std::vector<std::pair<SteadyClock::time_point, std::vector<double>>> tensions;  // wall time, applied tensions
};

struct FaultRun {
  MasterCounters counters;
  RunResult result;
  std::vector<std::pair<SteadyClock::time_point, std::vector<double>>> tensions;
  SteadyClock::time_point killed, restarted;
};

// 1.2 s of simulation at real time with a controller; at 0.3 s of wall time the controller is killed, at
// `restart_after` later a new one (tensions {2, 1, 1}) starts.
FaultRun kill_and_restart(CommandLossPolicy policy, std::chrono::milliseconds restart_after) {
  InMemoryBus bus;
  MasterOptions mo;
  mo.step_ns = 10'000'000;
  mo.duration_ns = 1'200'000'000;
  mo.real_time_factor = 1.0;
  mo.on_command_loss = policy;
  mo.relax_after = 100ms;
  FaultRun run;
  StateLog log;
  mo.on_state = [&](const RobotState& s) {
    std::lock_guard lock(log.mutex);
    log.tensions.emplace_back(SteadyClock::now(), s.tension);
  };
  testing::LagPlant plant;
  std::thread physics([&] {
    ClockMaster master(bus.connect("physics"), mo);
    run.result = master.run(plant, nullptr);
    run.counters = master.counters();
  });
  {
    auto first = std::make_unique<Source>(bus, std::vector<double>{1.0, 2.0, 0.5});
    std::this_thread::sleep_for(300ms);
    run.killed = SteadyClock::now();
    bus.lose("controller");  // kill -9: nothing more from it reaches anyone
    first->stop = true;
    first.reset();
    std::this_thread::sleep_for(restart_after);
    run.restarted = SteadyClock::now();
    Source second(bus, {2.0, 1.0, 1.0});
    physics.join();
  }
  run.tensions = log.tensions;
  return run;
}

TEST(InMemoryFaults, HoldKeepsTheLastTensionsWhileTheControllerIsGoneAndTakesItsCommandsAgain) {
  const FaultRun r = kill_and_restart(CommandLossPolicy::hold, 400ms);
  ASSERT_EQ(r.result.outcome, RunOutcome::finished) << r.result.message;
  EXPECT_EQ(r.counters.peers_lost, 1u);
  EXPECT_EQ(r.counters.peers_back, 1u);
  EXPECT_EQ(r.counters.relaxations, 0u);
  int first = 0, second = 0, other = 0;
  for (const auto& [t, T] : r.tensions) {
    if (t < r.killed - 50ms) continue;  // before the kill (the first states come before any command)
    if (T == std::vector<double>{1.0, 2.0, 0.5}) {
      ++first;
      EXPECT_LT(t, r.restarted + 100ms);  // held up to the restart
    } else if (T == std::vector<double>{2.0, 1.0, 1.0}) {
      ++second;
      EXPECT_GT(t, r.restarted);
    } else {
      ++other;
    }
  }
  EXPECT_GT(first, 30);   // the 0.4 s gap at 100 Hz held the old command
  EXPECT_GT(second, 20);  // the restarted controller's commands took effect
  EXPECT_EQ(other, 0);
}

TEST(InMemoryFaults, RelaxGoesToTheMinimumAfterTheTimeoutWithoutACommand) {
  const FaultRun r = kill_and_restart(CommandLossPolicy::relax, 400ms);
  ASSERT_EQ(r.result.outcome, RunOutcome::finished) << r.result.message;
  EXPECT_EQ(r.counters.peers_lost, 1u);
  EXPECT_EQ(r.counters.relaxations, 1u);
  int zero = 0, second = 0;
  for (const auto& [t, T] : r.tensions) {
    if (t < r.killed) continue;
    if (T == std::vector<double>{0.0, 0.0, 0.0}) {
      ++zero;
      EXPECT_GT(t, r.killed + 100ms);  // not before relax_after
      EXPECT_LT(t, r.restarted + 100ms);
    } else if (T == std::vector<double>{2.0, 1.0, 1.0}) {
      ++second;
    } else {
      EXPECT_EQ(T, (std::vector<double>{1.0, 2.0, 0.5}));
      EXPECT_LT(t, r.killed + 150ms);  // the old command at most until relax_after (+ one step, a loaded machine)
    }
  }
  EXPECT_GT(zero, 15);
  EXPECT_GT(second, 20);
}

TEST(InMemoryFaults, AParticipantOutlivesALostPeerAndTheLossOfThePhysicsEndsItsRun) {
  InMemoryBus bus;
  MasterOptions mo;
  mo.duration_ns = 0;  // until stopped
  mo.real_time_factor = 1.0;
  testing::LagPlant plant;
  std::atomic<bool> stop_physics{false};
  std::thread physics([&] {
    ClockMaster master(bus.connect("physics"), mo);
    master.run(plant, [&] { return stop_physics.load(); });
  });
  Source source(bus, {1.0, 1.0, 1.0});
  RunResult sensor_result;
  HealthCounters sensor_health;
  std::thread sensor([&] {
    ParticipantOptions o;
    o.name = "sensor";
    o.stage = 1;
    o.inputs = {DataTopic::robot_state};
    o.outputs = {DataTopic::pose_measurement};
    o.timeout = 3000ms;
    LockstepParticipant p(bus.connect("sensor"), o);
    sensor_result = p.run([](const StepInputs&, StepOutputs&) {}, nullptr);
    sensor_health = p.health();
  });
  std::this_thread::sleep_for(200ms);
  bus.lose("controller");
  std::this_thread::sleep_for(200ms);
  const auto t_lost = SteadyClock::now();
  bus.lose("physics");
  sensor.join();
  EXPECT_LT(SteadyClock::now() - t_lost, 500ms);  // at the event, not after the sensor's 3 s timeout
  EXPECT_EQ(sensor_result.outcome, RunOutcome::failed);
  EXPECT_NE(sensor_result.message.find("physics (pid"), std::string::npos) << sensor_result.message;
  EXPECT_NE(sensor_result.message.find("lost: its liveliness lease expired"), std::string::npos) << sensor_result.message;
  EXPECT_NE(sensor_result.message.find("a restarted physics starts a new run"), std::string::npos) << sensor_result.message;
  EXPECT_EQ(sensor_health.peers_lost, 1u);  // the controller, before the physics
  stop_physics = true;
  physics.join();
}

TEST(InMemoryFaults, ALockstepParticipantThatIsLostFailsTheRunAtOnce) {
  InMemoryBus bus;
  MasterOptions mo;
  mo.participants = {"controller"};
  mo.duration_ns = 0;
  mo.timeout = 5000ms;
  testing::LagPlant plant;
  RunResult master_result;
  std::thread physics([&] {
    ClockMaster master(bus.connect("physics"), mo);
    master_result = master.run(plant, nullptr);
  });
  {
    Source source(bus, {1.0, 1.0, 1.0});
    while (source.steps < 20) std::this_thread::sleep_for(1ms);
    const auto t0 = SteadyClock::now();
    bus.lose("controller");
    physics.join();
    EXPECT_LT(SteadyClock::now() - t0, 1000ms);  // not the 5 s timeout
  }
  EXPECT_EQ(master_result.outcome, RunOutcome::failed);
  EXPECT_NE(master_result.message.find("stopping because controller (pid"), std::string::npos) << master_result.message;
  EXPECT_NE(master_result.message.find("lost"), std::string::npos) << master_result.message;
}

TEST(InMemoryFaults, ASecondParticipantWithTheSameNameIsRefusedNamingBoth) {
  InMemoryBus bus;
  MasterOptions mo;
  mo.participants = {"sensor"};
  // long enough that the second one joins while the run goes on, even when its thread starts late (a loaded
  // machine): joining a finished run fails for another reason ("joined a lockstep run already at step N")
  mo.duration_ns = 3'000'000'000;
  testing::LagPlant plant;
  ParticipantOptions o;
  o.name = "sensor";
  o.stage = 1;
  o.inputs = {DataTopic::robot_state};
  o.timeout = 3000ms;
  LockstepParticipant first(bus.connect("sensor-a"), o);
  RunResult a, b, m;
  std::thread ta([&] { a = first.run([](const StepInputs&, StepOutputs&) {}, nullptr); });
  std::this_thread::sleep_for(50ms);  // the first one has announced itself
  std::thread tb([&] {
    LockstepParticipant second(bus.connect("sensor-b"), o);
    b = second.run([](const StepInputs&, StepOutputs&) {}, nullptr);
  });
  {
    ClockMaster master(bus.connect("physics"), mo);
    m = master.run(plant, nullptr);
  }
  ta.join();
  tb.join();
  EXPECT_EQ(m.outcome, RunOutcome::finished) << m.message;
  EXPECT_EQ(a.outcome, RunOutcome::finished) << a.message;
  EXPECT_EQ(b.outcome, RunOutcome::failed);
  EXPECT_NE(b.message.find("another sensor for robot arm0 is already running (pid"), std::string::npos) << b.message;
  EXPECT_NE(b.message.find("this one (pid"), std::string::npos) << b.message;
}

TEST(InMemoryFaults, ASecondPhysicsForTheSameRobotIsRefusedAndTheFirstRunGoesOn) {
  InMemoryBus bus;
  MasterOptions mo;
  mo.participants = {"sensor"};
  mo.duration_ns = 300'000'000;
  testing::LagPlant plant_a, plant_b;
  ParticipantOptions o;
  o.name = "sensor";
  o.stage = 1;
  o.inputs = {DataTopic::robot_state};
  o.timeout = 3000ms;
  RunResult a, b, s;
  std::thread ta([&] {
    ClockMaster first(bus.connect("physics-a"), mo);
    a = first.run(plant_a, nullptr);
  });
  std::this_thread::sleep_for(50ms);  // the first one waits for its sensor, announced
  std::thread tb([&] {
    ClockMaster second(bus.connect("physics-b"), mo);
    b = second.run(plant_b, nullptr);
  });
  tb.join();
  std::thread ts([&] {
    LockstepParticipant sensor(bus.connect("sensor"), o);
    s = sensor.run([](const StepInputs&, StepOutputs&) {}, nullptr);
  });
  ta.join();
  ts.join();
  EXPECT_EQ(a.outcome, RunOutcome::finished) << a.message;
  EXPECT_EQ(s.outcome, RunOutcome::finished) << s.message;
  EXPECT_EQ(b.outcome, RunOutcome::failed);
  EXPECT_NE(b.message.find("another physics for robot arm0 is already running (pid"), std::string::npos) << b.message;
}

}  // namespace
}  // namespace softloop::cosim
