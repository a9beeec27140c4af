#pragma once
// The SE(3) exponential and its tangent operator in the closed forms of the seed paper's Nomenclature,
// with Taylor series below a threshold so that nothing loses precision as theta -> 0.
//
// For Gamma = [k; p] and theta^2 = k^T k (computed without conjugation, so that complex-step
// differentiation through these functions is exact):
//   exp(Gamma^) = I4 + Gamma^ + (1 - cos th)/th^2 Gamma^2 + (th - sin th)/th^3 Gamma^3
//   T(Gamma) = int_0^1 e^{s ad_Gamma} ds
//            = I6 + (4 - 4cos th - th sin th)/(2 th^2) ad + (4 th - 5 sin th + th cos th)/(2 th^3) ad^2
//                 + (2 - 2cos th - th sin th)/(2 th^4) ad^3 + (2 th - 3 sin th + th cos th)/(2 th^5) ad^4
//   T_g(xi, X) = int_0^X e^{s ad_xi} ds = X T(X xi).

#include "lie/adjoint.hpp"
#include "lie/twist.hpp"

#include <array>
#include <cmath>
#include <complex>

namespace softloop::lie {

// A first-order dual number v + d e (e^2 = 0): exact derivatives of the scalar coefficient functions.
struct Dual {
  double v = 0.0, d = 0.0;
  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: constants promote implicitly
  Dual(double value, double derivative) : v(value), d(derivative) {}
};
inline Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.v * b.d + a.d * b.v}; }
inline Dual operator/(Dual a, Dual b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
inline Dual sqrt(Dual a) { const double r = std::sqrt(a.v); return {r, a.d / (2.0 * r)}; }
inline Dual sin(Dual a) { return {std::sin(a.v), a.d * std::cos(a.v)}; }
inline Dual cos(Dual a) { return {std::cos(a.v), -a.d * std::sin(a.v)}; }
inline double real_part(Dual a) { return a.v; }

namespace detail {

inline constexpr int kSeriesTerms = 8;
// Below theta^2 = 0.25 the even power series (8 terms: remainder < 1e-19 relative) replace the closed forms,
// whose numerators cancel like theta^5 (relative rounding error ~ 1e-16 / theta^5 near 0).
inline constexpr double kSeriesThreshold = 0.25;

constexpr double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }
constexpr double sign(int m) { return m % 2 == 0 ? 1.0 : -1.0; }

// Series coefficients in x = theta^2, term i = coefficient of x^i.
constexpr std::array<double, kSeriesTerms> series(int which) {
  std::array<double, kSeriesTerms> c{};
  for (int i = 0; i < kSeriesTerms; ++i) {
    switch (which) {
      case 0: { const int m = i + 1; c[i] = sign(m + 1) / factorial(2 * m); break; }              // a
      case 1: { const int m = i + 1; c[i] = sign(m + 1) / factorial(2 * m + 1); break; }          // b
      case 2: { const int m = i + 1; c[i] = sign(m + 1) * (4 - 2 * m) / factorial(2 * m) / 2; break; }      // c1
      case 3: { const int m = i + 1; c[i] = sign(m) * (2 * m - 4) / factorial(2 * m + 1) / 2; break; }      // c2
      case 4: { const int m = i + 2; c[i] = sign(m + 1) * (2 - 2 * m) / factorial(2 * m) / 2; break; }      // c3
      default: { const int m = i + 2; c[i] = sign(m) * (2 * m - 2) / factorial(2 * m + 1) / 2; break; }     // c4
    }
  }
  return c;
}

inline constexpr std::array<std::array<double, kSeriesTerms>, 6> kSeries = {
    series(0), series(1), series(2), series(3), series(4), series(5)};

template <class S>
S horner(const std::array<double, kSeriesTerms>& c, const S& x) {
  S r(c[kSeriesTerms - 1]);
  for (int i = kSeriesTerms - 2; i >= 0; --i) r = r * x + c[i];
  return r;
}

// theta^2 = k^T k, without complex conjugation.
template <class S>
S theta_squared(const Vector6<S>& Gamma) {
  return Gamma(0) * Gamma(0) + Gamma(1) * Gamma(1) + Gamma(2) * Gamma(2);
}

}  // namespace detail

// sin x and cos x together (one evaluation of each, also for dual numbers).
template <class S>
std::array<S, 2> sin_cos(const S& x) {
  using std::cos, std::sin;
  return {sin(x), cos(x)};
}
template <>
inline std::array<Dual, 2> sin_cos(const Dual& x) {
  const double s = std::sin(x.v), c = std::cos(x.v);
  return {Dual(s, x.d * c), Dual(c, -x.d * s)};
}

