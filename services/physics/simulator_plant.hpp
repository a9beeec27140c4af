#pragma once
// sim::Simulator seen as a cosim::Plant (cosim/plant.hpp), and the check of every state against the model's
// strain domain (rod/strain_domain.hpp): flagged in RobotState.outside_model_domain, counted, and logged when
// the arm leaves the domain and when it comes back.

#include <memory>
#include <optional>

#include <spdlog/spdlog.h>

#include "cosim/plant.hpp"
#include "rod/model.hpp"
#include "rod/strain_domain.hpp"
#include "sim/initial_state.hpp"
#include "sim/simulator.hpp"

namespace softloop::physics {

class SimulatorPlant final : public cosim::Plant {
 public:
  SimulatorPlant(std::shared_ptr<const rod::RodModel> model, sim::SolverOptions options)
      : model_(model), sim_(std::move(model), options), tension_(model_->n_tendons()) {}

  cosim::TensionRange tension_range() const override {
    cosim::TensionRange r;
    for (int i = 0; i < model_->n_tendons(); ++i) {
      r.min.push_back(model_->tendon(i).tension_min);
      r.max.push_back(model_->tendon(i).tension_max);
    }
    return r;
  }

  void set_tensions(std::span<const double> tension) override {
    for (int i = 0; i < tension_.size(); ++i) tension_(i) = tension[static_cast<std::size_t>(i)];
    sim_.set_tensions(tension_);  // validated by the clock master: in range, finite, n_tendons
  }

  cosim::PlantStep advance_to(cosim::SimTime t, double t_seconds) override {
    // absolute target [s]; the simulator's clock runs from 0 at the last reset (base_)
    const double target = base_ == 0 ? t_seconds : cosim::to_seconds(t - base_);
    const sim::StepResult r = sim_.advance(target - sim_.time());
    check_domain(t);
    switch (r.status) {
      case sim::StepStatus::ok: return {};
      case sim::StepStatus::solver_failure: return {cosim::SolverStatus::solver_failure, r.message};
      case sim::StepStatus::non_finite: return {cosim::SolverStatus::non_finite, r.message};
    }
    return {cosim::SolverStatus::solver_failure, r.message};
  }

  void read_state(cosim::RobotState& s) const override {
    const Eigen::VectorXd& q = sim_.q();
    const Eigen::VectorXd q_dot = sim_.q_dot();
    s.q.assign(q.data(), q.data() + q.size());
    s.q_dot.assign(q_dot.data(), q_dot.data() + q_dot.size());
    const sim::TipPose p = sim_.tip_pose();
    s.tip_position = {p.position.x(), p.position.y(), p.position.z()};
    s.tip_orientation = {p.orientation.w(), p.orientation.x(), p.orientation.y(), p.orientation.z()};
    const Eigen::VectorXd& T = sim_.tensions();
    s.tension.assign(T.data(), T.data() + T.size());
    s.outside_model_domain = outside_;
    if (outside_) ++states_outside_domain_;
  }

  // RobotStates read (published) while the strain was outside the model's domain.
  std::int64_t states_outside_domain() const { return states_outside_domain_; }

  // The state the run starts from and reset() returns to (--initial); default: the unloaded equilibrium.
  void set_initial(const sim::InitialState& initial) {
    initial_ = initial;
    sim_.reset();
    sim_.set_state(initial_->q, initial_->q_dot);
    check_domain(0);
  }

  void reset(cosim::SimTime t) override {
    sim_.reset();
    if (initial_) sim_.set_state(initial_->q, initial_->q_dot);
    base_ = t;
    check_domain(t);
  }

  const sim::Simulator& simulator() const { return sim_; }

 private:
  // lambda >= kMinStretch on the centre line and every tendon path (rod/strain_domain.hpp); a change is logged
  void check_domain(cosim::SimTime t) {
    const rod::Stretch s = rod::min_stretch(*model_, sim_.q());
    const bool outside = !rod::in_domain(s);
    if (outside && !outside_)
      spdlog::warn("t = {} s: the arm left the model's strain domain: {}; the physics is not valid while it stays "
                   "there (RobotState.outside_model_domain)", cosim::to_seconds(t), rod::describe(*model_, s));
    if (!outside && outside_)
      spdlog::info("t = {} s: the arm is back in the model's strain domain ({})", cosim::to_seconds(t), rod::describe(*model_, s));
    outside_ = outside;
  }

  std::shared_ptr<const rod::RodModel> model_;
  sim::Simulator sim_;
  Eigen::VectorXd tension_;  // [N] scratch for set_tensions
  cosim::SimTime base_ = 0;  // [ns] simulation time of the simulator's t = 0
  std::optional<sim::InitialState> initial_;  // none: the simulator's rest state
  bool outside_ = false;                      // the current state is outside the strain domain
  mutable std::int64_t states_outside_domain_ = 0;  // counted in read_state
};

}  // namespace softloop::physics
