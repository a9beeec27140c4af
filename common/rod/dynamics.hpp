#pragma once
// The terms of the PCS equation of motion (seed paper eq. 13-14):
//   M(q) q_ddot + (C(q, q_dot) + D) q_dot + K q = tau(q) + F(q, q_dot)
//   M = int J^T Mc J dX                                         (14a; Mc with the water's added mass)
//   C = int J^T (Mc J_dot + Cc(eta) J) dX                        (14b)
//   F = int J^T ([0; (rho - rho_w) A R^T g] + f_drag) dX + J(L)^T [R^T m_tip; R^T f_tip]    (14f)
// with f_drag = -[0; drag_i |v_i| v_i] (v the body linear velocity) and, so that M_dot - 2C is skew,
//   Cc(eta) = 1/2 (coad_eta Mc + Mc ad_eta + coad_bar(Mc eta)),   Cc(eta) eta = coad_eta Mc eta,
// which gives the same C q_dot as the paper's J^T coad_eta Mc J (only C q_dot enters the dynamics).
// Integrals by the model's Gauss-Legendre rule on every piece.

#include "rod/data.hpp"
#include "rod/model.hpp"

#include <Eigen/Core>

namespace softloop::rod {

// The quadrature points' Jacobians are used through J = [Ad^-1_h J_b | E] (rod/kinematics.hpp): dynamics
// and static_forces run forward_kinematics without the points' base columns, which drag_force does not read.

// Runs forward_kinematics and fills data.M, data.coriolis (C q_dot), data.F_gravity, data.F_drag, data.F_tip;
// data.C as well if with_C_matrix. No allocation.
void dynamics(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, RodData& data,
              bool with_C_matrix = false);

// Gravity (with buoyancy) and tip wrench only, at q (for statics; runs forward_kinematics). No allocation.
void static_forces(const RodModel& model, const Eigen::VectorXd& q, RodData& data);

// Quadratic drag F_drag(q, q_dot) (n_q) with the Jacobians already in data (forward_kinematics at q),
// for the velocity q_dot, and optionally its Jacobian dF_drag/dq_dot (n_q x n_q) and its potential
// P = int sum_i drag_i |v_i|^3 / 3 dX [W] (F_drag = -dP/dq_dot). No allocation.
void drag_force(const RodModel& model, RodData& data, const Eigen::VectorXd& q_dot, Eigen::VectorXd& F_drag,
                Eigen::MatrixXd* dF_dq_dot, double* potential = nullptr);

}  // namespace softloop::rod