// The coefficients of exp(Gamma^) = I + Gamma^ + a Gamma^2 + b Gamma^3 and of
// T(Gamma) = I + c1 ad + c2 ad^2 + c3 ad^3 + c4 ad^4, from one sqrt, sin and cos of theta.
template <class S>
struct ExpTangentCoefficients {
  std::array<S, 2> exp;      // a, b
  std::array<S, 4> tangent;  // c1, c2, c3, c4
};

template <class S>
ExpTangentCoefficients<S> exp_tangent_coefficients(const S& theta2) {
  using std::sqrt;
  if (real_part(theta2) < detail::kSeriesThreshold)
    return {{detail::horner(detail::kSeries[0], theta2), detail::horner(detail::kSeries[1], theta2)},
            {detail::horner(detail::kSeries[2], theta2), detail::horner(detail::kSeries[3], theta2),
             detail::horner(detail::kSeries[4], theta2), detail::horner(detail::kSeries[5], theta2)}};
  const S th = sqrt(theta2);
  const auto [s, c] = sin_cos<S>(th);
  const S th3 = theta2 * th, th4 = theta2 * theta2, th5 = th4 * th;
  return {{(S(1) - c) / theta2, (th - s) / th3},
          {(S(4) - S(4) * c - th * s) / (S(2) * theta2), (S(4) * th - S(5) * s + th * c) / (S(2) * th3),
           (S(2) - S(2) * c - th * s) / (S(2) * th4), (S(2) * th - S(3) * s + th * c) / (S(2) * th5)}};
}

// Coefficients (a, b) of exp(Gamma^) = I + Gamma^ + a Gamma^2 + b Gamma^3.
template <class S>
std::array<S, 2> exp_coefficients(const S& theta2) {
  return exp_tangent_coefficients<S>(theta2).exp;
}

// Coefficients (c1, c2, c3, c4) of T(Gamma) = I + c1 ad + c2 ad^2 + c3 ad^3 + c4 ad^4.
template <class S>
std::array<S, 4> tangent_coefficients(const S& theta2) {
  return exp_tangent_coefficients<S>(theta2).tangent;
}

// exp(Gamma^) in SE(3).
template <class S>
Matrix4<S> exp(const Vector6<S>& Gamma) {
  const auto [a, b] = exp_coefficients<S>(detail::theta_squared<S>(Gamma));
  const Matrix4<S> X = hat<S>(Gamma);
  const Matrix4<S> X2 = X * X;
  return Matrix4<S>::Identity() + X + a * X2 + b * (X2 * X);
}

// T(Gamma) = int_0^1 e^{s ad_Gamma} ds; eta of the local frame: exp(Gamma)^-1 d/dt exp(Gamma) = Ad^-1 T Gamma_dot.
template <class S>
Matrix6<S> T(const Vector6<S>& Gamma) {
  const auto [c1, c2, c3, c4] = tangent_coefficients<S>(detail::theta_squared<S>(Gamma));
  const Matrix6<S> A = ad<S>(Gamma);
  const Matrix6<S> A2 = A * A;
  const Matrix6<S> A3 = A2 * A;
  return Matrix6<S>::Identity() + c1 * A + c2 * A2 + c3 * A3 + c4 * (A3 * A);
}

// The same maps applied to vectors without forming 6x6 matrices (the form used in the right-hand side).
// exp(Gamma^) = [R u; 0 1] with k^3 = -theta^2 k (k~ written k):
//   R = I + (1 - b theta^2) k~ + a k~^2,  u = (I + a k~ + b k~^2) p
template <class S>
struct ExpMap {
  Matrix3<S> R;
  Vector3<S> u;
  std::array<S, 4> c;  // tangent coefficients c1..c4 of T(Gamma)
};

namespace detail {
// R and u of exp(Gamma^) from its coefficients (a, b) = exp_coefficients(theta^2).
template <class S>
void exp_rotation_translation(const Vector6<S>& Gamma, const S& theta2, const S& a, const S& b, ExpMap<S>& m) {
  const Vector3<S> k = Gamma.template segment<3>(kAngular);
  const Vector3<S> p = Gamma.template segment<3>(kLinear);
  const Matrix3<S> K = skew<S>(k);
  const Matrix3<S> K2 = K * K;
  m.R = Matrix3<S>::Identity() + (S(1) - b * theta2) * K + a * K2;
  const Vector3<S> kp = cross<S>(k, p);
  m.u = p + a * kp + b * cross<S>(k, kp);
}
}  // namespace detail

