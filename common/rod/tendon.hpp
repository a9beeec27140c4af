#pragma once
// Tendon actuation tau(q) (seed paper eq. 14e; SoRoSim's cable model).
//
// A tendon at constant offset d in the cross-section runs along p_t = r + R d; on a PCS piece its tangent in
// the body frame is constant, t = normalize(nu + k x d) (exact form) or t = e1 (linearized form, the authors'
// code). Its tension T >= 0 pulls the piece toward the tendon:
//   tau_j = T L_j B_j^T [t x d; -t]
// summed over every piece of the sections it runs through. The exact form is the gradient of -T times
// the cable length, so it is conservative; with t = e1 it is constant.

#include "rod/model.hpp"

#include <Eigen/Core>

namespace softloop::rod {

// tau += generalized forces of tensions (n_tendons) [N]; tau (n_q) is overwritten. No allocation.
void tendon_forces(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& tension,
                   Eigen::VectorXd& tau);

// dtau/dq (n_q x n_q, block-diagonal by piece: tau_j depends on xi_j only) at q; overwritten. No allocation.
void tendon_jacobian(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& tension,
                     Eigen::MatrixXd& dtau_dq);

// Unit cable tangent in the body frame on a piece with strain xi, for the given model's tendon form.
Eigen::Vector3d cable_tangent(TendonModel form, const Vector6& xi, const Eigen::Vector3d& d);

}  // namespace softloop::rod
