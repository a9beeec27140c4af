#pragma once
// The analytic Jacobian in q of the generalized forces of body wrenches (seed paper eq. 14f),
//   Q(q, q_dot) = F_gravity(q) + F_tip(q) + F_drag(q, q_dot) = sum_p w_p J_p^T W_p + J_L^T W_tip,
// what a Rosenbrock method needs for the first-order residual (eq. 3) instead of n residuals of differences
// (with Q itself and dQ/dq_dot = dF_drag/dq_dot from the same pass).
//   dQ/dq [k, m] = sum_p w_p (d_m J_p[:, k] . W_p + J_p[:, k] . d_m W_p)
// On a serial PCS chain, for coordinate k of piece i and m of piece j (point p on piece P >= i, j):
//   - the Jacobian moves (W fixed): d_m J_p[:, k] = ad_{J_k} J_m for i < j (a proximal column turns with the
//     distal coordinates), 0 for i > j, so its share is J_k^T coad_bar(W_p) J_m; for i = j it is the derivative of
//     the piece's own columns E = s T(-s xi) B against the wrench they carry: -s^2 d(T(Gamma)^T mu)/dGamma at
//     Gamma = -s xi (lie/tangent_derivative.hpp), mu = w_p W_p at the piece's points and the distal wrench
//     Wbar_j at its end;
//   - the wrench moves: the body rotation by d R = R (J_ang dq)~, so gravity and the tip wrench give
//     d(R^T f) = (R^T f)~ J_ang; the drag f(v) = -c |v| v through v = eta_lin with
//     d eta_p/dq = V_p = [Ad^-1_h V_b | ad_{Ad^-1_h eta_b} E - s^2 d(T(Gamma) xi_dot)/dGamma B]   (V_b at the
//     piece's base, the previous piece's end: the same recursion as J = [Ad^-1_h J_b | E]).
// Every piece's share is folded through J_b and V_b once per piece, as dynamics() folds M.

#include "lie/tangent_derivative.hpp"
#include "rod/data.hpp"
#include "rod/model.hpp"

#include <Eigen/Core>

#include <vector>

namespace softloop::rod {

// Scratch for force_jacobian, sized once for a model (as RodData).
struct ForceJacobianData {
  explicit ForceJacobianData(const RodModel& model);
  std::vector<Matrix6X> V_ends;  // (pieces) d eta / dq at each piece's end (6 x n_q)
  std::vector<Vector6> beta;     // (pieces) sum_p w_p coAd_h W_p over the piece's points: at the piece's base
  std::vector<Vector6> xi;       // (pieces) each piece's strain
  std::vector<lie::TangentCoefficients> end_coefficients;  // (pieces) c_i and c_i' at each piece's end
  Matrix6X work;                 // (6 x n_q)
};

// At (q, q_dot), with data holding forward_kinematics at q (at any velocity, the points' own columns at least:
// what static_forces leaves): Q (n_q), dQ_dq = dQ/dq and dQ_dq_dot = dQ/dq_dot = dF_drag/dq_dot (n_q x n_q). No
// allocation.
void force_jacobian(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, RodData& data,
                    ForceJacobianData& work, Eigen::VectorXd& Q, Eigen::MatrixXd& dQ_dq, Eigen::MatrixXd& dQ_dq_dot);

}  // namespace softloop::rod
