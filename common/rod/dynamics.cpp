#include "rod/dynamics.hpp"

#include "lie/adjoint.hpp"
#include "lie/exp.hpp"
#include "rod/kinematics.hpp"
#include "rod/point_loads.hpp"

namespace softloop::rod {

namespace {

// On piece j every point's Jacobian is J = [A J_b | E] with A = Ad^-1_h, h = exp(s xi_j^) the point's pose in
// the piece's base frame, J_b (6 x q_offset) the Jacobian of the piece's base and E (6 x n_q of the piece) its
// own columns (9). So a piece's share of sum_k w_k J_k^T W_k (generalized force of body wrenches W_k) is
//   own rows:  sum_k w_k E_k^T W_k,    base rows: J_b^T sum_k w_k A_k^T W_k
// (one product with J_b per piece, not per point), and of sum_k w_k J_k^T Mc_k J_k (14a)
//   own block: sum_k w_k E_k^T Mc_k E_k,   base-own block: J_b^T sum_k w_k A_k^T Mc_k E_k,
//   base block: J_b^T (sum_k w_k A_k^T Mc_k A_k) J_b.
using Matrix6Xs = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;      // (6 x n_q of a piece), on the stack
using Vector6s = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;        // (n_q of a piece), on the stack

// sum_k w_k J_k^T W_k over one piece's points, into F (n_q), with A_k^T W = coAd_h W.
struct PieceForce {
  Vector6s own;                           // sum_k w_k E_k^T W_k: the piece's own rows
  Vector6 base_wrench = Vector6::Zero();  // sum_k w_k A_k^T W_k, at the piece's base (q_offset > 0)
  bool has_base;
  explicit PieceForce(const Piece& piece) : own(Vector6s::Zero(piece.n_q)), has_base(piece.q_offset > 0) {}
  void add(const Matrix6Xs& E, const lie::Pose& h, double w, const Vector6& W) {
    own.noalias() += w * (E.transpose() * W);
    if (has_base) base_wrench += w * lie::coAd_apply<double>(h.topLeftCorner<3, 3>(), h.topRightCorner<3, 1>(), W);
  }
  // the same for a pure force W = [0; force]
  void add_force(const Matrix6Xs& E, const lie::Pose& h, double w, const Eigen::Vector3d& force) {
    own.noalias() += w * (E.bottomRows<3>().transpose() * force);
    if (has_base) {
      const Eigen::Vector3d R_force = h.topLeftCorner<3, 3>() * force;
      base_wrench.segment<3>(lie::kAngular) += w * lie::cross<double>(h.topRightCorner<3, 1>(), R_force);
      base_wrench.segment<3>(lie::kLinear) += w * R_force;
    }
  }
  // F += the own rows and J_b^T base_wrench, J_b: the Jacobian of the piece's base (the previous piece's tip;
  // read only if q_offset > 0)
  void finish(const Piece& piece, const Matrix6X& J_b, Eigen::VectorXd& F) const {
    F.segment(piece.q_offset, piece.n_q) += own;
    if (has_base) F.head(piece.q_offset).noalias() += J_b.leftCols(piece.q_offset).transpose() * base_wrench;
  }
};

// sum_k w_k J_k^T diag(S_k) J_k over one piece's points, into H (n_q x n_q): its own block and, above the
// diagonal, the base-own block; symmetrize_from_upper(H) completes H once every piece is in.
struct PieceQuadraticForm {
  lie::Matrix6d N = lie::Matrix6d::Zero();  // sum_k w_k A_k^T S_k A_k
  Matrix6Xs Y;                              // sum_k w_k A_k^T S_k E_k
  explicit PieceQuadraticForm(const Piece& piece) : Y(Matrix6Xs::Zero(6, piece.n_q)) {}
  void add(const Piece& piece, const Matrix6Xs& E, const lie::Pose& h, double w, const Vector6& S,
           Eigen::MatrixXd& H) {
    const int o = piece.q_offset, n_j = piece.n_q;
    const Matrix6Xs S_E = S.asDiagonal() * E;
    H.block(o, o, n_j, n_j).noalias() += w * (E.transpose() * S_E);
    if (o > 0) {
      const lie::Matrix6d A = lie::Ad_inv<double>(h);
      const lie::Matrix6d S_A = S.asDiagonal() * A;
      N.noalias() += w * (A.transpose() * S_A);
      Y.noalias() += w * (A.transpose() * S_E);
    }
  }
  // the same for S = [0; s] (a weight on the linear velocity only, as drag's): J_v = [C J_b | E_lin] with
  // C the linear rows of A
  void add_linear(const Piece& piece, const Matrix6Xs& E, const lie::Pose& h, double w, const Eigen::Vector3d& s,
                  Eigen::MatrixXd& H) {
    const int o = piece.q_offset, n_j = piece.n_q;
    const auto E_lin = E.bottomRows<3>();
    const Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 6> S_E = s.asDiagonal() * E_lin;
    H.block(o, o, n_j, n_j).noalias() += w * (E_lin.transpose() * S_E);
    if (o > 0) {
      const Eigen::Matrix<double, 3, 6> C = lie::Ad_inv_linear_rows<double>(h);
      const Eigen::Matrix<double, 3, 6> S_C = s.asDiagonal() * C;
      N.noalias() += w * (C.transpose() * S_C);
      Y.noalias() += w * (C.transpose() * S_E);
    }
  }
  // H += the base block J_b^T N J_b and the base-own block J_b^T Y; scratch: (6 x n_q) work
  void finish(const Piece& piece, const Matrix6X& J_b, Matrix6X& scratch, Eigen::MatrixXd& H) const {
    const int o = piece.q_offset;
    if (o == 0) return;
    scratch.leftCols(o).noalias() = N * J_b.leftCols(o);
    H.topLeftCorner(o, o).noalias() += J_b.leftCols(o).transpose() * scratch.leftCols(o);
    H.block(0, o, o, piece.n_q).noalias() += J_b.leftCols(o).transpose() * Y;
  }
};

// H = its upper triangle mirrored below the diagonal.
void symmetrize_from_upper(Eigen::MatrixXd& H) {
  for (Eigen::Index col = 0; col < H.cols(); ++col)
    for (Eigen::Index row = col + 1; row < H.rows(); ++row) H(row, col) = H(col, row);
}

void add_tip_wrench(const RodModel& model, RodData& data) {
  data.F_tip.setZero();
  if (model.tip_force.isZero(0.0) && model.tip_moment.isZero(0.0)) return;
  const FrameState& tip = data.ends.back();
  data.F_tip.noalias() = tip.J.transpose() * tip_wrench(model, tip.g.topLeftCorner<3, 3>());  // (14f) tip wrench
}

}  // namespace

void dynamics(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, RodData& data,
              bool with_C_matrix) {
  forward_kinematics(model, q, q_dot, data, with_C_matrix, false);  // the points' own columns suffice
  data.M.setZero();
  data.coriolis.setZero();
  data.F_gravity.setZero();
  data.F_drag.setZero();
  if (with_C_matrix) data.C.setZero();
  std::size_t k = 0;
  for (std::size_t j = 0; j < model.pieces.size(); ++j) {
    const Piece& piece = model.pieces[j];
    const int o = piece.q_offset, n_j = piece.n_q, c = o + n_j;
    PieceQuadraticForm mass(piece);
    PieceForce coriolis(piece), gravity(piece), drag(piece);
    for (const QuadraturePoint& qp : piece.points) {
      const FrameState& f = data.points[k++];
      const Matrix6Xs E = f.J.middleCols(o, n_j);
      mass.add(piece, E, f.h, qp.weight, qp.inertia, data.M);  // M += w J^T Mc J   (14a)
      // C q_dot += w J^T (Mc J_dot q_dot + coad_eta Mc eta)   (14b)
      const Vector6 mu = qp.inertia.cwiseProduct(f.eta);
      coriolis.add(E, f.h, qp.weight, qp.inertia.cwiseProduct(f.J_dot_q_dot) + lie::coad_apply<double>(f.eta, mu));
      // F += w J^T (gravity with buoyancy + drag), f_drag = [0; drag_density(v)]   (14f)
      gravity.add_force(E, f.h, qp.weight, gravity_force(model, qp, f.g.topLeftCorner<3, 3>()));
      drag.add_force(E, f.h, qp.weight, drag_density(qp, f.eta.segment<3>(lie::kLinear)));
      if (with_C_matrix) {
        // C += w J^T (Mc J_dot + Cc(eta) J),  Cc = 1/2 (coad_eta Mc + Mc ad_eta + coad_bar(Mc eta))
        const lie::Matrix6d Mc = qp.inertia.asDiagonal();
        const lie::Matrix6d Cc =
            0.5 * (lie::coad<double>(f.eta) * Mc + Mc * lie::ad<double>(f.eta) + lie::coad_bar<double>(mu));
        const auto J = f.J.leftCols(c);
        data.C.topLeftCorner(c, c) += qp.weight * J.transpose() * (Mc * f.J_dot.leftCols(c) + Cc * J);  // (14b)
      }
    }
    // the base rows and columns through the Jacobian of the piece's base
    const Matrix6X& J_b = o > 0 ? data.ends[j - 1].J : data.scratch;
    mass.finish(piece, J_b, data.scratch, data.M);  // (14a)
    coriolis.finish(piece, J_b, data.coriolis);
    gravity.finish(piece, J_b, data.F_gravity);
    drag.finish(piece, J_b, data.F_drag);
  }
  symmetrize_from_upper(data.M);
  add_tip_wrench(model, data);
}

void static_forces(const RodModel& model, const Eigen::VectorXd& q, RodData& data) {
  forward_kinematics(model, q, data.zeros, data, false, false);  // the points' own columns suffice
  data.F_gravity.setZero();
  std::size_t k = 0;
  for (std::size_t j = 0; j < model.pieces.size(); ++j) {
    const Piece& piece = model.pieces[j];
    PieceForce gravity(piece);
    for (const QuadraturePoint& qp : piece.points) {
      const FrameState& f = data.points[k++];
      const Matrix6Xs E = f.J.middleCols(piece.q_offset, piece.n_q);
      gravity.add_force(E, f.h, qp.weight, gravity_force(model, qp, f.g.topLeftCorner<3, 3>()));  // (14f)
    }
    gravity.finish(piece, piece.q_offset > 0 ? data.ends[j - 1].J : data.scratch, data.F_gravity);
  }
  add_tip_wrench(model, data);
}

void drag_force(const RodModel& model, RodData& data, const Eigen::VectorXd& q_dot, Eigen::VectorXd& F_drag,
                Eigen::MatrixXd* dF_dq_dot, double* potential) {
  require_sized(model, data);
  F_drag.setZero();
  if (dF_dq_dot) dF_dq_dot->setZero();
  if (potential) *potential = 0.0;
  if (model.water.rho_w == 0.0) return;
  std::size_t k = 0;
  for (std::size_t j = 0; j < model.pieces.size(); ++j) {
    const Piece& piece = model.pieces[j];
    const int o = piece.q_offset, n_j = piece.n_q;
    const Matrix6X& J_b = o > 0 ? data.ends[j - 1].J : data.scratch;
    // the twist of the piece's base for q_dot: J_b q_dot
    Vector6 eta_b = Vector6::Zero();
    if (o > 0) eta_b.noalias() = J_b.leftCols(o) * q_dot.head(o);
    const Vector6s q_dot_j = q_dot.segment(o, n_j);
    PieceForce drag(piece);
    PieceQuadraticForm slope_form(piece);
    for (const QuadraturePoint& qp : piece.points) {
      const FrameState& f = data.points[k++];
      const Matrix6Xs E = f.J.middleCols(o, n_j);
      // v = J_v q_dot = (Ad^-1_h J_b q_dot + E q_dot_j)_linear   (9)
      Eigen::Vector3d v = E.bottomRows<3>() * q_dot_j;
      if (o > 0)
        v += lie::Ad_inv_apply<double>(f.h.topLeftCorner<3, 3>(), f.h.topRightCorner<3, 1>(), eta_b)
                 .segment<3>(lie::kLinear);
      // f = -drag_i |v_i| v_i,  df/dv = -diag(2 drag_i |v_i|)
      drag.add_force(E, f.h, qp.weight, drag_density(qp, v));  // (14f) drag
      if (potential) *potential += qp.weight * (qp.drag.array() * v.array().abs().cube()).sum() / 3.0;
      if (dF_dq_dot) {
        slope_form.add_linear(piece, E, f.h, qp.weight, drag_slope(qp, v), *dF_dq_dot);  // d(14f)/dq_dot
      }
    }
    drag.finish(piece, J_b, F_drag);
    if (dF_dq_dot) slope_form.finish(piece, J_b, data.scratch, *dF_dq_dot);
  }
  if (dF_dq_dot) symmetrize_from_upper(*dF_dq_dot);
}

}  // namespace softloop::rod
