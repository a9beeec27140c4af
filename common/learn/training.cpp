#include "learn/training.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "learn/json.hpp"
#include "learn/rng.hpp"

namespace softloop::learn {
namespace {

// "a forward1", "an inverse"
std::string a_or_an(const std::string& kind) { return (kind.rfind("inverse", 0) == 0 ? "an " : "a ") + kind; }

// RMS error per target component in target units, on the given columns.
double rmse_units(const TrainedModel& m, const Regression& r, const std::vector<long>& idx) {
  if (idx.empty()) return std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd U(r.U.rows(), static_cast<Eigen::Index>(idx.size())), T(r.T.rows(), U.cols());
  for (std::size_t c = 0; c < idx.size(); ++c) {
    U.col(static_cast<Eigen::Index>(c)) = r.U.col(idx[c]);
    T.col(static_cast<Eigen::Index>(c)) = r.T.col(idx[c]);
  }
  return std::sqrt((m.predict(U) - T).squaredNorm() / static_cast<double>(T.size()));
}

}  // namespace

void check_hidden(ModelKind kind, long n_tendons, long hidden, const std::string& flag) {
  if (hidden == 0) hidden = default_hidden(kind);
  if (hidden < 1) throw std::invalid_argument(flag + " = " + std::to_string(hidden) + ": must be >= 1");
  const long I = static_cast<long>(input_names(kind, n_tendons).size());
  const long K = static_cast<long>(output_names(kind, n_tendons).size());
  // P = H (I + 1) + K (H + 1): W1, b1, W2, b2
  const auto weights = [&](long H) { return static_cast<double>(H) * static_cast<double>(I + 1 + K) + static_cast<double>(K); };
  if (weights(hidden) > static_cast<double>(kMaxWeights)) {
    const long largest = (kMaxWeights - K) / (I + 1 + K);
    std::ostringstream m;
    m << flag << " = " << hidden << ": " << a_or_an(to_string(kind)) << " network with " << hidden << " hidden units has "
      << static_cast<long long>(weights(hidden)) << " weights; Levenberg-Marquardt's normal equations allow at most "
      << kMaxWeights << " (" << kMaxWeights << "^2 doubles = 512 MiB): at most " << largest << " hidden units for "
      << n_tendons << " tendons";
    throw std::invalid_argument(m.str());
  }
}

TrainedModel train_model(const Dataset& data, const std::string& dataset_sha256, const TrainOptions& o,
                         const std::function<void(const EpochInfo&)>& progress) {
  validate(data, "training dataset");
  const long hidden = o.hidden == 0 ? default_hidden(o.kind) : o.hidden;
  check_hidden(o.kind, data.n_tendons(), hidden, "hidden");
  const Regression r = make_regression(data, o.kind);

  TrainedModel m;
  m.kind = o.kind;
  m.sample_period_s = data.sample_period_s;
  m.n_tendons = data.n_tendons();
  m.input_scaling = MinMaxScaling::fit(r.U);
  m.output_scaling = MinMaxScaling::fit(r.T);
  m.net = Mlp(r.U.rows(), hidden, r.T.rows());
  m.net.init_nguyen_widrow(o.seed);
  m.dataset_sha256 = dataset_sha256;
  m.dataset_source = data.source;

  const Division division = divide(o.divide, r.U.cols(), o.ratios, Rng::derive(o.seed, 1));
  const LmResult lm = train_lm(m.net, m.input_scaling.apply(r.U), m.output_scaling.apply(r.T), division, o.lm, progress);

  pb::TrainingReport& rep = m.report;
  rep.set_epochs(static_cast<std::uint32_t>(lm.epochs));
  rep.set_best_epoch(static_cast<std::uint32_t>(lm.best_epoch));
  rep.set_stop_reason(lm.stop_reason);
  rep.set_train_mse(lm.train_mse);
  rep.set_validation_mse(lm.validation_mse);
  rep.set_test_mse(lm.test_mse);
  rep.set_train_rmse(rmse_units(m, r, division.train));
  rep.set_validation_rmse(rmse_units(m, r, division.validation));
  rep.set_test_rmse(rmse_units(m, r, division.test));
  rep.set_seconds(lm.seconds);
  rep.set_divide(to_string(o.divide));
  rep.set_n_train(static_cast<std::uint32_t>(division.train.size()));
  rep.set_n_validation(static_cast<std::uint32_t>(division.validation.size()));
  rep.set_n_test(static_cast<std::uint32_t>(division.test.size()));
  rep.set_seed(o.seed);
  rep.set_mu_final(lm.mu_final);
  for (const EpochInfo& e : lm.history) {
    auto* h = rep.add_history();
    h->set_epoch(static_cast<std::uint32_t>(e.epoch));
    h->set_mu(e.mu);
    h->set_train_mse(e.train_mse);
    h->set_validation_mse(e.validation_mse);
    h->set_test_mse(e.test_mse);
    h->set_gradient(e.gradient);
  }
  return m;
}

std::string report_json(const TrainedModel& m) {
  const pb::TrainingReport& r = m.report;
  Json j;
  j.add("kind", to_string(m.kind));
  j.add("epochs", static_cast<long>(r.epochs()));
  j.add("best_epoch", static_cast<long>(r.best_epoch()));
  j.add("stop_reason", r.stop_reason());
  j.add("train_mse", r.train_mse());
  j.add("validation_mse", r.validation_mse());
  j.add("test_mse", r.test_mse());
  const std::string unit = is_forward(m.kind) ? "_m" : "_N";
  j.add("train_rmse" + unit, r.train_rmse());
  j.add("validation_rmse" + unit, r.validation_rmse());
  j.add("test_rmse" + unit, r.test_rmse());
  j.add("seconds", r.seconds());
  j.add("divide", r.divide());
  j.add("n_train", static_cast<long>(r.n_train()));
  j.add("n_validation", static_cast<long>(r.n_validation()));
  j.add("n_test", static_cast<long>(r.n_test()));
  j.add("n_hidden", static_cast<long>(m.net.n_hidden()));
  j.add("seed", static_cast<long>(r.seed()));
  j.add("sample_period_s", m.sample_period_s);
  return j.str();
}

}  // namespace softloop::learn
