#pragma once
// Whether every entry of a vector or matrix is finite, in one vectorized pass: any NaN or infinity makes the sum
// NaN or infinite, and a sum of finite entries is finite unless it passes 1.8e308 (which counts as not finite here:
// no quantity of the model comes near). Eigen's allFinite() compares entry by entry without vectorizing: on a
// four-section RODASPR2 interval the checks of each Jacobian, residual and stage took 3 % of the instructions.

#include <Eigen/Core>

#include <cmath>

namespace softloop::sim {

template <typename Derived>
bool all_finite(const Eigen::DenseBase<Derived>& x) {
  return std::isfinite(x.sum());
}

}  // namespace softloop::sim
