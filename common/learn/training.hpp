#pragma once
// The whole training of one model from a dataset, as narxnet/feedforwardnet + train do it: regression
// pairs in open loop (series-parallel: measured feedback), mapminmax of inputs and targets fitted on all
// pairs, Nguyen-Widrow initialisation from the seed, division 70:15:15, trainlm.

#include <cstdint>
#include <functional>
#include <string>

#include "learn/dataset.hpp"
#include "learn/divide.hpp"
#include "learn/levenberg_marquardt.hpp"
#include "learn/trained_model.hpp"

namespace softloop::learn {

struct TrainOptions {
  ModelKind kind = ModelKind::forward1;
  long hidden = 0;  // 0: default_hidden(kind)
  LmOptions lm;
  Divide divide = Divide::random;
  DivideRatios ratios;
  std::uint64_t seed = 1;  // weights from seed, dividerand from a stream derived from it
};

// Most weights a network may have: Levenberg-Marquardt holds the P x P normal equations J^T J (and a copy for
// each mu trial), 8192^2 doubles = 512 MiB. The paper's forward2 with 40 hidden units has P = 523.
constexpr long kMaxWeights = 8192;

// Throws std::invalid_argument "FLAG = H: ..." naming the flag unless 1 <= hidden (0: the kind's default)
// and the network of `kind` for `n_tendons` has at most kMaxWeights weights (the message gives the largest
// hidden size allowed).
void check_hidden(ModelKind kind, long n_tendons, long hidden, const std::string& flag);

// Trains a model on `data`; `dataset_sha256` is recorded in the model (hex, 64 characters).
TrainedModel train_model(const Dataset& data, const std::string& dataset_sha256, const TrainOptions& options,
                         const std::function<void(const EpochInfo&)>& progress = {});

// The training report as one JSON object (keys epochs, best_epoch, stop_reason, train_mse, validation_mse,
// test_mse, train_rmse, validation_rmse, test_rmse, seconds, divide, n_train, n_validation, n_test, seed, kind).
std::string report_json(const TrainedModel& model);

}  // namespace softloop::learn
