// The trained networks seen through the laws' interfaces: input layout of the second-order inverse, the forward
// models' analytic Jacobians against central differences, the law built from a model of the right kind only, and
// Controller::step with every law on learned models allocating nothing.
#include <cmath>

#include <gtest/gtest.h>

#include "control/controller.hpp"
#include "control/learned_models.hpp"
#include "learn/training.hpp"

#include "../malloc_counter.hpp"  // after every other header: it defines malloc

namespace softloop::control {
namespace {

learn::Dataset dataset() {
  learn::Dataset d;
  d.sample_period_s = 0.01;
  const long n = 80;
  d.tension.resize(3, n);
  d.tip_position.resize(3, n);
  for (long i = 0; i < n; ++i) {
    d.tension.col(i) << 1.0 + std::sin(0.1 * i), 1.0 + std::cos(0.13 * i), 0.5 + 0.4 * std::sin(0.05 * i);
    d.tip_position.col(i) << 0.1 + 0.01 * std::sin(0.1 * i), 0.01 * std::cos(0.07 * i), -0.02 + 0.003 * std::sin(0.02 * i);
  }
  d.tension_min = Eigen::VectorXd::Zero(3);
  d.tension_max = Eigen::VectorXd::Constant(3, 2.0);
  d.source = "unit test";
  return d;
}

learn::TrainedModel trained(learn::ModelKind kind) {
  learn::TrainOptions o;
  o.kind = kind;
  o.hidden = 6;
  o.lm.epochs = 3;
  return learn::train_model(dataset(), std::string(64, 'a'), o);
}

TEST(LearnedModels, TheSecondOrderInverseSeesThePreviousPosition) {
  const learn::TrainedModel m = trained(learn::ModelKind::inverse2);
  const learn::Regression r = learn::make_regression(dataset(), learn::ModelKind::inverse2);
  ASSERT_EQ(r.U.rows(), 9);
  EXPECT_EQ(r.first_sample, 1);
  const LearnedInverseModel inv(m);
  EXPECT_EQ(inv.order(), 2);
  // column c: (x_i, x_{i-1}, x_{i+1}) -> tau_i with i = c + 1
  const Eigen::Matrix<double, 9, 1> u = r.U.col(10);
  Eigen::VectorXd tau(3);
  inv.tensions(u.head<3>(), u.segment<3>(3), u.tail<3>(), tau);
  EXPECT_LT((tau - m.predict(r.U.col(10))).norm(), 1e-12);
  Eigen::VectorXd other(3);
  inv.tensions(u.head<3>(), u.head<3>(), u.tail<3>(), other);
  EXPECT_GT((tau - other).norm(), 1e-9);  // x_{i-1} matters
}

TEST(LearnedModels, ForwardJacobiansMatchCentralDifferences) {
  for (const auto kind : {learn::ModelKind::forward1, learn::ModelKind::forward2}) {
    const LearnedForwardModel f(trained(kind));
    const Eigen::Vector3d x(0.1, 0.004, -0.018), xp(0.099, 0.0045, -0.0182);
    const Eigen::Vector3d tau(1.1, 0.7, 0.4);
    Eigen::Vector3d y;
    Eigen::Matrix3d A, B;
    Eigen::MatrixXd C(3, 3);
    f.predict(x, xp, tau, y, A, B, C);
    Eigen::Vector3d y0;
    f.predict(x, xp, tau, y0);
    EXPECT_LT((y - y0).norm(), 1e-15 * y0.norm());  // the same to rounding (the two paths fuse differently)
    const double eps = 1e-6;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d p, q;
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(j) * eps;
      f.predict(x + e, xp, tau, p);
      f.predict(x - e, xp, tau, q);
      EXPECT_LT((A.col(j) - (p - q) / (2 * eps)).norm(), 1e-6 * (1 + A.norm())) << learn::to_string(kind);
      f.predict(x, xp + e, tau, p);
      f.predict(x, xp - e, tau, q);
      EXPECT_LT((B.col(j) - (p - q) / (2 * eps)).norm(), 1e-6 * (1 + B.norm())) << learn::to_string(kind);
      const Eigen::Vector3d et = Eigen::Vector3d::Unit(j) * 1e-4;
      f.predict(x, xp, tau + et, p);
      f.predict(x, xp, tau - et, q);
      EXPECT_LT((C.col(j) - (p - q) / 2e-4).norm(), 1e-6 * (1 + C.norm())) << learn::to_string(kind);
    }
    if (kind == learn::ModelKind::forward1) {
      EXPECT_EQ(B, Eigen::Matrix3d::Zero());
    }
  }
}

TEST(LearnedModels, ALawRefusesAModelOfAnotherKind) {
  LawOptions o;
  o.kind = LawKind::mpc;
  try {
    make_law(o, trained(learn::ModelKind::inverse), "inverse.pb");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "inverse.pb: the mpc law needs a forward2 model, not an inverse model");
  }
  EXPECT_EQ(make_law(o, trained(learn::ModelKind::forward2), "f2")->kind(), LawKind::mpc);
  o.kind = LawKind::inverse2;
  EXPECT_EQ(make_law(o, trained(learn::ModelKind::inverse2), "i2")->kind(), LawKind::inverse2);
}

TEST(LearnedModels, ControllerStepAllocatesNothingWithAnyLaw) {
  {
    const long before = test::allocations();
    Eigen::VectorXd probe(10);
    probe.setZero();
    ASSERT_GT(test::allocations() - before, 0) << "the counter must see Eigen's allocations";
  }
  const TendonRange range{Eigen::VectorXd::Zero(3), Eigen::VectorXd::Constant(3, 2.0)};
  for (const LawKind kind : {LawKind::paper, LawKind::integral, LawKind::inverse2, LawKind::mpc}) {
    LawOptions o;
    o.kind = kind;
    o.integral_gain = 5.0;
    const learn::ModelKind model = learn::parse_model_kind(required_model(kind));
    ControllerOptions co;
    co.actuation_latency_ns = 20'000'000;
    Controller c(make_law(o, trained(model), "m"), range, co);
    const learn::Dataset d = dataset();
    auto feed = [&](long k) {
      const std::int64_t t = k * 10'000'000;
      c.on_measurement(t, t, d.tip_position.col(k % d.n_samples()));
      c.on_setpoint(t, d.tip_position.col((k + 5) % d.n_samples()));
      return c.step(t).reason;
    };
    for (long k = 0; k < 5; ++k) feed(k);  // first steps: warm start, history
    const long before = test::allocations();
    for (long k = 5; k < 60; ++k) EXPECT_EQ(feed(k), Reason::control);
    EXPECT_EQ(test::allocations() - before, 0) << to_string(kind);
  }
}

}  // namespace
}  // namespace softloop::control
