#include "rod/kinematics.hpp"

#include "lie/adjoint.hpp"
#include "lie/exp.hpp"

#include <algorithm>
#include <complex>

namespace softloop::rod {

namespace {

using cd = std::complex<double>;
// Complex step: Im f(q + i h q_dot) / h = df/dq . q_dot to rounding for any h this small.
constexpr double kComplexStep = 1e-20;

// J(s) = Ad^-1_h (J_b + s T(Gamma) B) = [Ad^-1_h J_b | s T(-Gamma) B],  h = exp(Gamma) = [R u; 0 1]   (9)
// (Ad^-1_h = e^{-ad_Gamma}, so Ad^-1_h T(Gamma) = int_0^1 e^{(t-1) ad_Gamma} dt = T(-Gamma)).
// Columns [0, q_offset) from the base's Jacobian J_b, Ad^-1_h J_b = [R^T Ja; R^T (Jl - u~ Ja)], all at once
// (only if base_columns); the columns of this piece are the strain columns of s T(-Gamma). J_b has zero
// columns from q_offset on. S = double for J, std::complex<double> for the complex-step J_dot.
template <class S, class MatIn, class MatOut>
void propagate_jacobian(const lie::Matrix3<S>& R, const lie::Vector3<S>& u, const lie::Matrix6<S>& T_neg, double s,
                        const Piece& piece, const MatIn& J_b, MatOut& J, bool base_columns) {
  if (piece.q_offset > 0 && base_columns) {
    const lie::Matrix3<S> Rt = R.transpose();
    const auto Ja = J_b.template topRows<3>().leftCols(piece.q_offset);
    const auto Jl = J_b.template bottomRows<3>().leftCols(piece.q_offset);
    J.template topRows<3>().leftCols(piece.q_offset).noalias() = Rt * Ja;
    J.template bottomRows<3>().leftCols(piece.q_offset).noalias() = Rt * Jl;
    J.template bottomRows<3>().leftCols(piece.q_offset).noalias() -= (Rt * lie::skew<S>(u)) * Ja;
  }
  for (int c = 0; c < piece.n_q; ++c)
    J.col(piece.q_offset + c) = s * T_neg.col(piece.strain_index[static_cast<std::size_t>(c)]);
}

struct PieceBase {
  lie::Pose g;
  Vector6 eta = Vector6::Zero();          // body velocity
  Vector6 J_dot_q_dot = Vector6::Zero();  // J_dot q_dot
};

// One cross-section at arc length s on a piece whose base is `base` (Jacobian J_b, complex J_bc if the full
// J_dot is wanted). With Gamma = s xi, Gamma_dot = s xi_dot, h = exp(Gamma):
//   eta(s) = Ad^-1_h eta_b + zeta,   zeta = Ad^-1_h T(Gamma) Gamma_dot = T(-Gamma) Gamma_dot
//   J_dot q_dot (s) = Ad^-1_h (J_dot_b q_dot + T_dot Gamma_dot) - ad_zeta eta(s)
// (d/dt Ad^-1_h = -ad_zeta Ad^-1_h with zeta = h^-1 h_dot), at q_ddot = 0. base_columns: J's columns
// [0, q_offset) too (else only this piece's own columns are written).
void evaluate_frame(const Piece& piece, const Vector6& xi, const Vector6& xi_dot, double s, const PieceBase& base,
                    const Matrix6X& J_b, const Matrix6Xc* J_bc, FrameState& out, Matrix6Xc* Jc_out,
                    bool base_columns) {
  const Vector6 Gamma = s * xi, Gamma_dot = s * xi_dot;
  // at rest (statics, the first-order model's kinematics): no velocity terms to propagate
  const bool at_rest = Gamma_dot.isZero(0.0) && base.eta.isZero(0.0) && base.J_dot_q_dot.isZero(0.0);
  std::array<double, 4> c_dot{};  // the rates of the tangent coefficients (moving only)
  const lie::ExpMap<double> m = at_rest ? lie::exp_map<double>(Gamma) : lie::exp_map(Gamma, Gamma_dot, c_dot);
  // g(s) = g_b exp(s xi^)   (9)
  out.g.setIdentity();
  out.g.topLeftCorner<3, 3>() = base.g.topLeftCorner<3, 3>() * m.R;
  out.g.topRightCorner<3, 1>() = base.g.topLeftCorner<3, 3>() * m.u + base.g.topRightCorner<3, 1>();
  out.h.topLeftCorner<3, 3>() = m.R;
  out.h.topRightCorner<3, 1>() = m.u;
  const lie::Matrix6d T_neg = lie::T_matrix(m.c, Vector6(-Gamma));  // T(-Gamma): the coefficients are even
  propagate_jacobian<double>(m.R, m.u, T_neg, s, piece, J_b, out.J, base_columns);  // (9) eta = J q_dot
  if (at_rest) {
    out.eta.setZero();
    out.J_dot_q_dot.setZero();
  } else {
    const Vector6 zeta = T_neg * Gamma_dot;
    out.eta = lie::Ad_inv_apply<double>(m.R, m.u, base.eta) + zeta;
    const Vector6 T_dot_Gamma_dot = lie::T_dot_apply(m.c, c_dot, Gamma, Gamma_dot);
    out.J_dot_q_dot = lie::Ad_inv_apply<double>(m.R, m.u, Vector6(base.J_dot_q_dot + T_dot_Gamma_dot)) -
                      lie::ad_apply<double>(zeta, out.eta);  // (10) J_dot q_dot
  }

  if (J_bc != nullptr && Jc_out != nullptr) {
    // the full J_dot = dJ/dq . q_dot by complex step (tests and the C matrix only)
    const lie::Vector6<cd> Gamma_c = Gamma.cast<cd>() + cd(0.0, kComplexStep) * Gamma_dot.cast<cd>();
    const lie::ExpMap<cd> mc = lie::exp_map<cd>(Gamma_c);
    propagate_jacobian<cd>(mc.R, mc.u, lie::T_matrix<cd>(mc.c, lie::Vector6<cd>(-Gamma_c)), s, piece, *J_bc, *Jc_out,
                           true);
    const int cols = piece.q_offset + piece.n_q;
    out.J_dot.leftCols(cols) = Jc_out->leftCols(cols).imag() / kComplexStep;  // (10)
  }
}

}  // namespace

Vector6 piece_strain(const Piece& piece, const Eigen::VectorXd& q) {
  Vector6 xi = xi_star();
  for (int c = 0; c < piece.n_q; ++c)
    xi(piece.strain_index[static_cast<std::size_t>(c)]) += q(piece.q_offset + c);
  return xi;
}

Vector6 piece_strain_rate(const Piece& piece, const Eigen::VectorXd& q_dot) {
  Vector6 xi_dot = Vector6::Zero();
  for (int c = 0; c < piece.n_q; ++c)
    xi_dot(piece.strain_index[static_cast<std::size_t>(c)]) = q_dot(piece.q_offset + c);
  return xi_dot;
}

void add_piece_rows(const Piece& piece, const Vector6& x, Eigen::VectorXd& Q) {
  for (int c = 0; c < piece.n_q; ++c) Q(piece.q_offset + c) += x(piece.strain_index[static_cast<std::size_t>(c)]);
}

void add_piece_block(const Piece& piece, const lie::Matrix6d& D, Eigen::MatrixXd& M) {
  if (piece.n_q == 6) {  // strain_index = 0..5 (ascending)
    M.block<6, 6>(piece.q_offset, piece.q_offset) += D;
    return;
  }
  for (int r = 0; r < piece.n_q; ++r)
    for (int c = 0; c < piece.n_q; ++c)
      M(piece.q_offset + r, piece.q_offset + c) +=
          D(piece.strain_index[static_cast<std::size_t>(r)], piece.strain_index[static_cast<std::size_t>(c)]);
}

void forward_kinematics(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot,
                        RodData& data, bool with_J_dot, bool point_base_columns) {
  require_sized(model, data);
  PieceBase base{model.base};
  const Matrix6X* J_b = &data.scratch;  // the fixed base: J = 0 (no column of it is read for piece 0)
  data.Jc_base.setZero();
  std::size_t point = 0;
  for (std::size_t j = 0; j < model.pieces.size(); ++j) {
    const Piece& piece = model.pieces[j];
    const Vector6 xi = piece_strain(piece, q);
    const Vector6 xi_dot = piece_strain_rate(piece, q_dot);
    const Matrix6Xc* Jbc = with_J_dot ? &data.Jc_base : nullptr;
    Matrix6Xc* Jc = with_J_dot ? &data.Jc : nullptr;
    for (const auto& qp : piece.points)
      evaluate_frame(piece, xi, xi_dot, qp.X, base, *J_b, Jbc, data.points[point++], Jc, point_base_columns || with_J_dot);
    FrameState& end = data.ends[j];
    evaluate_frame(piece, xi, xi_dot, piece.length, base, *J_b, Jbc, end, Jc, true);
    if (with_J_dot) data.Jc_base = data.Jc;  // the tip's complex Jacobian is the next piece's base
    base.g = end.g;
    base.eta = end.eta;
    base.J_dot_q_dot = end.J_dot_q_dot;
    J_b = &end.J;
  }
}

namespace {
// The piece holding arc length X and the local arc length on it.
std::pair<std::size_t, double> locate(const RodModel& model, double X) {
  const double L = model.length();
  X = std::clamp(X, 0.0, L);
  for (std::size_t j = 0; j < model.pieces.size(); ++j) {
    const Piece& p = model.pieces[j];
    if (X <= p.X_start + p.length || j + 1 == model.pieces.size()) return {j, std::clamp(X - p.X_start, 0.0, p.length)};
  }
  return {0, 0.0};
}

// Kinematics up to arc length X (allocating: for tests and tools, not the right-hand side).
FrameState frame_at(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, double X,
                    bool with_J_dot) {
  const int n = model.n_q();
  const auto [target, s_target] = locate(model, X);
  PieceBase base{model.base};
  Matrix6X J_b = Matrix6X::Zero(6, n);
  Matrix6Xc J_bc = Matrix6Xc::Zero(6, n), Jc = Matrix6Xc::Zero(6, n);
  FrameState f;
  f.J = Matrix6X::Zero(6, n);
  f.J_dot = Matrix6X::Zero(6, n);
  for (std::size_t j = 0; j <= target; ++j) {
    const Piece& piece = model.pieces[j];
    const Vector6 xi = piece_strain(piece, q);
    const Vector6 xi_dot = piece_strain_rate(piece, q_dot);
    const double s = j == target ? s_target : piece.length;
    f.J.setZero();
    f.J_dot.setZero();
    Jc.setZero();
    evaluate_frame(piece, xi, xi_dot, s, base, J_b, with_J_dot ? &J_bc : nullptr, f, with_J_dot ? &Jc : nullptr, true);
    base.g = f.g;
    base.eta = f.eta;
    base.J_dot_q_dot = f.J_dot_q_dot;
    J_b = f.J;
    J_bc = Jc;
  }
  return f;
}
}  // namespace

lie::Pose pose_at(const RodModel& model, const Eigen::VectorXd& q, double X) {
  return frame_at(model, q, Eigen::VectorXd::Zero(model.n_q()), X, false).g;
}

Matrix6X jacobian_at(const RodModel& model, const Eigen::VectorXd& q, double X) {
  return frame_at(model, q, Eigen::VectorXd::Zero(model.n_q()), X, false).J;
}

Matrix6X jacobian_dot_at(const RodModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, double X) {
  return frame_at(model, q, q_dot, X, true).J_dot;
}

lie::Pose tip_pose(const RodModel& model, const Eigen::VectorXd& q) { return pose_at(model, q, model.length()); }

}  // namespace softloop::rod
