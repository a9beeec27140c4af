#include "rod/force_jacobian.hpp"

#include "lie/adjoint.hpp"
#include "lie/exp.hpp"
#include "rod/kinematics.hpp"
#include "rod/point_loads.hpp"

namespace softloop::rod {

namespace {

using Matrix6Xs = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;              // (6 x n_q of a piece)
using Matrix3Xs = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 6>;              // (3 x n_q of a piece)
using MatrixX6s = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 6, 6>;              // (n_q of a piece x 6)
using Matrix36 = Eigen::Matrix<double, 3, 6>;
using Vector6s = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;                 // (n_q of a piece)

// The piece's own strain columns of a 6 x 6 derivative in xi: D[:, B] (6 x n_q of the piece; D itself when the
// piece has all six strains).
Matrix6Xs strain_columns(const Piece& piece, const lie::Matrix6d& D) {
  if (piece.n_q == 6) return D;  // strain_index = 0..5 (ascending)
  Matrix6Xs out(6, piece.n_q);
  for (int c = 0; c < piece.n_q; ++c) out.col(c) = D.col(piece.strain_index[static_cast<std::size_t>(c)]);
  return out;
}

// dQ[own, own] += B^T (-s^2 d(T(Gamma)^T mu)/dGamma) B at Gamma = -s xi: the own columns E = s T(-s xi) B move
// against the wrench mu they carry (a point's w W, or the distal wrench at the piece's end).
void add_own_column_motion(const Piece& piece, const lie::TangentCoefficients& tc, const Vector6& Gamma, double s,
                           const Vector6& mu, Eigen::MatrixXd& dQ) {
  add_piece_block(piece, lie::Matrix6d(-(s * s) * lie::T_transpose_apply_derivative(tc, Gamma, mu)), dQ);
}

// Ad^-1_h X for the 6 x o matrix X, h = [R u; 0 1]: [R^T X_a; R^T (X_l - u~ X_a)]
void transport(const Eigen::Matrix3d& R, const Eigen::Vector3d& u, const Matrix6X& X, int o, Matrix6X& out) {
  const Eigen::Matrix3d Rt = R.transpose();
  out.topRows<3>().leftCols(o).noalias() = Rt * X.topRows<3>().leftCols(o);
  out.bottomRows<3>().leftCols(o).noalias() = Rt * X.bottomRows<3>().leftCols(o);
  out.bottomRows<3>().leftCols(o).noalias() -= (Rt * lie::skew<double>(u)) * X.topRows<3>().leftCols(o);
}

// The velocity's own columns at arc length s on a piece: ad_{Ad^-1_h eta_b} E - s^2 d(T(Gamma) xi_dot)/dGamma B.
Matrix6Xs velocity_own_columns(const Piece& piece, const lie::TangentCoefficients& tc, const Vector6& Gamma,
                               double s, const Vector6& xi_dot, const Vector6& eta_base_here, const Matrix6Xs& E) {
  Matrix6Xs V = strain_columns(piece, lie::Matrix6d(-(s * s) * lie::T_apply_derivative(tc, Gamma, xi_dot)));
  if (piece.q_offset > 0) V.noalias() += lie::ad<double>(eta_base_here) * E;  // the fixed base does not move
  return V;
}

}  // namespace

ForceJacobianData::ForceJacobianData(const RodModel& model)
    : V_ends(model.pieces.size(), Matrix6X::Zero(6, model.n_q())),
      beta(model.pieces.size(), Vector6::Zero()),
      xi(model.pieces.size(), Vector6::Zero()),
      end_coefficients(model.pieces.size()),
      work(Matrix6X::Zero(6, model.n_q())) {}

void force_jacobian(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, RodData& data,
                    ForceJacobianData& work, Eigen::VectorXd& Q, Eigen::MatrixXd& dQ, Eigen::MatrixXd& dQ_dv) {
  require_sized(model, data);
  Q.setZero();
  dQ.setZero();
  dQ_dv.setZero();
  const bool water = model.water.rho_w != 0.0;
  std::size_t k = 0;
  Vector6 eta_b = Vector6::Zero();  // the body velocity of the piece's base (the fixed base for the first piece)
  for (std::size_t j = 0; j < model.pieces.size(); ++j) {
    const Piece& piece = model.pieces[j];
    const int o = piece.q_offset, n_j = piece.n_q;
    const Vector6 xi = piece_strain(piece, q), xi_dot = piece_strain_rate(piece, q_dot);
    const Vector6s z_j = q_dot.segment(o, n_j);
    // the piece's base: the previous piece's end (J_b, V_b read for columns [0, o) only)
    const Matrix6X& J_b = o > 0 ? data.ends[j - 1].J : data.scratch;
    const Matrix6X& V_b = o > 0 ? work.V_ends[j - 1] : data.scratch;
    // per piece, through J_b and V_b:
    lie::Matrix6d N_gravity = lie::Matrix6d::Zero();  // sum w C^T P         (base x base, on J_b)
    lie::Matrix6d N_drag = lie::Matrix6d::Zero();     // sum w C^T S C       (base x base, on V_b)
    Matrix6Xs Y = Matrix6Xs::Zero(6, n_j);            // base x own, before J_b^T
    MatrixX6s Z_gravity = MatrixX6s::Zero(n_j, 6);    // own x base, on J_b
    MatrixX6s Z_drag = MatrixX6s::Zero(n_j, 6);       // own x base, on V_b
    Vector6 beta = Vector6::Zero();
    auto own = dQ.block(o, o, n_j, n_j);
    auto own_dv = dQ_dv.block(o, o, n_j, n_j);
    for (const QuadraturePoint& qp : piece.points) {
      const FrameState& f = data.points[k++];
      const double s = qp.X, w = qp.weight;
      const Eigen::Matrix3d R = f.h.topLeftCorner<3, 3>();
      const Eigen::Vector3d u = f.h.topRightCorner<3, 1>();
      const Matrix6Xs E = f.J.middleCols(o, n_j);
      const Vector6 Gamma = -s * xi;
      const lie::TangentCoefficients tc = lie::tangent_coefficients_with_slopes(Gamma);
      // W = [0; gravity + drag], d W_lin = P3 J_ang dq + S3 (V dq)_lin
      const Eigen::Vector3d gravity = gravity_force(model, qp, f.g.topLeftCorner<3, 3>());
      Vector6 W = Vector6::Zero();
      W.segment<3>(lie::kLinear) = gravity;
      const Eigen::Matrix3d P3 = lie::skew<double>(gravity);
      Matrix3Xs Y_own = P3 * E.topRows<3>();
      Eigen::Vector3d slope = Eigen::Vector3d::Zero();  // df/dv, diagonal
      if (water) {
        // eta = Ad^-1_h eta_b + E q_dot_j   (9), and its own columns in q
        const Vector6 eta_base_here = lie::Ad_inv_apply<double>(R, u, eta_b);
        const Eigen::Vector3d v = (eta_base_here + E * z_j).segment<3>(lie::kLinear);
        slope = drag_slope(qp, v);
        W.segment<3>(lie::kLinear) += drag_density(qp, v);  // (14f)
        const Matrix6Xs V_own = velocity_own_columns(piece, tc, Gamma, s, xi_dot, eta_base_here, E);
        Y_own += slope.asDiagonal() * V_own.bottomRows<3>();
        own_dv.noalias() += w * (E.bottomRows<3>().transpose() * (slope.asDiagonal() * E.bottomRows<3>()));
      }
      own.noalias() += w * (E.bottomRows<3>().transpose() * Y_own);
      Q.segment(o, n_j).noalias() += w * (E.bottomRows<3>().transpose() * W.segment<3>(lie::kLinear));
      add_own_column_motion(piece, tc, Gamma, s, Vector6(w * W), dQ);
      if (o > 0) {
        // In the piece's base axes a force x at the point is the wrench C^T x = [u~ R x; R x], C = [-R^T u~, R^T]
        // the linear rows of Ad^-1_h (lie::Ad_inv_linear_rows); with G = (R gravity)~ = R P3 R^T:
        //   gravity, d W_lin = P3 R^T J_b,ang on the base columns:  C^T P3 R^T = [u~ G; G],  E_lin^T P3 R^T = -(G R E_lin)^T
        //   the base columns turn with this piece's coordinates, Ad^-1_h^T coad_bar(W) E = [X_a + u~ X_l; X_l],
        //   X = -(R f)~ R [E_lin; E_ang]
        const Eigen::Matrix3d u_skew = lie::skew<double>(u);
        const Eigen::Matrix3d G = lie::skew<double>(Eigen::Vector3d(R * gravity));
        const Eigen::Matrix3d F = lie::skew<double>(Eigen::Vector3d(R * W.segment<3>(lie::kLinear)));
        const Matrix3Xs E_ang_b = R * E.topRows<3>(), E_lin_b = R * E.bottomRows<3>();
        N_gravity.block<3, 3>(lie::kAngular, lie::kAngular).noalias() += w * (u_skew * G);
        N_gravity.block<3, 3>(lie::kLinear, lie::kAngular) += w * G;
        Z_gravity.leftCols<3>().noalias() -= w * (G * E_lin_b).transpose();
        const Matrix3Xs linear = R * Y_own - F * E_ang_b;  // R Y_own + X_l
        Y.topRows<3>().noalias() += w * (u_skew * linear - F * E_lin_b);
        Y.bottomRows<3>() += w * linear;
        if (water) {
          const Matrix36 C = lie::Ad_inv_linear_rows<double>(f.h);
          const Matrix36 SC = slope.asDiagonal() * C;
          N_drag.noalias() += w * (C.transpose() * SC);
          Z_drag.noalias() += w * (E.bottomRows<3>().transpose() * SC);
        }
        beta += w * lie::coAd_apply<double>(R, u, W);
      }
    }
    work.beta[j] = beta;
    work.xi[j] = xi;
    work.end_coefficients[j] = lie::tangent_coefficients_with_slopes(Vector6(-piece.length * xi));
    if (water && j + 1 < model.pieces.size()) {
      // the piece's end: eta and d eta / dq = [Ad^-1_h V_b | own columns], the next piece's eta_b and V_b
      const FrameState& end = data.ends[j];
      const Eigen::Matrix3d R = end.h.topLeftCorner<3, 3>();
      const Eigen::Vector3d u = end.h.topRightCorner<3, 1>();
      Matrix6X& V_end = work.V_ends[j];
      if (o > 0) transport(R, u, V_b, o, V_end);
      const Vector6 Gamma = -piece.length * xi;
      const Matrix6Xs E = end.J.middleCols(o, n_j);
      const Vector6 eta_base_here = lie::Ad_inv_apply<double>(R, u, eta_b);
      V_end.middleCols(o, n_j) =
          velocity_own_columns(piece, work.end_coefficients[j], Gamma, piece.length, xi_dot, eta_base_here, E);
      eta_b = eta_base_here + E * z_j;
    }
    if (o > 0) {
      const auto Jb = J_b.leftCols(o);
      work.work.leftCols(o).noalias() = N_gravity * Jb;
      if (water) work.work.leftCols(o).noalias() += N_drag * V_b.leftCols(o);
      dQ.topLeftCorner(o, o).noalias() += Jb.transpose() * work.work.leftCols(o);
      dQ.block(0, o, o, n_j).noalias() += Jb.transpose() * Y;
      dQ.block(o, 0, n_j, o).noalias() += Z_gravity * Jb;
      Q.head(o).noalias() += Jb.transpose() * beta;
      if (water) {
        dQ.block(o, 0, n_j, o).noalias() += Z_drag * V_b.leftCols(o);
        // dQ/dq_dot = sum w J_v^T S J_v, J_v = [C J_b | E_lin]
        work.work.leftCols(o).noalias() = N_drag * Jb;
        dQ_dv.topLeftCorner(o, o).noalias() += Jb.transpose() * work.work.leftCols(o);
        dQ_dv.block(o, 0, n_j, o).noalias() += Z_drag * Jb;
        dQ_dv.block(0, o, o, n_j).noalias() += Jb.transpose() * Z_drag.transpose();
      }
    }
  }
  // the tip wrench W = [R^T m; R^T f]: d W = [(R^T m)~; (R^T f)~] J_ang dq
  const FrameState& tip = data.ends.back();
  Vector6 W_tip = Vector6::Zero();
  if (!model.tip_force.isZero(0.0) || !model.tip_moment.isZero(0.0)) {
    W_tip = tip_wrench(model, tip.g.topLeftCorner<3, 3>());
    lie::Matrix6d G = lie::Matrix6d::Zero();
    G.block<3, 3>(lie::kAngular, lie::kAngular) = lie::skew<double>(W_tip.segment<3>(lie::kAngular));
    G.block<3, 3>(lie::kLinear, lie::kAngular) = lie::skew<double>(W_tip.segment<3>(lie::kLinear));
    work.work.noalias() = G * tip.J;
    dQ.noalias() += tip.J.transpose() * work.work;
    Q.noalias() += tip.J.transpose() * W_tip;
  }
  // Backwards, with the distal wrench at each piece's end (Wbar_last = W_tip,
  // Wbar_{j-1} = beta_j + coAd_{h_end_j} Wbar_j):
  //  - the piece's own end columns move against it: -L^2 d(T(Gamma)^T Wbar_j)/dGamma;
  //  - the proximal columns turn with the piece's coordinates against it: J_end[:, <o]^T coad_bar(Wbar_j) E_end
  //    (the loads on the piece itself did so through Y above).
  Vector6 Wbar = W_tip;
  for (std::size_t j = model.pieces.size(); j-- > 0;) {
    const Piece& piece = model.pieces[j];
    const int o = piece.q_offset, n_j = piece.n_q;
    const FrameState& end = data.ends[j];
    add_own_column_motion(piece, work.end_coefficients[j], Vector6(-piece.length * work.xi[j]), piece.length, Wbar, dQ);
    if (o > 0) {
      const Matrix6Xs L_E = lie::coad_bar<double>(Wbar) * end.J.middleCols(o, n_j);
      dQ.block(0, o, o, n_j).noalias() += end.J.leftCols(o).transpose() * L_E;
    }
    Wbar = work.beta[j] + lie::coAd_apply<double>(Eigen::Matrix3d(end.h.topLeftCorner<3, 3>()),
                                                  Eigen::Vector3d(end.h.topRightCorner<3, 1>()), Wbar);
  }
}

}  // namespace softloop::rod
