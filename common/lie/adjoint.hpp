#pragma once
// Adjoint and co-adjoint maps of SE(3) and se(3), each defined once (seed paper, Nomenclature).
//   Ad_g = [R 0; u~R R],  Ad_g^-1 = Ad_{g^-1},  coAd_g = [R u~R; 0 R]
//   ad_xi = [k~ 0; p~ k~],  coad_xi = [k~ p~; 0 k~] = -ad_xi^T

#include "lie/twist.hpp"

namespace softloop::lie {

// Ad_g: maps twists expressed in frame g to the reference frame.
template <class S>
Matrix6<S> Ad(const Matrix4<S>& g) {
  const Matrix3<S> R = rotation<S>(g);
  Matrix6<S> m = Matrix6<S>::Zero();
  m.template block<3, 3>(kAngular, kAngular) = R;
  m.template block<3, 3>(kLinear, kAngular) = skew<S>(translation<S>(g)) * R;
  m.template block<3, 3>(kLinear, kLinear) = R;
  return m;
}

// Ad_g^-1 = [R^T 0; -R^T u~ R^T] = Ad_{g^-1}.
template <class S>
Matrix6<S> Ad_inv(const Matrix4<S>& g) {
  const Matrix3<S> Rt = rotation<S>(g).transpose();
  Matrix6<S> m = Matrix6<S>::Zero();
  m.template block<3, 3>(kAngular, kAngular) = Rt;
  m.template block<3, 3>(kLinear, kAngular) = -Rt * skew<S>(translation<S>(g));
  m.template block<3, 3>(kLinear, kLinear) = Rt;
  return m;
}

// The linear rows of Ad_g^-1: [-R^T u~, R^T] (3 x 6), what a twist's linear velocity sees.
template <class S>
Eigen::Matrix<S, 3, 6> Ad_inv_linear_rows(const Matrix4<S>& g) {
  const Matrix3<S> Rt = rotation<S>(g).transpose();
  Eigen::Matrix<S, 3, 6> m;
  m.template leftCols<3>() = -Rt * skew<S>(translation<S>(g));
  m.template rightCols<3>() = Rt;
  return m;
}

// coAd_g = [R u~R; 0 R] = Ad_g^-T: maps wrenches.
template <class S>
Matrix6<S> coAd(const Matrix4<S>& g) {
  const Matrix3<S> R = rotation<S>(g);
  Matrix6<S> m = Matrix6<S>::Zero();
  m.template block<3, 3>(kAngular, kAngular) = R;
  m.template block<3, 3>(kAngular, kLinear) = skew<S>(translation<S>(g)) * R;
  m.template block<3, 3>(kLinear, kLinear) = R;
  return m;
}

// ad_xi = [k~ 0; p~ k~], the Lie bracket: ad_xi eta = [xi, eta].
template <class S>
Matrix6<S> ad(const Vector6<S>& xi) {
  const Matrix3<S> k = skew<S>(xi.template segment<3>(kAngular));
  Matrix6<S> m = Matrix6<S>::Zero();
  m.template block<3, 3>(kAngular, kAngular) = k;
  m.template block<3, 3>(kLinear, kAngular) = skew<S>(xi.template segment<3>(kLinear));
  m.template block<3, 3>(kLinear, kLinear) = k;
  return m;
}

// coad_xi = [k~ p~; 0 k~] = -ad_xi^T.
template <class S>
Matrix6<S> coad(const Vector6<S>& xi) {
  const Matrix3<S> k = skew<S>(xi.template segment<3>(kAngular));
  Matrix6<S> m = Matrix6<S>::Zero();
  m.template block<3, 3>(kAngular, kAngular) = k;
  m.template block<3, 3>(kAngular, kLinear) = skew<S>(xi.template segment<3>(kLinear));
  m.template block<3, 3>(kLinear, kLinear) = k;
  return m;
}

// coad-bar: the matrix L(mu) with L(mu) eta = coad_eta mu for a wrench mu = [mu_a; mu_l]:
//   L(mu) = -[mu_a~ mu_l~; mu_l~ 0]   (skew-symmetric).
template <class S>
Matrix6<S> coad_bar(const Vector6<S>& mu) {
  const Matrix3<S> l = skew<S>(mu.template segment<3>(kLinear));
  Matrix6<S> m = Matrix6<S>::Zero();
  m.template block<3, 3>(kAngular, kAngular) = -skew<S>(mu.template segment<3>(kAngular));
  m.template block<3, 3>(kAngular, kLinear) = -l;
  m.template block<3, 3>(kLinear, kAngular) = -l;
  return m;
}

}  // namespace softloop::lie
