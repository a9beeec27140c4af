#pragma once
// The state a run starts from (softloop-sim and softloop-physics, --initial rest|straight|FILE):
//   rest      the unloaded equilibrium under gravity and buoyancy, at rest (Simulator::reset(); the default)
//   straight  the straight reference configuration xi = xi* (q = 0) at rest (how the authors' simulator starts)
//   FILE      the last row of a CSV written by an earlier run: columns q0..q{n-1} (required) and qd0..qd{n-1}
//             (the rates [1/s]; softloop-sim --rates writes them; absent: at rest), found by their header names.
// Bad input throws InputError naming the file, line, column and value.

#include "rod/model.hpp"
#include "sim/offline.hpp"

#include <Eigen/Core>

#include <string>

namespace softloop::sim {

struct InitialState {
  Eigen::VectorXd q;      // (n_q) generalized coordinates
  Eigen::VectorXd q_dot;  // (n_q) their rates [1/s]
};

// The state `spec` names for `model`; `rest` is the model's unloaded equilibrium (Simulator::equilibrium()).
InitialState initial_state(const std::string& spec, const rod::RodModel& model, const Eigen::VectorXd& rest);

}  // namespace softloop::sim