template <class S>
ExpMap<S> exp_map(const Vector6<S>& Gamma) {
  const S theta2 = detail::theta_squared<S>(Gamma);
  const ExpTangentCoefficients<S> co = exp_tangent_coefficients<S>(theta2);
  ExpMap<S> m;
  detail::exp_rotation_translation<S>(Gamma, theta2, co.exp[0], co.exp[1], m);
  m.c = co.tangent;
  return m;
}

// exp_map(Gamma) and the rates of its tangent coefficients along Gamma_dot, dc_i/dt = c_i'(theta^2) 2 k . k_dot
// (dual numbers: one sqrt, sin and cos for both).
inline ExpMap<double> exp_map(const Vector6<double>& Gamma, const Vector6<double>& Gamma_dot,
                              std::array<double, 4>& c_dot) {
  const Vector3<double> k = Gamma.segment<3>(kAngular), k_dot = Gamma_dot.segment<3>(kAngular);
  const double theta2 = detail::theta_squared<double>(Gamma);
  const ExpTangentCoefficients<Dual> co = exp_tangent_coefficients<Dual>(Dual(theta2, 2.0 * k.dot(k_dot)));
  ExpMap<double> m;
  detail::exp_rotation_translation<double>(Gamma, theta2, co.exp[0].v, co.exp[1].v, m);
  for (std::size_t i = 0; i < 4; ++i) {
    m.c[i] = co.tangent[i].v;
    c_dot[i] = co.tangent[i].d;
  }
  return m;
}

// ad_Gamma v = [k x v_a; p x v_a + k x v_l].
template <class S, class V>
Vector6<S> ad_apply(const Vector6<S>& Gamma, const V& v) {
  const Vector3<S> k = Gamma.template segment<3>(kAngular);
  const Vector3<S> p = Gamma.template segment<3>(kLinear);
  const Vector3<S> va = v.template segment<3>(kAngular);
  const Vector3<S> vl = v.template segment<3>(kLinear);
  Vector6<S> r;
  r.template segment<3>(kAngular) = cross<S>(k, va);
  r.template segment<3>(kLinear) = cross<S>(p, va) + cross<S>(k, vl);
  return r;
}

// coad_Gamma mu = [k x mu_a + p x mu_l; k x mu_l] = -ad_Gamma^T mu (the matrix: lie::coad).
template <class S, class V>
Vector6<S> coad_apply(const Vector6<S>& Gamma, const V& mu) {
  const Vector3<S> k = Gamma.template segment<3>(kAngular);
  const Vector3<S> p = Gamma.template segment<3>(kLinear);
  const Vector3<S> ma = mu.template segment<3>(kAngular);
  const Vector3<S> ml = mu.template segment<3>(kLinear);
  Vector6<S> r;
  r.template segment<3>(kAngular) = cross<S>(k, ma) + cross<S>(p, ml);
  r.template segment<3>(kLinear) = cross<S>(k, ml);
  return r;
}

// T(Gamma) v = v + c1 ad v + c2 ad^2 v + c3 ad^3 v + c4 ad^4 v.
template <class S, class V>
Vector6<S> T_apply(const std::array<S, 4>& c, const Vector6<S>& Gamma, const V& v) {
  Vector6<S> w = v;
  Vector6<S> r = w;
  for (int i = 0; i < 4; ++i) {
    w = ad_apply<S>(Gamma, w);
    r += c[static_cast<std::size_t>(i)] * w;
  }
  return r;
}

// T(Gamma)^T mu = mu + sum_i c_i (ad_Gamma^T)^i mu = mu + sum_i (-1)^i c_i coad_Gamma^i mu   (ad^T = -coad).
template <class S, class V>
Vector6<S> T_transpose_apply(const std::array<S, 4>& c, const Vector6<S>& Gamma, const V& mu) {
  Vector6<S> w = mu;
  Vector6<S> r = w;
  for (int i = 0; i < 4; ++i) {
    w = coad_apply<S>(Gamma, w);
    const S c_i = c[static_cast<std::size_t>(i)];
    r += (i % 2 == 0 ? -c_i : c_i) * w;
  }
  return r;
}

