#include "rod/data.hpp"

#include <stdexcept>
#include <string>

namespace softloop::rod {

RodData::RodData(const RodModel& model) {
  const int n = model.n_q();
  FrameState proto;
  proto.J = Matrix6X::Zero(6, n);
  proto.J_dot = Matrix6X::Zero(6, n);
  points.assign(static_cast<std::size_t>(model.n_points()), proto);
  ends.assign(model.pieces.size(), proto);
  M = Eigen::MatrixXd::Zero(n, n);
  C = Eigen::MatrixXd::Zero(n, n);
  coriolis = Eigen::VectorXd::Zero(n);
  F_gravity = Eigen::VectorXd::Zero(n);
  F_drag = Eigen::VectorXd::Zero(n);
  F_tip = Eigen::VectorXd::Zero(n);
  tau = Eigen::VectorXd::Zero(n);
  zeros = Eigen::VectorXd::Zero(n);
  scratch = Matrix6X::Zero(6, n);
  Jc_base = Matrix6Xc::Zero(6, n);
  Jc = Matrix6Xc::Zero(6, n);
}

bool RodModel::check(const RodData& data) const {
  const Eigen::Index n = n_q();
  const auto sized = [n](const std::vector<FrameState>& frames) {
    return frames.empty() || (frames.front().J.cols() == n && frames.back().J_dot.cols() == n);
  };
  return data.points.size() == static_cast<std::size_t>(n_points()) && data.ends.size() == pieces.size() &&
         sized(data.points) && sized(data.ends) && data.M.rows() == n && data.M.cols() == n && data.C.rows() == n &&
         data.C.cols() == n && data.coriolis.size() == n && data.F_gravity.size() == n && data.F_drag.size() == n &&
         data.F_tip.size() == n && data.tau.size() == n && data.zeros.size() == n && data.scratch.cols() == n &&
         data.Jc_base.cols() == n && data.Jc.cols() == n;
}

void require_sized(const RodModel& model, const RodData& data) {
  if (!model.check(data))
    throw std::logic_error("RodData: not sized for the model '" + model.name + "' (" + std::to_string(model.n_q()) +
                           " coordinates, " + std::to_string(model.pieces.size()) + " pieces, " +
                           std::to_string(model.n_points()) + " points)");
}

}  // namespace softloop::rod
