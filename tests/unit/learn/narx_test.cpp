// The NARX models on systems with known order: the tool must learn a first-order system to near the
// precision a tansig network allows and tell a lightly damped second-order system from a first-order one.
#include <gtest/gtest.h>

#include <cstdio>

#include "learn/babbling.hpp"
#include "learn/evaluate.hpp"
#include "learn/recorder.hpp"
#include "learn/training.hpp"
#include "synthetic.hpp"

namespace softloop::learn {
namespace {

template <class Sim>
Dataset babble(Sim& sim, long n, std::uint64_t seed, double hold_min = 0.2, double hold_max = 1.0) {
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(3), hi = Eigen::VectorXd::Constant(3, 2.0);
  BabblingOptions o;
  o.hold_min_s = hold_min;
  o.hold_max_s = hold_max;
  BabblingSignal signal(3, lo, hi, o, seed);
  return record(sim, [&](double t) { return signal.at(t); }, n, 0.01, lo, hi, "synthetic");
}

TEST(Narx, FirstOrderLinearSystemLearnedToNearMachinePrecision) {
  test::FirstOrderLinear sim;
  const Dataset data = babble(sim, 1500, 7);
  TrainOptions o;
  o.kind = ModelKind::forward1;
  o.hidden = 8;
  o.lm.epochs = 300;
  o.lm.max_fail = 1000;  // noise-free data: let it converge
  o.seed = 3;
  const TrainedModel m = train_model(data, std::string(64, '0'), o);
  const ForwardEvaluation e = evaluate_forward(m, data);
  const double range = (data.tip_position.rowwise().maxCoeff() - data.tip_position.rowwise().minCoeff()).norm();
  std::printf("first-order: epochs %u (%s), train mse %.3g, one-step rmse %.3g m, free-run rmse %.3g m, range %.3g m\n",
              m.report.epochs(), m.report.stop_reason().c_str(), m.report.train_mse(), e.one_step.rmse_m,
              e.free_run.rmse_m, range);
  // A tansig network only approaches a linear map as its hidden activations shrink, so the attainable
  // error is set by that curvature and trainlm's min_grad, not by round-off: ~1e-7 of the range.
  // The README: one-step rms ~2e-7 of the range, train mse ~1e-13 (asserted within 3x).
  EXPECT_LT(m.report.train_mse(), 3e-13);
  EXPECT_LT(e.one_step.rmse_m, 6e-7 * range);
  EXPECT_LT(e.free_run.rmse_m, 1e-5 * range);
}

TEST(Narx, SecondOrderModelPredictsLightlyDampedSystemBetterInFreeRun) {
  test::SecondOrderOscillator sim;
  const Dataset train = babble(sim, 2500, 11, 0.1, 0.6);
  const Dataset check = babble(sim, 800, 12, 0.1, 0.6);
  TrainOptions o;
  o.hidden = 10;
  o.lm.epochs = 60;
  o.seed = 5;
  o.kind = ModelKind::forward1;
  const TrainedModel m1 = train_model(train, std::string(64, '0'), o);
  o.kind = ModelKind::forward2;
  const TrainedModel m2 = train_model(train, std::string(64, '0'), o);
  const ForwardEvaluation e1 = evaluate_forward(m1, check), e2 = evaluate_forward(m2, check);
  std::printf("oscillator free-run rss: first order %.3g m, second order %.3g m (one-step %.3g / %.3g m)\n",
              e1.free_run.rss_m, e2.free_run.rss_m, e1.one_step.rss_m, e2.one_step.rss_m);
  EXPECT_LT(e2.free_run.rss_m * 16.0 / 3.0, e1.free_run.rss_m);  // the README: ~16x smaller (asserted within 3x)
  EXPECT_LT(e2.one_step.rss_m * 5.0, e1.one_step.rss_m);
}

}  // namespace
}  // namespace softloop::learn