// Ad^-1_g v = [R^T v_a; R^T (v_l - u x v_a)] for g = [R u; 0 1].
template <class S, class V>
Vector6<S> Ad_inv_apply(const Matrix3<S>& R, const Vector3<S>& u, const V& v) {
  const Vector3<S> va = v.template segment<3>(kAngular);
  const Vector3<S> vl = v.template segment<3>(kLinear);
  Vector6<S> r;
  r.template segment<3>(kAngular) = R.transpose() * va;
  r.template segment<3>(kLinear) = R.transpose() * (vl - cross<S>(u, va));
  return r;
}

// coAd_g W = Ad_g^-T W = [R W_a + u x (R W_l); R W_l] for g = [R u; 0 1] (the matrix: lie::coAd).
template <class S, class V>
Vector6<S> coAd_apply(const Matrix3<S>& R, const Vector3<S>& u, const V& W) {
  const Vector3<S> RWl = R * W.template segment<3>(kLinear);
  Vector6<S> r;
  r.template segment<3>(kAngular) = R * W.template segment<3>(kAngular) + cross<S>(u, RWl);
  r.template segment<3>(kLinear) = RWl;
  return r;
}

// T(Gamma) as a matrix from 3x3 blocks, with K = k~, P = p~ and K^3 = -theta^2 K:
//   ad^n = [K^n 0; Q_n K^n],  Q_1 = P,  Q_n = sum_{i<n} K^i P K^(n-1-i) = K Q_{n-1} + P K^(n-1),
//   T = [Ta 0; Tpa Ta],  Ta = I + (c1 - theta^2 c3) K + (c2 - theta^2 c4) K^2,  Tpa = sum_n c_n Q_n,
// so Q_2 = KP + PK, Q_3 = K Q_2 + (PK) K, Q_4 = K Q_3 - theta^2 PK: six 3x3 products.
template <class S>
Matrix6<S> T_matrix(const std::array<S, 4>& c, const Vector6<S>& Gamma) {
  const Vector3<S> k = Gamma.template segment<3>(kAngular);
  const S theta2 = detail::theta_squared<S>(Gamma);
  const Matrix3<S> K = skew<S>(k), P = skew<S>(Vector3<S>(Gamma.template segment<3>(kLinear)));
  const Matrix3<S> K2 = K * K, PK = P * K;
  const Matrix3<S> Q2 = K * P + PK;
  const Matrix3<S> Q3 = K * Q2 + PK * K;
  const Matrix3<S> Q4 = K * Q3 - theta2 * PK;
  Matrix6<S> T;
  const Matrix3<S> Ta = Matrix3<S>::Identity() + (c[0] - theta2 * c[2]) * K + (c[1] - theta2 * c[3]) * K2;
  T.template block<3, 3>(kAngular, kAngular) = Ta;
  T.template block<3, 3>(kAngular, kLinear).setZero();
  T.template block<3, 3>(kLinear, kLinear) = Ta;
  T.template block<3, 3>(kLinear, kAngular) = c[0] * P + c[1] * Q2 + c[2] * Q3 + c[3] * Q4;
  return T;
}

// T_dot Gamma_dot for Gamma(t) with Gamma_ddot = 0: with w_i = ad^i Gamma_dot,
//   d/dt w_i = ad_{Gamma_dot} w_{i-1} + ad_Gamma d/dt w_{i-1},  d/dt w_0 = 0,
//   T_dot Gamma_dot = sum_i (c_i_dot w_i + c_i d/dt w_i).
inline Vector6<double> T_dot_apply(const std::array<double, 4>& c, const std::array<double, 4>& c_dot,
                                   const Vector6<double>& Gamma, const Vector6<double>& Gamma_dot) {
  // i = 1: w_1 = ad_Gamma Gamma_dot, d/dt w_1 = ad_{Gamma_dot} Gamma_dot = 0
  Vector6<double> w = ad_apply<double>(Gamma, Gamma_dot), w_dot = Vector6<double>::Zero();
  Vector6<double> r = c_dot[0] * w;
  for (std::size_t i = 1; i < 4; ++i) {
    w_dot = ad_apply<double>(Gamma_dot, w) + ad_apply<double>(Gamma, w_dot);
    w = ad_apply<double>(Gamma, w);
    r += c_dot[i] * w + c[i] * w_dot;
  }
  return r;
}

// T_g(xi, X) = int_0^X e^{s ad_xi} ds = X T(X xi)   (seed paper, Nomenclature).
template <class S>
Matrix6<S> T_g(const Vector6<S>& xi, double X) {
  return X * T<S>(X * xi);
}

}  // namespace softloop::lie
