#include "rod/recursive_forces.hpp"

#include "lie/adjoint.hpp"
#include "lie/exp.hpp"
#include "rod/kinematics.hpp"
#include "rod/point_loads.hpp"

namespace softloop::rod {

RecursiveForceData::RecursiveForceData(const RodModel& model)
    : beta(model.pieces.size(), Vector6::Zero()),
      h_end(model.pieces.size(), lie::Pose::Identity()),
      xi(model.pieces.size(), Vector6::Zero()),
      c_end(model.pieces.size()) {}

void recursive_forces(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot,
                      RecursiveForceData& work, Eigen::VectorXd& Q) {
  Q.setZero();
  const bool water = model.water.rho_w != 0.0;
  Eigen::Matrix3d R_b = model.base.topLeftCorner<3, 3>();  // the piece's base, world frame
  Vector6 eta_b = Vector6::Zero();                          // ... its body velocity
  for (std::size_t j = 0; j < model.pieces.size(); ++j) {
    const Piece& piece = model.pieces[j];
    const Vector6 xi = piece_strain(piece, q);
    const Vector6 xi_dot = water ? piece_strain_rate(piece, q_dot) : Vector6::Zero();
    Vector6 own = Vector6::Zero(), beta = Vector6::Zero();
    for (const QuadraturePoint& qp : piece.points) {
      const double s = qp.X;
      const Vector6 Gamma = s * xi;
      const lie::ExpMap<double> m = lie::exp_map<double>(Gamma);
      // W = [0; gravity with buoyancy + drag]   (14f)
      Vector6 W = Vector6::Zero();
      W.segment<3>(lie::kLinear) = gravity_force(model, qp, Eigen::Matrix3d(R_b * m.R));
      if (water) {
        const Vector6 eta = lie::Ad_inv_apply<double>(m.R, m.u, eta_b) +
                            s * lie::T_apply<double>(m.c, Vector6(-Gamma), xi_dot);  // (9)
        W.segment<3>(lie::kLinear) += drag_density(qp, eta.segment<3>(lie::kLinear));
      }
      own += (qp.weight * s) * lie::T_transpose_apply<double>(m.c, Vector6(-Gamma), W);  // E^T W (c even in Gamma)
      if (j > 0) beta += qp.weight * lie::coAd_apply<double>(m.R, m.u, W);
    }
    add_piece_rows(piece, own, Q);
    const Vector6 Gamma = piece.length * xi;
    const lie::ExpMap<double> m = lie::exp_map<double>(Gamma);
    work.beta[j] = beta;
    work.xi[j] = xi;
    work.c_end[j] = m.c;
    work.h_end[j].topLeftCorner<3, 3>() = m.R;
    work.h_end[j].topRightCorner<3, 1>() = m.u;
    if (water)
      eta_b = lie::Ad_inv_apply<double>(m.R, m.u, eta_b) + piece.length * lie::T_apply<double>(m.c, Vector6(-Gamma), xi_dot);
    R_b = R_b * m.R;
  }
  // backwards: the wrench at each piece's end, from the tip wrench W_tip = [R^T m_tip; R^T f_tip]   (14f)
  Vector6 Wbar = tip_wrench(model, R_b);
  for (std::size_t j = model.pieces.size(); j-- > 0;) {
    const Piece& piece = model.pieces[j];
    add_piece_rows(piece, piece.length * lie::T_transpose_apply<double>(work.c_end[j], Vector6(-piece.length * work.xi[j]), Wbar),
                 Q);
    const lie::Pose& h = work.h_end[j];
    Wbar = work.beta[j] + lie::coAd_apply<double>(Eigen::Matrix3d(h.topLeftCorner<3, 3>()),
                                                  Eigen::Vector3d(h.topRightCorner<3, 1>()), Wbar);
  }
}

}  // namespace softloop::rod
