#pragma once
// The generalized forces of body wrenches (seed paper eq. 14f) without Jacobians, by the chain's recursion:
//   Q(q, q_dot) = F_gravity(q) + F_tip(q) + F_drag(q, q_dot) = sum_p w_p J_p^T W_p + J_L^T W_tip.
// With J_p = [Ad^-1_h J_b | E_p], E_p = s T(-s xi) B (rod/kinematics.hpp), J_p^T W = [J_b^T coAd_h W; E_p^T W], so
//   forward, piece by piece:  g = g_b h,  h = exp(s xi^),  eta = Ad^-1_h eta_b + s T(-s xi) xi_dot     (9)
//   backward, the wrench at each piece's end:  Wbar_last = W_tip,  Wbar_{j-1} = beta_j + coAd_{h_end_j} Wbar_j,
//     beta_j = sum_{p in j} w_p coAd_{h_p} W_p
//   Q_j = B_j^T (sum_{p in j} w_p s_p T(-s_p xi_j)^T W_p + L_j T(-L_j xi_j)^T Wbar_j).
// Vector operations only, O(points): what the first-order residual (eq. 3) evaluates at every stage, where
// static_forces + drag_force (rod/dynamics.hpp) would build every point's Jacobian. The two agree to rounding
// (tests/unit/rod/recursive_forces_test.cpp).

#include "rod/model.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace softloop::rod {

// Scratch for recursive_forces, sized once for a model.
struct RecursiveForceData {
  explicit RecursiveForceData(const RodModel& model);
  std::vector<Vector6> beta;          // (pieces) the piece's point wrenches at its base
  std::vector<lie::Pose> h_end;       // (pieces) each piece's end in its base frame
  std::vector<Vector6> xi;            // (pieces) each piece's strain
  std::vector<std::array<double, 4>> c_end;  // (pieces) the tangent coefficients at each piece's end
};

// Q (n_q) = F_gravity + F_tip + F_drag at (q, q_dot). No allocation.
void recursive_forces(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot,
                      RecursiveForceData& work, Eigen::VectorXd& Q);

}  // namespace softloop::rod
