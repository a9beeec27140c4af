#pragma once
// Levenberg-Marquardt training with the semantics of MATLAB's trainlm (MATLAB's documentation of trainlm):
//   per epoch: J = dy/dw on the training set, then repeat
//     dw = (J^T J + mu I)^-1 J^T e;  if mse(w + dw) < mse(w): accept, mu *= mu_dec, next epoch
//                                     else mu *= mu_inc (give up the epoch once mu > mu_max)
//   stops (checked before each epoch, in this order): mse <= goal, epoch == epochs, |grad| <= min_grad,
//   mu >= mu_max, max_fail consecutive epochs without a new best validation mse ("validation stop");
//   with a validation set the weights of the best validation epoch are kept.
// Performance is the mse on scaled targets; gradient = |d mse / d w| = 2 |J^T e| / (K Q).

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "learn/divide.hpp"
#include "learn/mlp.hpp"

namespace softloop::learn {

struct LmOptions {
  int epochs = 100;          // maximum epochs (the paper uses 100)
  double goal = 0.0;         // mse goal [-]
  double mu = 1e-3;          // initial damping
  double mu_dec = 0.1;
  double mu_inc = 10.0;
  double mu_max = 1e10;
  int max_fail = 6;          // validation checks
  double min_grad = 1e-7;    // on |d mse / d w|
  long chunk_samples = 256;  // Jacobian block size (speed only)
};

struct EpochInfo {
  int epoch = 0;
  double mu = 0.0;
  double train_mse = 0.0, validation_mse = 0.0, test_mse = 0.0;  // [-], NaN for an empty subset
  double gradient = 0.0;                                        // at the start of the epoch
  int validation_checks = 0;  // [-] consecutive epochs without a new best validation mse (stops at max_fail)
};

struct LmResult {
  int epochs = 0;        // epochs run
  int best_epoch = 0;    // epoch whose weights were kept
  std::string stop_reason;
  double train_mse = 0.0, validation_mse = 0.0, test_mse = 0.0;  // at the kept weights [-]
  double mu_final = 0.0;
  double seconds = 0.0;
  std::vector<EpochInfo> history;  // epoch 0 (initial weights) first
};

// Trains `net` in place on scaled inputs U (I x Q) and scaled targets T (K x Q), divided by `division`
// (sample indices into the columns). `progress` is called after every epoch (and for epoch 0).
// Throws std::invalid_argument on mismatched sizes, bad options or an empty training set.
LmResult train_lm(Mlp& net, const Eigen::MatrixXd& U, const Eigen::MatrixXd& T, const Division& division,
                  const LmOptions& options, const std::function<void(const EpochInfo&)>& progress = {});

}  // namespace softloop::learn
