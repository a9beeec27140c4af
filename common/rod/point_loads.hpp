#pragma once
// The body wrenches of eq. (14f) at one cross-section, each defined once: what rod::dynamics, rod::static_forces,
// rod::drag_force, rod::recursive_forces and rod::force_jacobian integrate.

#include "rod/model.hpp"

#include <Eigen/Core>

namespace softloop::rod {

// Gravity with buoyancy per unit length, body frame: the force of the wrench [0; (rho - rho_w) A R^T g], R the
// cross-section's rotation in the world frame.
inline Eigen::Vector3d gravity_force(const RodModel& model, const QuadraturePoint& qp, const Eigen::Matrix3d& R) {
  return qp.buoyant_mass * (R.transpose() * model.gravity);
}

// The drag law: force per length f_i = -drag_i |v_i| v_i on the body linear velocity v, body frame.
inline Eigen::Vector3d drag_density(const QuadraturePoint& qp, const Eigen::Vector3d& v) {
  return -(qp.drag.array() * v.array().abs() * v.array()).matrix();  // drag term of (14f)
}

// Its derivative df/dv = diag(-2 drag_i |v_i|), the diagonal.
inline Eigen::Vector3d drag_slope(const QuadraturePoint& qp, const Eigen::Vector3d& v) {
  return -2.0 * (qp.drag.array() * v.array().abs()).matrix();
}

// The constant tip wrench in the body frame of the tip, R its rotation in the world frame: [R^T m_tip; R^T f_tip].
inline Vector6 tip_wrench(const RodModel& model, const Eigen::Matrix3d& R) {
  Vector6 W;
  W.segment<3>(lie::kAngular) = R.transpose() * model.tip_moment;
  W.segment<3>(lie::kLinear) = R.transpose() * model.tip_force;
  return W;
}

}  // namespace softloop::rod
