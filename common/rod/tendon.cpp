#include "rod/tendon.hpp"

#include "rod/kinematics.hpp"

namespace softloop::rod {

Eigen::Vector3d cable_tangent(TendonModel form, const Vector6& xi, const Eigen::Vector3d& d) {
  if (form == TendonModel::linearized) return Eigen::Vector3d::UnitX();
  // t = normalize(nu + k x d)   (d' = 0: constant offset)
  const Eigen::Vector3d k = xi.segment<3>(lie::kAngular);
  const Eigen::Vector3d nu = xi.segment<3>(lie::kLinear);
  const Eigen::Vector3d t = nu + k.cross(d);
  const double n = t.norm();
  return n > 0.0 ? Eigen::Vector3d(t / n) : Eigen::Vector3d::UnitX();
}

void tendon_forces(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& tension,
                   Eigen::VectorXd& tau) {
  tau.setZero();
  for (const Piece& piece : model.pieces) {
    if (piece.tendons.empty()) continue;
    const Vector6 xi = piece_strain(piece, q);
    Vector6 wrench = Vector6::Zero();
    for (int i : piece.tendons) {
      const Tendon& tendon = model.tendon(i);
      const Eigen::Vector3d t = cable_tangent(model.tendon_model, xi, tendon.d);
      // L_j T [t x d; -t]   (14e)
      wrench.segment<3>(lie::kAngular) += tension(i) * piece.length * t.cross(tendon.d);
      wrench.segment<3>(lie::kLinear) -= tension(i) * piece.length * t;
    }
    add_piece_rows(piece, wrench, tau);
  }
}

void tendon_jacobian(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& tension,
                     Eigen::MatrixXd& dtau_dq) {
  dtau_dq.setZero();
  if (model.tendon_model == TendonModel::linearized) return;  // t = e1: tau is constant
  for (const Piece& piece : model.pieces) {
    if (piece.tendons.empty()) continue;
    const Vector6 xi = piece_strain(piece, q);
    const Eigen::Vector3d k = xi.segment<3>(lie::kAngular), nu = xi.segment<3>(lie::kLinear);
    lie::Matrix6d d_wrench = lie::Matrix6d::Zero();  // d[L T (t x d); -L T t] / d xi
    for (int i : piece.tendons) {
      const Tendon& tendon = model.tendon(i);
      // a = nu + k x d, t = a / |a|:  dt/dxi = (I - t t^T) / |a| [-d~, I]
      const Eigen::Vector3d a = nu + k.cross(tendon.d);
      const double norm = a.norm();
      if (norm == 0.0) continue;
      const Eigen::Vector3d t = a / norm;
      Eigen::Matrix<double, 3, 6> dt;
      const Eigen::Matrix3d P = (Eigen::Matrix3d::Identity() - t * t.transpose()) / norm;
      dt.leftCols<3>() = -P * lie::skew<double>(tendon.d);
      dt.rightCols<3>() = P;
      const double LT = tension(i) * piece.length;
      d_wrench.middleRows<3>(lie::kAngular) -= LT * lie::skew<double>(tendon.d) * dt;  // d(t x d) = -d~ dt
      d_wrench.middleRows<3>(lie::kLinear) -= LT * dt;
    }
    add_piece_block(piece, d_wrench, dtau_dq);
  }
}

}  // namespace softloop::rod
