// No allocation in the whole integration loop: after a warm-up, Simulator::advance (CVODE's stepping with every
// callback it makes: right-hand side, Newton matrix, linear solves) and set_tensions (a real input change
// re-initializes the integrator) allocate nothing. malloc (which Eigen and operator new both use) is counted.
#include "sim/simulator.hpp"

#include "rod/config.hpp"
#include "../rod/test_models.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../malloc_counter.hpp"  // after every other header: it defines malloc

namespace softloop::sim {
namespace {

class AdvanceAllocation : public ::testing::TestWithParam<std::tuple<const char*, Dynamics, Method>> {};

TEST_P(AdvanceAllocation, NothingAfterTheWarmUp) {
  const auto [config, dynamics, method] = GetParam();
  Simulator sim(rod::load_model(test::config_path(config)), {.dynamics = dynamics, .method = method});
  Eigen::VectorXd T = Eigen::VectorXd::Zero(sim.model().n_tendons());
  const auto drive = [&](int from, int to) {
    for (int k = from; k < to; ++k) {
      T(0) = 1.5 + std::sin(0.3 * k);  // a new input every 10 ms, as under 100 Hz babbling
      T(T.size() - 1) = 0.5 + 0.5 * std::cos(0.2 * k);
      sim.set_tensions(T);
      ASSERT_TRUE(sim.advance(0.01).ok());
    }
  };
  drive(0, 10);
  const long before = softloop::test::allocations();
  const long steps_before = sim.stats().steps;
  drive(10, 60);
  const long allocated = softloop::test::allocations() - before;
  EXPECT_GT(sim.stats().steps - steps_before, 50) << "the solver stepped";
  EXPECT_EQ(allocated, 0) << config << " " << to_string(dynamics) << " " << to_string(method);
  // the right-hand side on its own (physics_bench times it)
  const int n = sim.model().n_q();
  Eigen::VectorXd y(dynamics == Dynamics::second_order ? 2 * n : n), y_dot(y.size());
  y.setConstant(0.2);
  const long before_rhs = softloop::test::allocations();
  EXPECT_TRUE(sim.right_hand_side(y, y_dot));
  EXPECT_EQ(softloop::test::allocations() - before_rhs, 0) << config << " " << to_string(dynamics);
}

std::string case_name(const ::testing::TestParamInfo<std::tuple<const char*, Dynamics, Method>>& info) {
  return std::string(std::get<0>(info.param)[8] == '1' ? "OneSection" : "FourSections") +
         (std::get<1>(info.param) == Dynamics::second_order ? "Second" : "First") + "_" +
         to_string(std::get<2>(info.param));
}

INSTANTIATE_TEST_SUITE_P(
    ArmsModelsMethods, AdvanceAllocation,
    ::testing::Combine(::testing::Values("octopus-1section.pbtxt", "octopus-4section-tapered.pbtxt"),
                       ::testing::Values(Dynamics::second_order, Dynamics::first_order),
                       ::testing::Values(Method::bdf, Method::esdirk, Method::rosenbrock_w)),
    case_name);
// IDA and RODASPR2 integrate the first-order model only
INSTANTIATE_TEST_SUITE_P(ArmsFirstOrderOnly, AdvanceAllocation,
                         ::testing::Combine(::testing::Values("octopus-1section.pbtxt", "octopus-4section-tapered.pbtxt"),
                                            ::testing::Values(Dynamics::first_order),
                                            ::testing::Values(Method::ida, Method::rodas)),
                         case_name);

TEST(AdvanceAllocation, TheCounterSeesAllocations) {
  const long before = softloop::test::allocations();
  Eigen::VectorXd probe(10);
  probe.setZero();
  EXPECT_GT(softloop::test::allocations() - before, 0);
}

}  // namespace
}  // namespace softloop::sim
