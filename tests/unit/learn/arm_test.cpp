// Babbling on the real single-section arm (physics library): the recorded data follow the sample
// convention, and both forward models learned from a short babble predict unseen babbling in free run
// far better than the workspace size. (The full 70 s study is in the README.)
#include <gtest/gtest.h>

#include <cmath>

#include "control/learned_models.hpp"
#include "learn/babbling.hpp"
#include "learn/evaluate.hpp"
#include "learn/recorder.hpp"
#include "learn/training.hpp"
#include "rod/config.hpp"
#include "sim/simulator.hpp"

namespace softloop::learn {
namespace {

struct Arm {
  Arm() : model(rod::load_model(std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/configs/octopus-1section.pbtxt")),
          sim(model) {
    lo.resize(model->n_tendons());
    hi.resize(model->n_tendons());
    for (int j = 0; j < model->n_tendons(); ++j) {
      lo[j] = model->tendon(j).tension_min;
      hi[j] = model->tendon(j).tension_max;
    }
  }
  Dataset babble(double seconds, std::uint64_t seed) {
    BabblingOptions o;
    o.horizon_s = seconds + 1;
    BabblingSignal s(model->n_tendons(), lo, hi, o, seed);
    return record(sim, [&](double t) { return s.at(t); }, std::lround(seconds * 100) + 1, 0.01, lo, hi, "arm test");
  }
  std::shared_ptr<const rod::RodModel> model;
  sim::Simulator sim;
  Eigen::VectorXd lo, hi;
};

double extent(const Dataset& d) {
  return (d.tip_position.rowwise().maxCoeff() - d.tip_position.rowwise().minCoeff()).norm();
}

TEST(Arm, BabblingRecordsTheArmAndBothForwardModelsPredictItInFreeRun) {
  Arm arm;
  const Dataset train = arm.babble(20.0, 1), check = arm.babble(5.0, 2);
  ASSERT_EQ(train.n_samples(), 2001);
  EXPECT_EQ(train.n_tendons(), 3);
  // starts at the unloaded equilibrium with the tendons relaxed, and moves by centimetres
  EXPECT_EQ(train.tension.col(0), arm.lo);
  EXPECT_GT(extent(train), 0.02);
  for (Eigen::Index i = 0; i < train.n_samples(); ++i) {
    EXPECT_TRUE((train.tension.col(i).array() >= arm.lo.array()).all());
    EXPECT_TRUE((train.tension.col(i).array() <= arm.hi.array()).all());
  }

  TrainOptions o;
  o.hidden = 12;
  o.lm.epochs = 25;
  o.seed = 1;
  double free_run_rss[2] = {0, 0};  // [m] forward1, forward2
  for (ModelKind kind : {ModelKind::forward1, ModelKind::forward2}) {
    o.kind = kind;
    const TrainedModel m = train_model(train, std::string(64, '0'), o);
    const ForwardEvaluation e = evaluate_forward(m, check);
    std::printf("%s: one-step RSS %.3g mm, free-run RSS %.3g mm, extent %.3g mm\n", to_string(kind).c_str(),
                1e3 * e.one_step.rss_m, 1e3 * e.free_run.rss_m, 1e3 * extent(check));
    EXPECT_LT(e.free_run.rss_m, 0.25 * extent(check)) << to_string(kind);
    EXPECT_LT(e.one_step.rss_m, 0.02 * extent(check)) << to_string(kind);
    free_run_rss[kind == ModelKind::forward1 ? 0 : 1] = e.free_run.rss_m;
  }
  // The main learning finding (README, Learning): on this lightly damped arm the second-order model is better in
  // free run than the first-order one (here, 20 s of babbling and 25 epochs: 1.06 against 2.26 mm; the full study's
  // 0.30 against 12.6 mm is checked by deploy/results.sh learning).
  EXPECT_LT(1.5 * free_run_rss[1], free_run_rss[0]) << "forward2 is not better than forward1 in free run";
}

// The paper's inverse model (x_i, x_{i+1}) -> tau_i learned on the arm, used through the controller's interface
// (control::LearnedInverseModel): on unseen babbling it predicts the applied tensions far better than their mean.
TEST(Arm, LearnedInverseModelPredictsTheAppliedTensionsOfUnseenBabbling) {
  Arm arm;
  const Dataset train = arm.babble(20.0, 1), check = arm.babble(5.0, 2);
  TrainOptions o;
  o.kind = ModelKind::inverse;
  o.hidden = 12;
  o.lm.epochs = 25;
  o.seed = 1;
  const control::LearnedInverseModel inverse(train_model(train, std::string(64, '0'), o));
  EXPECT_EQ(inverse.order(), 1);
  EXPECT_EQ(inverse.n_tendons(), 3);
  const Eigen::VectorXd mean = check.tension.rowwise().mean();
  double sq = 0, sq_mean = 0;
  Eigen::VectorXd tau(3);
  const Eigen::Index n = check.n_samples() - 1;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d x = check.tip_position.col(i), x_next = check.tip_position.col(i + 1);
    inverse.tensions(x, x, x_next, tau);
    sq += (tau - check.tension.col(i)).squaredNorm() / 3;
    sq_mean += (mean - check.tension.col(i)).squaredNorm() / 3;
  }
  const double rms = std::sqrt(sq / n), rms_mean = std::sqrt(sq_mean / n);
  std::printf("inverse on unseen babbling: rms %.3f N (the mean tension: %.3f N)\n", rms, rms_mean);
  EXPECT_LT(rms, 0.3 * rms_mean);
  EXPECT_LT(rms, 0.3);  // [N] of a 0-3 N range (the full 70 s study: 0.083 N, deploy/results.sh learning)
}

}  // namespace
}  // namespace softloop::learn
