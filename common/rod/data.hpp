#pragma once
// RodData: preallocated scratch and results for the kinematics and dynamics of one RodModel
// (Pinocchio's model/data split). Sized once at construction; nothing is allocated afterwards.

#include "rod/model.hpp"

#include <Eigen/Core>

#include <complex>
#include <vector>

namespace softloop::rod {

using Matrix6Xc = Eigen::Matrix<std::complex<double>, 6, Eigen::Dynamic>;

// The state of one cross-section (a quadrature point or a piece's tip).
struct FrameState {
  lie::Pose g = lie::Pose::Identity();  // pose in the WORLD frame
  lie::Pose h = lie::Pose::Identity();  // pose in its piece's base frame, exp(s xi^) at arc length s on the piece
  Matrix6X J;                           // (6 x n_q) body Jacobian: eta = J q_dot   [eq. 9] (see forward_kinematics)
  Vector6 eta = Vector6::Zero();        // body velocity twist [rad/s, m/s]
  Vector6 J_dot_q_dot = Vector6::Zero(); // J_dot q_dot, the velocity-product acceleration [rad/s^2, m/s^2]
  Matrix6X J_dot;                       // (6 x n_q) time derivative of J [eq. 10]; only if asked for
};

struct RodData {
  explicit RodData(const RodModel& model);

  std::vector<FrameState> points;  // (n_points) quadrature points, piece by piece, base to tip
  std::vector<FrameState> ends;    // (pieces) each piece's tip cross-section; ends.back() is the arm's tip

  // Dynamics (rod/dynamics.hpp), all (n_q) or (n_q x n_q)
  Eigen::MatrixXd M;          // mass matrix with added mass             [eq. 14a]
  Eigen::MatrixXd C;          // Coriolis matrix (only if asked for)     [eq. 14b]
  Eigen::VectorXd coriolis;   // C q_dot
  Eigen::VectorXd F_gravity;  // gravity with buoyancy                   [eq. 14f]
  Eigen::VectorXd F_drag;     // quadratic water drag                    [eq. 14f]
  Eigen::VectorXd F_tip;      // the constant tip wrench
  Eigen::VectorXd tau;        // tendon actuation                        [eq. 14e]

  // scratch
  Eigen::VectorXd zeros;      // (n_q) zeros, for velocity-free evaluations
  Matrix6X scratch;
  Matrix6Xc Jc_base, Jc;
};

// The demand of every algorithm that takes a RodData, on entry: throws std::logic_error unless
// model.check(data) (data made by RodData(model) for this model). forward_kinematics and drag_force make it;
// dynamics, static_forces, energy and dissipation through forward_kinematics, their first step.
void require_sized(const RodModel& model, const RodData& data);

}  // namespace softloop::rod
