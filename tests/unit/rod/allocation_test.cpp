// No allocation in the physics right-hand side: malloc (which Eigen and operator new both use) is
// interposed and counted while the terms of both models' right-hand sides (and the first-order residual's forces and
// Jacobian) are evaluated on preallocated RodData.
#include "rod/config.hpp"
#include "rod/data.hpp"
#include "rod/dynamics.hpp"
#include "rod/force_jacobian.hpp"
#include "rod/kinematics.hpp"
#include "rod/recursive_forces.hpp"
#include "rod/tendon.hpp"
#include "sim/first_order.hpp"
#include "test_models.hpp"

#include <gtest/gtest.h>

#include "../malloc_counter.hpp"

namespace softloop::rod {
namespace {

TEST(Allocation, RightHandSideTermsAllocateNothing) {
  {
    const long before = softloop::test::allocations();
    Eigen::VectorXd probe(10);
    probe.setZero();
    ASSERT_GT(softloop::test::allocations() - before, 0) << "the counter must see Eigen's allocations";
  }
  for (const char* name : {"octopus-1section.pbtxt", "octopus-4section-tapered.pbtxt"}) {
    const auto m = load_model(test::config_path(name));
    RodData data(*m);
    sim::FirstOrderSolver first_order(*m);
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(m->n_q(), 0.2);
    Eigen::VectorXd q_dot = Eigen::VectorXd::Constant(m->n_q(), 0.5), f = Eigen::VectorXd::Constant(m->n_q(), 1e-3);
    Eigen::VectorXd T = Eigen::VectorXd::Constant(m->n_tendons(), 1.0), F(m->n_q());
    Eigen::MatrixXd dF(m->n_q(), m->n_q());
    auto count = [](auto&& call) {
      const long before = softloop::test::allocations();
      call();
      return softloop::test::allocations() - before;
    };
    EXPECT_EQ(count([&] { forward_kinematics(*m, q, q_dot, data); }), 0) << name;
    EXPECT_EQ(count([&] { dynamics(*m, q, q_dot, data); }), 0) << name;
    EXPECT_EQ(count([&] { tendon_forces(*m, q, T, data.tau); }), 0) << name;
    EXPECT_EQ(count([&] { static_forces(*m, q, data); }), 0) << name;
    EXPECT_EQ(count([&] { drag_force(*m, data, q_dot, F, &dF); }), 0) << name;
    EXPECT_EQ(count([&] { EXPECT_TRUE(first_order.solve(data, f, q_dot)); }), 0) << name;
    // the first-order residual's recursive forces and RODASPR2's Jacobian pass
    RecursiveForceData recursive(*m);
    ForceJacobianData jacobian(*m);
    Eigen::MatrixXd dQ(m->n_q(), m->n_q());
    EXPECT_EQ(count([&] { recursive_forces(*m, q, q_dot, recursive, F); }), 0) << name;
    EXPECT_EQ(count([&] { force_jacobian(*m, q, q_dot, data, jacobian, F, dQ, dF); }), 0) << name;
    EXPECT_EQ(count([&] { tendon_jacobian(*m, q, T, dQ); }), 0) << name;
  }
}

}  // namespace
}  // namespace softloop::rod
