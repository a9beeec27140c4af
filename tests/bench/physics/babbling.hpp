#pragma once
// The inputs of the physics benchmarks (physics_bench, physics_local_error): motor babbling, independent uniform
// targets in [tension_min, tension_max] every 0.1 s, linearly interpolated, sampled at 100 Hz and held
// (zero-order hold) between samples.

#include "rod/model.hpp"

#include <Eigen/Core>

#include <random>

namespace softloop::bench {

constexpr double kDt = 0.01;   // [s] the sample period, 100 Hz
constexpr int kSamples = 300;  // 3 s per run

class Babbling {
 public:
  Babbling(const rod::RodModel& m, unsigned seed) : m_(m), rng_(seed) {
    a_ = draw();
    b_ = draw();
  }
  // The tensions [N] held over sample k's interval; samples are drawn in order 0, 1, 2, ...
  Eigen::VectorXd at(int sample) {
    const int k = sample % 10;
    if (sample > 0 && k == 0) {
      a_ = b_;
      b_ = draw();
    }
    return a_ + (b_ - a_) * (k / 10.0);
  }

 private:
  Eigen::VectorXd draw() {
    Eigen::VectorXd T(m_.n_tendons());
    for (int i = 0; i < T.size(); ++i)
      T(i) = std::uniform_real_distribution<double>(m_.tendon(i).tension_min, m_.tendon(i).tension_max)(rng_);
    return T;
  }
  const rod::RodModel& m_;
  std::mt19937 rng_;
  Eigen::VectorXd a_, b_;
};

}  // namespace softloop::bench
