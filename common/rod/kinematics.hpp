#pragma once
// PCS kinematics (seed paper eq. 9-10; Renda et al. TRO 2018): poses, body Jacobian J and J_dot.
//
// On piece j with constant strain xi_j = B_j q_j + xi*, at arc length s from the piece's base:
//   g(s)   = g_b exp(s xi_j^)
//   J(s)   = Ad^-1_{exp(s xi_j)} (J_b + T_g(xi_j, s) B_j)                      (eta = J q_dot)
//          = [Ad^-1_{exp(s xi_j)} J_b | s T(-s xi_j) B_j]
//   eta(s) = Ad^-1_{exp(s xi_j)} (eta_b + T_g(xi_j, s) B_j q_dot_j)
// where g_b, J_b, eta_b belong to the piece's base (the previous piece's tip; the fixed base for j = 0).
// J_dot q_dot (the right-hand side's velocity-product term) is the analytic time derivative of eta(s)
// at q_ddot = 0, with T_dot from exact derivatives of the tangent coefficients (lie::T_dot_apply).
// The full matrix J_dot = dJ/dq . q_dot (for C and the tests) is evaluated by complex-step differentiation
// of the same closed forms (q -> q + i h q_dot, h = 1e-20): exact to rounding, because the Lie maps are
// written without conjugation (lie/exp.hpp). The two are tested against each other.

#include "rod/data.hpp"
#include "rod/model.hpp"

#include <Eigen/Geometry>

namespace softloop::rod {

// Fills data.points and data.ends: g (world), h (in the piece's base frame), J, eta and J_dot q_dot; J_dot too
// if with_J_dot. Without point_base_columns (and without with_J_dot) the Jacobians of the quadrature points get
// only their piece's own columns [q_offset, q_offset + n_q); the others, Ad^-1_h J_b with J_b the Jacobian of
// the piece's base (the previous piece's end, always complete), are left as they were: what the dynamics
// needs (rod/dynamics.hpp), at less cost. q, q_dot: (n_q). No allocation.
void forward_kinematics(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot,
                        RodData& data, bool with_J_dot = false, bool point_base_columns = true);

// Pose g(X) in the WORLD frame of the cross-section at arc length X in [0, L] from the base.
lie::Pose pose_at(const RodModel& model, const Eigen::VectorXd& q, double X);

// Body Jacobian J(q, X) (6 x n_q) at arc length X, and its time derivative J_dot(q, q_dot, X).
Matrix6X jacobian_at(const RodModel& model, const Eigen::VectorXd& q, double X);
Matrix6X jacobian_dot_at(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, double X);

// Tip pose in the world frame.
lie::Pose tip_pose(const RodModel& model, const Eigen::VectorXd& q);

// xi_j = B_j q_j + xi* of piece j.
Vector6 piece_strain(const Piece& piece, const Eigen::VectorXd& q);

// xi_dot_j = B_j q_dot_j of piece j.
Vector6 piece_strain_rate(const Piece& piece, const Eigen::VectorXd& q_dot);

// Q_j += B_j^T x: x (in the piece's six strains) onto its rows of Q (n_q).
void add_piece_rows(const Piece& piece, const Vector6& x, Eigen::VectorXd& Q);

// M_jj += B_j^T D B_j: D (6 x 6, in the piece's six strains) onto its own block of M (n_q x n_q).
void add_piece_block(const Piece& piece, const lie::Matrix6d& D, Eigen::MatrixXd& M);

}  // namespace softloop::rod
