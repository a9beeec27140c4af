#include "learn/levenberg_marquardt.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "learn/normal_equations.hpp"

namespace softloop::learn {
namespace {

Eigen::MatrixXd gather(const Eigen::MatrixXd& X, const std::vector<long>& idx) {
  Eigen::MatrixXd out(X.rows(), static_cast<Eigen::Index>(idx.size()));
  for (std::size_t c = 0; c < idx.size(); ++c) {
    if (idx[c] < 0 || idx[c] >= X.cols())
      throw std::invalid_argument("train_lm: division index " + std::to_string(idx[c]) + " out of range");
    out.col(static_cast<Eigen::Index>(c)) = X.col(idx[c]);
  }
  return out;
}

double mse(const Mlp& net, const Eigen::MatrixXd& U, const Eigen::MatrixXd& T) {
  if (U.cols() == 0) return std::numeric_limits<double>::quiet_NaN();
  return (T - net.forward(U)).squaredNorm() / static_cast<double>(T.size());
}

void check(const LmOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("train_lm: option " + what); };
  if (o.epochs < 0) bad("epochs = " + std::to_string(o.epochs) + ": must be >= 0");
  if (!(o.mu > 0.0) || !(o.mu_dec > 0.0 && o.mu_dec < 1.0) || !(o.mu_inc > 1.0) || !(o.mu_max >= o.mu))
    bad("mu/mu_dec/mu_inc/mu_max: need mu > 0, 0 < mu_dec < 1, mu_inc > 1, mu_max >= mu");
  if (o.max_fail < 1) bad("max_fail = " + std::to_string(o.max_fail) + ": must be >= 1");
  if (!(o.min_grad >= 0.0) || !(o.goal >= 0.0)) bad("min_grad/goal: must be >= 0");
  if (o.chunk_samples < 1) bad("chunk_samples: must be >= 1");
}

}  // namespace

LmResult train_lm(Mlp& net, const Eigen::MatrixXd& U, const Eigen::MatrixXd& T, const Division& division,
                  const LmOptions& options, const std::function<void(const EpochInfo&)>& progress) {
  const auto t_start = std::chrono::steady_clock::now();
  check(options);
  if (U.rows() != net.n_inputs() || T.rows() != net.n_outputs() || U.cols() != T.cols())
    throw std::invalid_argument("train_lm: inputs " + std::to_string(U.rows()) + "x" + std::to_string(U.cols()) +
                                " / targets " + std::to_string(T.rows()) + "x" + std::to_string(T.cols()) +
                                " do not fit a network " + std::to_string(net.n_inputs()) + "->" +
                                std::to_string(net.n_outputs()));
  if (division.train.empty()) throw std::invalid_argument("train_lm: empty training set");
  const Eigen::MatrixXd U_tr = gather(U, division.train), T_tr = gather(T, division.train);
  const Eigen::MatrixXd U_va = gather(U, division.validation), T_va = gather(T, division.validation);
  const Eigen::MatrixXd U_te = gather(U, division.test), T_te = gather(T, division.test);
  const bool has_validation = U_va.cols() > 0;
  const double n_err = static_cast<double>(T_tr.size());

  NormalEquations normal(net, options.chunk_samples);
  const Eigen::Index P = net.n_weights();
  Eigen::MatrixXd A(P, P);
  Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt(P);

  LmResult r;
  double mu = options.mu;
  Eigen::VectorXd w = net.weights();
  double perf = mse(net, U_tr, T_tr);
  EpochInfo info{0, mu, perf, mse(net, U_va, T_va), mse(net, U_te, T_te), std::numeric_limits<double>::quiet_NaN()};
  Eigen::VectorXd best_w = w;
  EpochInfo best = info;
  int val_fail = 0;
  r.history.push_back(info);
  if (progress) progress(info);

  for (int epoch = 0;; ++epoch) {
    if (!std::isfinite(perf)) {
      r.stop_reason = "non-finite performance";
      break;
    }
    if (perf <= options.goal) { r.stop_reason = "performance goal met"; break; }
    if (epoch == options.epochs) { r.stop_reason = "maximum epoch reached"; break; }
    normal.compute(net, U_tr, T_tr);
    // d mse / d w = -2 J^T e / (K Q)
    const double gradient = 2.0 * normal.Jte().norm() / n_err;
    if (gradient <= options.min_grad) { r.stop_reason = "minimum gradient reached"; break; }
    if (mu >= options.mu_max) { r.stop_reason = "maximum mu reached"; break; }
    if (val_fail >= options.max_fail) { r.stop_reason = "validation stop"; break; }

    // dw = (J^T J + mu I)^-1 J^T e, mu raised until the training mse drops
    bool improved = false;
    while (mu <= options.mu_max) {
      A.triangularView<Eigen::Lower>() = normal.JtJ().triangularView<Eigen::Lower>();
      A.diagonal().array() += mu;
      llt.compute(A);
      if (llt.info() == Eigen::Success) {
        const Eigen::VectorXd w_trial = w + llt.solve(normal.Jte());
        net.set_weights(w_trial);
        const double perf_trial = mse(net, U_tr, T_tr);
        if (perf_trial < perf) {
          w = w_trial;
          perf = perf_trial;
          mu = std::max(mu * options.mu_dec, 1e-20);
          improved = true;
          break;
        }
      }
      mu *= options.mu_inc;
    }
    net.set_weights(w);
    if (!improved) mu = std::max(mu, options.mu_max);  // next check reports "maximum mu reached"

    info = EpochInfo{epoch + 1, mu, perf, mse(net, U_va, T_va), mse(net, U_te, T_te), gradient};
    r.history.push_back(info);
    r.epochs = epoch + 1;
    if (has_validation) {
      if (info.validation_mse < best.validation_mse) {
        best = info;
        best_w = w;
        val_fail = 0;
      } else if (info.validation_mse > best.validation_mse) {
        ++val_fail;
      }
    } else {
      best = info;
      best_w = w;
    }
    info.validation_checks = val_fail;
    r.history.back().validation_checks = val_fail;
    if (progress) progress(info);
  }

  net.set_weights(best_w);
  r.best_epoch = best.epoch;
  r.train_mse = best.train_mse;
  r.validation_mse = best.validation_mse;
  r.test_mse = best.test_mse;
  r.mu_final = mu;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return r;
}

}  // namespace softloop::learn
