// --on-solver-failure (MasterOptions::on_solver_failure) over the in-memory bus: under `reset` a failed step is
// published with its solver status, the plant goes back to its initial state at rest and the run goes on to
// its end with the held tensions; under `stop` the run fails there.
#include <vector>

#include <gtest/gtest.h>

#include "cosim/clock_master.hpp"
#include "cosim/in_memory_bus.hpp"

namespace softloop::cosim {
namespace {

// x = time since the last reset [s] (a clock that a reset restarts); fails once, at its `fail_at`-th advance.
class RampPlant final : public Plant {
 public:
  TensionRange tension_range() const override { return {{0, 0, 0}, {3, 3, 3}}; }
  void set_tensions(std::span<const double> t) override { tensions.assign(t.begin(), t.end()); }
  PlantStep advance_to(SimTime t, double) override {
    if (advances++ == fail_at) return {SolverStatus::solver_failure, "ramp failure"};
    x += to_seconds(t - now_);
    now_ = t;
    return {};
  }
  void read_state(RobotState& s) const override {
    s.q.assign(1, x);
    s.q_dot.assign(1, 1.0);
    s.tip_position = {x, 0, 0};
    s.tension = tensions;
  }
  void reset(SimTime t) override {
    ++resets;
    x = 0;
    now_ = t;
  }
  int fail_at = -1, advances = 0, resets = 0;
  double x = 0;  // [s]
  std::vector<double> tensions;

 private:
  SimTime now_ = 0;
};

struct Outcome {
  RunResult result;
  MasterCounters counters;
  std::vector<RobotState> states;
};

Outcome run(SolverFailurePolicy policy, RampPlant& plant) {
  InMemoryBus bus(std::nullopt);
  MasterOptions o;
  o.duration_ns = 200'000'000;  // 0.2 s: states at 0, 0.01, ... 0.19
  o.on_solver_failure = policy;
  o.timeout = std::chrono::milliseconds(2000);
  Outcome out;
  o.on_state = [&](const RobotState& s) { out.states.push_back(s); };
  ClockMaster master(bus.connect("physics"), o);
  out.result = master.run(plant, nullptr);
  out.counters = master.counters();
  return out;
}

TEST(SolverFailure, ResetPublishesTheFailureAndGoesOnFromRest) {
  RampPlant plant;
  plant.fail_at = 7;  // the step [0.07, 0.08]
  const Outcome o = run(SolverFailurePolicy::reset, plant);
  ASSERT_EQ(o.result.outcome, RunOutcome::finished) << o.result.message;
  EXPECT_EQ(o.counters.solver_failures, 1u);
  EXPECT_EQ(plant.resets, 1);
  EXPECT_EQ(o.counters.steps, 20u);
  std::vector<RobotState> failed, good;
  for (const auto& s : o.states) (s.solver_status == SolverStatus::ok ? good : failed).push_back(s);
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0].solver_message, "ramp failure");
  EXPECT_EQ(failed[0].sim_time_ns, 80'000'000);
  // the state instant of the failed step is not published as good; every later one counts from the reset
  ASSERT_EQ(good.size(), 19u);
  for (const auto& s : good) {
    const double t = to_seconds(s.sim_time_ns);
    const double expected = s.sim_time_ns < 80'000'000 ? t : t - 0.08;
    EXPECT_NEAR(s.tip_position[0], expected, 1e-12) << "t = " << t;
  }
  EXPECT_NEAR(plant.x, 0.12, 1e-12);  // ran to the end: 0.2 s - 0.08 s
}

TEST(SolverFailure, StopEndsTheRunAtTheFailure) {
  RampPlant plant;
  plant.fail_at = 7;
  const Outcome o = run(SolverFailurePolicy::stop, plant);
  EXPECT_EQ(o.result.outcome, RunOutcome::failed);
  EXPECT_NE(o.result.message.find("solver failure at t = 0.08"), std::string::npos) << o.result.message;
  EXPECT_EQ(plant.resets, 0);
  EXPECT_EQ(o.counters.solver_failures, 1u);
}

}  // namespace
}  // namespace softloop::cosim
