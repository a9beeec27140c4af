// Levenberg-Marquardt with trainlm semantics: fits, stops early keeping the best validation weights,
// takes exactly the damped Gauss-Newton step, is reproducible, and reports each stop reason.
#include "learn/levenberg_marquardt.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "learn/normal_equations.hpp"
#include "learn/rng.hpp"

namespace softloop::learn {
namespace {

struct Problem {
  Eigen::MatrixXd U, T;
};

// y = sin(2 u1) cos(u2) + 0.3 u1 u2 (+ noise), u uniform in [-1, 1]^2
Problem smooth(long n, double noise, std::uint64_t seed) {
  Rng rng(seed);
  Problem p{Eigen::MatrixXd(2, n), Eigen::MatrixXd(1, n)};
  for (long q = 0; q < n; ++q) {
    const double a = rng.uniform(-1, 1), b = rng.uniform(-1, 1);
    p.U(0, q) = a;
    p.U(1, q) = b;
    p.T(0, q) = std::sin(2 * a) * std::cos(b) + 0.3 * a * b + noise * rng.uniform(-1, 1);
  }
  return p;
}

TEST(LevenbergMarquardt, FitsASmoothFunction) {
  const Problem p = smooth(300, 0.0, 1);
  Mlp net(2, 10, 1);
  net.init_nguyen_widrow(2);
  const LmResult r = train_lm(net, p.U, p.T, divide_random(300, {}, 3), LmOptions{});
  // targets span about [-1.2, 1.2]: an rms error below 0.3 % of that on points never trained on
  EXPECT_LT(r.train_mse, 1e-5);
  EXPECT_LT(r.test_mse, 1e-5);
  // the kept weights reproduce the reported numbers
  EXPECT_NEAR((p.T - net.forward(p.U)).squaredNorm() / 300, (0.7 * r.train_mse + 0.15 * r.validation_mse + 0.15 * r.test_mse), 1e-9);
}

TEST(LevenbergMarquardt, ValidationStopKeepsTheBestValidationWeights) {
  const Problem p = smooth(60, 0.4, 5);  // few noisy samples, a big network: it overfits
  Mlp net(2, 25, 1);
  net.init_nguyen_widrow(6);
  const Division d = divide_random(60, {}, 7);
  const LmResult r = train_lm(net, p.U, p.T, d, LmOptions{});
  ASSERT_EQ(r.stop_reason, "validation stop");
  EXPECT_EQ(r.best_epoch + 6, r.epochs);
  double best = r.history.front().validation_mse;
  for (const EpochInfo& e : r.history) best = std::min(best, e.validation_mse);
  EXPECT_EQ(r.validation_mse, best);
  EXPECT_EQ(r.history[static_cast<std::size_t>(r.best_epoch)].validation_mse, best);
  // the validation checks count up from the best epoch to the stop, as the progress line shows them
  EXPECT_EQ(r.history[static_cast<std::size_t>(r.best_epoch)].validation_checks, 0);
  EXPECT_EQ(r.history.back().validation_checks, 6);
  // the network holds the weights of that epoch, not the last ones
  Eigen::MatrixXd Uv(2, static_cast<Eigen::Index>(d.validation.size())), Tv(1, Uv.cols());
  for (std::size_t c = 0; c < d.validation.size(); ++c) {
    Uv.col(static_cast<Eigen::Index>(c)) = p.U.col(d.validation[c]);
    Tv.col(static_cast<Eigen::Index>(c)) = p.T.col(d.validation[c]);
  }
  EXPECT_DOUBLE_EQ((Tv - net.forward(Uv)).squaredNorm() / static_cast<double>(Tv.size()), best);
  EXPECT_LT(best, r.history.back().validation_mse);
}

TEST(LevenbergMarquardt, OneEpochTakesTheDampedGaussNewtonStep) {
  const Problem p = smooth(50, 0.0, 8);
  Mlp net(2, 4, 1);
  net.init_nguyen_widrow(9);
  const Mlp start = net;
  Division all;
  for (long i = 0; i < 50; ++i) all.train.push_back(i);
  LmOptions o;
  o.epochs = 1;
  const LmResult r = train_lm(net, p.U, p.T, all, o);
  ASSERT_EQ(r.epochs, 1);
  // dw = (J^T J + mu I)^-1 J^T e with the first mu that lowers the mse (mu_k = 1e-3 * 10^k)
  Eigen::MatrixXd J(50, start.n_weights()), Y(1, 50), Hw, Gw;
  start.jacobian(p.U, J, Y, Hw, Gw);
  const Eigen::VectorXd e = (p.T - Y).transpose();
  const double mu = r.mu_final / o.mu_dec;
  const Eigen::MatrixXd A = J.transpose() * J + mu * Eigen::MatrixXd::Identity(start.n_weights(), start.n_weights());
  const Eigen::VectorXd expected = start.weights() + A.llt().solve(J.transpose() * e);
  EXPECT_LT((net.weights() - expected).norm(), 1e-9 * expected.norm());
}

TEST(LevenbergMarquardt, ChunkedNormalEquationsEqualTheWholeJacobian) {
  const Problem p = smooth(37, 0.1, 10);
  Mlp net(2, 5, 1);
  net.init_nguyen_widrow(11);
  NormalEquations small(net, 4), large(net, 1000);
  small.compute(net, p.U, p.T);
  large.compute(net, p.U, p.T);
  const Eigen::MatrixXd a = small.JtJ().triangularView<Eigen::Lower>(), b = large.JtJ().triangularView<Eigen::Lower>();
  EXPECT_LT((a - b).norm(), 1e-12 * b.norm());
  EXPECT_LT((small.Jte() - large.Jte()).norm(), 1e-12 * large.Jte().norm());
  EXPECT_NEAR(small.sse(), (p.T - net.forward(p.U)).squaredNorm(), 1e-12);
}

TEST(LevenbergMarquardt, SameSeedGivesBitIdenticalWeights) {
  const Problem p = smooth(100, 0.05, 12);
  auto run = [&] {
    Mlp net(2, 8, 1);
    net.init_nguyen_widrow(13);
    train_lm(net, p.U, p.T, divide_random(100, {}, 14), LmOptions{});
    return net.weights();
  };
  EXPECT_EQ(run(), run());
}

TEST(LevenbergMarquardt, ReportsEachStopReason) {
  const Problem p = smooth(40, 0.0, 15);
  const Division d = divide_random(40, {}, 16);
  auto reason = [&](LmOptions o) {
    Mlp net(2, 3, 1);
    net.init_nguyen_widrow(17);
    return train_lm(net, p.U, p.T, d, o).stop_reason;
  };
  LmOptions o;
  o.epochs = 0;
  EXPECT_EQ(reason(o), "maximum epoch reached");
  o = {};
  o.min_grad = 1e6;
  EXPECT_EQ(reason(o), "minimum gradient reached");
  o = {};
  o.mu = o.mu_max = 1e10;
  EXPECT_EQ(reason(o), "maximum mu reached");
  o = {};
  o.goal = 1e3;
  EXPECT_EQ(reason(o), "performance goal met");
  o = {};
  o.max_fail = 0;
  EXPECT_THROW(reason(o), std::invalid_argument);
}

}  // namespace
}  // namespace softloop::learn
