#include "learn/evaluate.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace softloop::learn {
namespace {

void check_match(const TrainedModel& m, const Dataset& d) {
  if (d.n_tendons() != m.n_tendons)
    throw std::invalid_argument("the dataset has " + std::to_string(d.n_tendons()) + " tendons, the " + to_string(m.kind) +
                                " model " + std::to_string(m.n_tendons));
  if (std::abs(d.sample_period_s - m.sample_period_s) > 1e-6 * m.sample_period_s)
    throw std::invalid_argument("the dataset's sample period " + std::to_string(d.sample_period_s) +
                                " s differs from the model's " + std::to_string(m.sample_period_s) + " s");
}

ErrorStats stats(const Eigen::MatrixXd& X_hat, const Eigen::MatrixXd& X, long first) {
  ErrorStats s;
  double sum = 0.0, sum2 = 0.0;
  for (long i = first; i < X.cols(); ++i) {
    // rss_i = |x^_i - x_i|
    const double e = (X_hat.col(i) - X.col(i)).norm();
    sum += e;
    sum2 += e * e;
    s.max_m = std::max(s.max_m, e);
    ++s.n;
  }
  if (s.n > 0) {
    s.rss_m = sum / static_cast<double>(s.n);
    s.rmse_m = std::sqrt(sum2 / static_cast<double>(s.n));
  }
  return s;
}

}  // namespace

Eigen::MatrixXd free_run(const TrainedModel& m, const Eigen::MatrixXd& tension, const Eigen::Vector3d& x_0,
                         const Eigen::Vector3d& x_1) {
  if (!is_forward(m.kind)) throw std::invalid_argument("free run needs a forward model, not " + to_string(m.kind));
  if (tension.rows() != m.n_tendons)
    throw std::invalid_argument("free run: tension has " + std::to_string(tension.rows()) + " rows, model " +
                                std::to_string(m.n_tendons) + " tendons");
  const long n = tension.cols(), first = history(m.kind);
  Eigen::MatrixXd X(3, n);
  X.col(0) = x_0;
  if (first == 1 && n > 1) X.col(1) = x_1;
  PredictWork work(m);
  Eigen::VectorXd u(m.net.n_inputs());
  Eigen::Vector3d x_next;
  for (long i = first; i + 1 < n; ++i) {
    const Eigen::Vector3d x_i = X.col(i);
    const Eigen::Vector3d x_prev = i > 0 ? Eigen::Vector3d(X.col(i - 1)) : x_i;
    assemble_input(m.kind, x_i, x_prev, tension.col(i), Eigen::Vector3d::Zero(), u);
    // x^_{i+1} = f(x^_i, [x^_{i-1},] tau_i)
    predict_one(m, u, x_next, work);
    X.block<3, 1>(0, i + 1) = x_next;
  }
  return X;
}

ForwardEvaluation evaluate_forward(const TrainedModel& m, const Dataset& d) {
  if (!is_forward(m.kind)) throw std::invalid_argument("evaluate_forward needs a forward model, not " + to_string(m.kind));
  check_match(m, d);
  const Regression r = make_regression(d, m.kind);
  const long n = d.n_samples(), first = history(m.kind);
  ForwardEvaluation e;
  e.one_step_x = Eigen::MatrixXd::Constant(3, n, std::numeric_limits<double>::quiet_NaN());
  e.one_step_x.rightCols(r.U.cols()) = m.predict(r.U);  // column c predicts sample first + 1 + c
  e.free_run_x = free_run(m, d.tension, d.tip_position.col(0), d.tip_position.col(std::min<long>(1, n - 1)));
  e.one_step = stats(e.one_step_x, d.tip_position, first + 1);
  e.free_run = stats(e.free_run_x, d.tip_position, first + 1);
  return e;
}

ErrorStats compare_runs(const Dataset& run, const Dataset& reference) {
  if (run.n_samples() != reference.n_samples() || run.n_tendons() != reference.n_tendons())
    throw std::invalid_argument("compare: the runs have " + std::to_string(run.n_samples()) + " and " +
                                std::to_string(reference.n_samples()) + " samples (" + std::to_string(run.n_tendons()) +
                                " and " + std::to_string(reference.n_tendons()) + " tendons)");
  if (std::abs(run.sample_period_s - reference.sample_period_s) > 1e-9 * reference.sample_period_s)
    throw std::invalid_argument("compare: the runs have different sample periods");
  if ((run.tension - reference.tension).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + reference.tension.cwiseAbs().maxCoeff()))
    throw std::invalid_argument("compare: the runs were driven by different tensions");
  return stats(run.tip_position, reference.tip_position, 0);
}

InverseEvaluation evaluate_inverse(const TrainedModel& m, const Dataset& d) {
  if (!is_inverse(m.kind)) throw std::invalid_argument("evaluate_inverse needs an inverse model, not " + to_string(m.kind));
  check_match(m, d);
  const Regression r = make_regression(d, m.kind);
  InverseEvaluation e;
  e.tension = Eigen::MatrixXd::Constant(m.n_tendons, d.n_samples(), std::numeric_limits<double>::quiet_NaN());
  e.tension.leftCols(r.U.cols()) = m.predict(r.U);
  e.n = r.U.cols();
  e.rmse_N = std::sqrt((e.tension.leftCols(e.n) - r.T).squaredNorm() / static_cast<double>(r.T.size()));
  return e;
}

}  // namespace softloop::learn
