#pragma once
// A plant with a known answer for the co-simulation tests: each tip coordinate follows its tendon through a
// first-order lag, integrated exactly,
//   x_i(t + dt) = T_i + (x_i(t) - T_i) exp(-dt / tau)      (tau = 0.1 s, x = 0 at rest)
// so that zero-order-hold, timing and delay errors show up as exact numeric differences.

#include <chrono>
#include <cmath>
#include <thread>

#include "cosim/plant.hpp"

namespace softloop::cosim::testing {

class LagPlant final : public Plant {
 public:
  static constexpr double tau = 0.1;  // [s]
  TensionRange tension_range() const override { return {{0, 0, 0}, {3, 3, 3}}; }
  void set_tensions(std::span<const double> t) override {
    for (int i = 0; i < 3; ++i) tension_[i] = t[i];
    ++set_calls;
  }
  PlantStep advance_to(SimTime t, double /*t_seconds*/) override {
    if (stall_at_advance == advances) std::this_thread::sleep_for(stall);
    if (fail_at_advance == advances++) return {SolverStatus::solver_failure, "test failure"};
    const double dt = to_seconds(t - now_);
    now_ = t;
    for (int i = 0; i < 3; ++i) x_[i] = tension_[i] + (x_[i] - tension_[i]) * std::exp(-dt / tau);
    time += dt;
    return {};
  }
  void read_state(RobotState& s) const override {
    s.q.assign(x_, x_ + 3);
    s.q_dot.assign(3, 0.0);
    for (int i = 0; i < 3; ++i) s.tip_position[i] = x_[i];
    s.tension.assign(tension_, tension_ + 3);
  }
  void reset(SimTime t) override {
    for (double& x : x_) x = 0.0;
    now_ = t;
  }

  double time = 0.0;      // [s] sum of the dt advanced
  int advances = 0;
  int set_calls = 0;
  int fail_at_advance = -1;
  int stall_at_advance = -1;  // this advance first sleeps `stall` (a hung physics)
  std::chrono::milliseconds stall{0};

 private:
  SimTime now_ = 0;                // [ns]
  double x_[3] = {0, 0, 0};        // [m]
  double tension_[3] = {0, 0, 0};  // [N]
};

}  // namespace softloop::cosim::testing
