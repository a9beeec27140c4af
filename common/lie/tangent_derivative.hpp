#pragma once
// Derivatives of the tangent operator's action in its argument (for the analytic Jacobian of the PCS forces,
// rod/force_jacobian.hpp). With T(Gamma) = I + sum_{i=1..4} c_i(theta^2) ad_Gamma^i (lie/exp.hpp):
//   T(Gamma) v   = sum_i c_i w_i,  w_0 = v,  w_i = ad_Gamma w_{i-1}
//   T(Gamma)^T mu = sum_i c_i u_i,  u_0 = mu, u_i = ad_Gamma^T u_{i-1} = -coad_Gamma u_{i-1}      (c_0 = 1)
// and, since ad_Gamma w = -ad_w Gamma and coad_Gamma u = coad_bar(u) Gamma,
//   dw_i/dGamma = ad_Gamma dw_{i-1}/dGamma - ad_{w_{i-1}},   du_i/dGamma = -coad_Gamma du_{i-1}/dGamma - coad_bar(u_{i-1}),
//   d(T v)/dGamma = sum_i (w_i dc_i/dGamma + c_i dw_i/dGamma),  dc_i/dGamma = c_i'(theta^2) [2 k; 0]^T.

#include "lie/adjoint.hpp"
#include "lie/exp.hpp"

#include <array>

namespace softloop::lie {

// c_i(theta^2) and c_i'(theta^2) at theta^2 = k^T k of Gamma (one sqrt, sin and cos, dual numbers).
struct TangentCoefficients {
  std::array<double, 4> c{};
  std::array<double, 4> dc{};  // d c_i / d theta^2
};

inline TangentCoefficients tangent_coefficients_with_slopes(const Vector6<double>& Gamma) {
  const ExpTangentCoefficients<Dual> co =
      exp_tangent_coefficients<Dual>(Dual(detail::theta_squared<double>(Gamma), 1.0));
  TangentCoefficients t;
  for (std::size_t i = 0; i < 4; ++i) {
    t.c[i] = co.tangent[i].v;
    t.dc[i] = co.tangent[i].d;
  }
  return t;
}

// Both in 3 x 3 blocks, K = k~, P = p~ (Gamma = [k; p]), a vector x = [a; l]:
//   ad_x = [a~ 0; l~ a~], so dw_i/dGamma = [X_i 0; Y_i X_i] with
//     X_i = K X_{i-1} - a_{i-1}~,  Y_i = P X_{i-1} + K Y_{i-1} - l_{i-1}~;
//   -coad_Gamma = [-K -P; 0 -K] and -coad_bar(u) = [a~ l~; l~ 0], so du_i/dGamma = [U_i V_i; V_i 0] with
//     U_i = -K U_{i-1} - P V_{i-1} + a_{i-1}~,  V_i = -K V_{i-1} + l_{i-1}~.

// d(T(Gamma) v)/dGamma (6 x 6), v fixed.
inline Matrix6<double> T_apply_derivative(const TangentCoefficients& t, const Vector6<double>& Gamma,
                                          const Vector6<double>& v) {
  const Vector3<double> k = Gamma.segment<3>(kAngular), p = Gamma.segment<3>(kLinear);
  const Matrix3<double> K = skew<double>(k), P = skew<double>(p);
  Vector3<double> a = v.segment<3>(kAngular), l = v.segment<3>(kLinear);
  Matrix3<double> X = Matrix3<double>::Zero(), Y = Matrix3<double>::Zero();
  Matrix3<double> sum_X = Matrix3<double>::Zero(), sum_Y = Matrix3<double>::Zero();
  Vector3<double> slope_a = Vector3<double>::Zero(), slope_l = Vector3<double>::Zero();  // sum dc_i w_i
  for (std::size_t i = 0; i < 4; ++i) {
    const Matrix3<double> X_next = K * X - skew<double>(a);
    Y = P * X + K * Y - skew<double>(l);
    X = X_next;
    const Vector3<double> a_next = k.cross(a);
    l = p.cross(a) + k.cross(l);
    a = a_next;
    sum_X += t.c[i] * X;
    sum_Y += t.c[i] * Y;
    slope_a += t.dc[i] * a;
    slope_l += t.dc[i] * l;
  }
  Matrix6<double> r;
  r.block<3, 3>(kAngular, kAngular) = sum_X + slope_a * (2.0 * k).transpose();
  r.block<3, 3>(kAngular, kLinear).setZero();
  r.block<3, 3>(kLinear, kAngular) = sum_Y + slope_l * (2.0 * k).transpose();
  r.block<3, 3>(kLinear, kLinear) = sum_X;
  return r;
}

// d(T(Gamma)^T mu)/dGamma (6 x 6), mu fixed.
inline Matrix6<double> T_transpose_apply_derivative(const TangentCoefficients& t, const Vector6<double>& Gamma,
                                                    const Vector6<double>& mu) {
  const Vector3<double> k = Gamma.segment<3>(kAngular), p = Gamma.segment<3>(kLinear);
  const Matrix3<double> K = skew<double>(k), P = skew<double>(p);
  Vector3<double> a = mu.segment<3>(kAngular), l = mu.segment<3>(kLinear);
  Matrix3<double> U = Matrix3<double>::Zero(), V = Matrix3<double>::Zero();
  Matrix3<double> sum_U = Matrix3<double>::Zero(), sum_V = Matrix3<double>::Zero();
  Vector3<double> slope_a = Vector3<double>::Zero(), slope_l = Vector3<double>::Zero();  // sum dc_i u_i
  for (std::size_t i = 0; i < 4; ++i) {
    U = -K * U - P * V + skew<double>(a);
    V = -K * V + skew<double>(l);
    a = -(k.cross(a) + p.cross(l));  // u_i = -coad_Gamma u_{i-1}
    l = -k.cross(l);
    sum_U += t.c[i] * U;
    sum_V += t.c[i] * V;
    slope_a += t.dc[i] * a;
    slope_l += t.dc[i] * l;
  }
  Matrix6<double> r;
  r.block<3, 3>(kAngular, kAngular) = sum_U + slope_a * (2.0 * k).transpose();
  r.block<3, 3>(kAngular, kLinear) = sum_V;
  r.block<3, 3>(kLinear, kAngular) = sum_V + slope_l * (2.0 * k).transpose();
  r.block<3, 3>(kLinear, kLinear).setZero();
  return r;
}

}  // namespace softloop::lie
