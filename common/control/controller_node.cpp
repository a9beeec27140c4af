#include "control/controller_node.hpp"

#include <algorithm>
#include <cstdio>

#include <spdlog/spdlog.h>

#include "control/learned_models.hpp"

namespace softloop::control {

namespace {

ControllerOptions with_latency(ControllerOptions o, cosim::SimTime latency_ns) {
  o.actuation_latency_ns = latency_ns;
  return o;
}

}  // namespace

ControllerNode::ControllerNode(std::shared_ptr<Law> law, TendonRange range, ControllerNodeOptions options,
                               std::ostream* commands_csv)
    : controller_(std::move(law), std::move(range), with_latency(options.control, std::max<cosim::SimTime>(options.latency_ns, 0))),
      options_(options),
      grid_(cosim::RateGrid::from_hz(options.rate_hz, "controller rate")),
      csv_(commands_csv) {
  if (options.latency_ns < 0) throw std::invalid_argument("controller latency " + std::to_string(options.latency_ns) + " ns < 0");
  if (csv_) {
    *csv_ << "t_s,reason,xc_x_m,xc_y_m,xc_z_m,xd_x_m,xd_y_m,xd_z_m";
    for (int i = 0; i < controller_.range().size(); ++i) *csv_ << ",tau_" << i << "_N";
    *csv_ << "\n";
  }
}

cosim::ParticipantOptions ControllerNode::participant_options(const std::string& robot_id) {
  cosim::ParticipantOptions o;
  o.robot_id = robot_id;
  o.name = "controller";
  o.stage = 2;
  o.inputs = {cosim::DataTopic::pose_measurement, cosim::DataTopic::setpoint, cosim::DataTopic::model_update};
  o.outputs = {cosim::DataTopic::tendon_command};
  return o;
}

cosim::OutputCadence ControllerNode::cadence() const {
  return cosim::output_cadence(cosim::CadenceKind::newest_per_step, grid_, options_.latency_ns);
}

void ControllerNode::on_step(const cosim::StepInputs& in, cosim::StepOutputs& out) {
  for (const auto& u : in.model_updates) {
    if (u.kind != required_model(options_.law.kind)) continue;
    const std::string what = "ModelUpdate version " + std::to_string(u.version) + " (" + u.kind + ")";
    try {
      controller_.replace_law(parse_law(options_.law, std::string(u.model.begin(), u.model.end()), what));
      ++counters_.model_updates_accepted;
      spdlog::info("{} accepted; in use from the next control step", what);
    } catch (const std::exception& e) {
      ++counters_.model_updates_refused;
      ++out.health().bad_messages;
      spdlog::error("{} refused, keeping the current model: {}", what, e.what());
    }
  }
  for (const auto& p : in.poses) {
    newest_measurement_ = std::max(newest_measurement_, p.sample_time_ns);
    controller_.on_measurement(p.sample_time_ns, p.delivery_time_ns,
                               Eigen::Vector3d(p.position[0], p.position[1], p.position[2]));
  }
  for (const auto& s : in.setpoints) {
    controller_.on_setpoint(s.sim_time_ns, Eigen::Vector3d(s.position[0], s.position[1], s.position[2]));
  }
  // Control instants due at this step (one per step in lockstep when the period is a multiple of h; a late
  // real-time step acts once, for the newest instant).
  if (grid_.time_of(next_) <= in.t) {
    const std::int64_t newest = grid_.first_at_or_after(in.t + 1) - 1;
    const cosim::SimTime t_n = grid_.time_of(newest);
    next_ = newest + 1;
    const Command cmd = controller_.step(t_n);
    if (cmd.clamped) ++out.health().commands_clamped;
    pending_.push(t_n + options_.latency_ns, std::vector<double>(cmd.tension.data(), cmd.tension.data() + cmd.tension.size()),
                  newest_measurement_);
    if (csv_) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.9f", cosim::to_seconds(t_n));
      *csv_ << buf << "," << to_string(cmd.reason);
      const Eigen::Vector3d& xc = controller_.x_current();
      for (int i = 0; i < 3; ++i) *csv_ << "," << xc(i);
      for (int i = 0; i < 3; ++i) *csv_ << "," << controller_.x_desired()(i);
      for (Eigen::Index i = 0; i < cmd.tension.size(); ++i) *csv_ << "," << cmd.tension(i);
      *csv_ << "\n";
    }
  }
  counters_.commands_published += pending_.publish_due(in.t, out);
}

}  // namespace softloop::control
