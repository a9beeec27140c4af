// The work the Simulator does per simulated second under random tendon babbling sampled at 100 Hz, water on:
// the single-section arm (6 DoF) and the tapered 4-section arm (24 DoF), second- and first-order models, each
// integration method (CVODE BDF, the default; ARKODE ESDIRK; the ROS34PW2 W-method; IDA and RODASPR2 on the
// first-order model's residual); and the cost of one right-hand side.
//
//   build/bin/physics_bench                                   # all
//   build/bin/physics_bench --benchmark_filter=Babbling
//
// Babbling counters, all per simulated second except the last three:
//   steps, rhs, jac, lu    integrator steps, right-hand sides (those of difference-quotient Jacobians included),
//                          Jacobians, factorizations of the Newton matrix
//   proj                   the Rosenbrock methods, first order: rates re-solved from eq. 3 after a rejection
//                          (SolverStats::projections)
//   rhs_us                 the cost of one right-hand side of this model [us] (Simulator::right_hand_side),
//                          timed in the same process
//   res_us                 first order: the cost of one residual of eq. 3 [us] (Simulator::first_order_residual,
//                          what IDA and the Rosenbrock methods evaluate instead; their "rhs" counts these)
//   work                   CPU time per simulated second / rhs_us: the total work in right-hand-side equivalents
//   tip_err_um             max over the 300 samples of |tip - tip of the tight solution| [um]; the tight
//                          solution: CVODE BDF, rel 1e-9, abs 1e-11 (rates 1e-11), the same inputs
//   rtf                    real-time factor (simulated seconds per CPU second)
#include "babbling.hpp"
#include "rod/config.hpp"
#include "rod/data.hpp"
#include "rod/dynamics.hpp"
#include "rod/force_jacobian.hpp"
#include "rod/tendon.hpp"
#include "sim/simulator.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <map>
#include <vector>

namespace {

using namespace softloop;

std::shared_ptr<const rod::RodModel> model(const std::string& name) {
  return rod::load_model(std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/configs/" + name);
}

using bench::Babbling;
using bench::kDt;
using bench::kSamples;

// The tip positions after each sample of one babbling run (seed 42).
std::vector<Eigen::Vector3d> run(sim::Simulator& sim) {
  Babbling babble(sim.model(), 42);
  std::vector<Eigen::Vector3d> tip;
  tip.reserve(kSamples);
  sim.reset();
  for (int k = 0; k < kSamples; ++k) {
    sim.set_tensions(babble.at(k));
    const sim::StepResult r = sim.advance(kDt);
    if (!r.ok()) return {};
    tip.push_back(sim.tip_pose().position);
  }
  return tip;
}

// The tight solution, once per arm and model.
const std::vector<Eigen::Vector3d>& tight_solution(const std::string& name, sim::Dynamics dyn) {
  static std::map<std::pair<std::string, sim::Dynamics>, std::vector<Eigen::Vector3d>> cache;
  auto it = cache.find({name, dyn});
  if (it != cache.end()) return it->second;
  sim::Simulator sim(model(name), {.dynamics = dyn, .method = sim::Method::bdf, .rel_tol = 1e-9, .abs_tol = 1e-11,
                                   .rate_abs_tol = 1e-11, .max_steps = 10000000});
  return cache[{name, dyn}] = run(sim);
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// The CPU cost of one call of evaluate(i) [us]: the median of 5 batches of 2000 calls, i = 0..1999 in each.
template <typename Evaluate>
double median_cost_us(Evaluate evaluate) {
  std::vector<double> batch;
  constexpr int kEvals = 2000;  // even: as many calls of each of two alternating states
  for (int b = 0; b < 5; ++b) {
    const double c0 = cpu_seconds();
    for (int i = 0; i < kEvals; ++i) evaluate(i);
    batch.push_back((cpu_seconds() - c0) / kEvals * 1e6);
  }
  std::sort(batch.begin(), batch.end());
  return batch[2];
}

// One right-hand side of the Simulator (Simulator::right_hand_side, the function the integrator calls) at
// babbling-like states [us]: every strain 0.3 from the reference (and strain rates 0.7 /s, second order), 1 N on
// every tendon. The evaluations alternate between this state and one 1e-3 away in q, so that the first-order drag
// Newton starts, as inside a step, from the rate at a nearby state.
double rhs_cost_us(const std::shared_ptr<const rod::RodModel>& m, sim::Dynamics dyn) {
  sim::Simulator sim(m, {.dynamics = dyn});
  sim.set_tensions(Eigen::VectorXd::Constant(m->n_tendons(), 1.0));
  const int n = m->n_q();
  const int n_state = dyn == sim::Dynamics::second_order ? 2 * n : n;
  Eigen::VectorXd y_a = Eigen::VectorXd::Constant(n_state, 0.3);
  if (dyn == sim::Dynamics::second_order) y_a.tail(n).setConstant(0.7);
  Eigen::VectorXd y_b = y_a;
  y_b.head(n).array() += 1e-3;
  Eigen::VectorXd y_dot(n_state);
  sim.right_hand_side(y_b, y_dot);
  return median_cost_us([&](int i) {
    sim.right_hand_side(i % 2 == 0 ? y_a : y_b, y_dot);
    benchmark::DoNotOptimize(y_dot.data());
  });
}

// One first-order residual (Simulator::first_order_residual) at the states of rhs_cost_us, q_dot 0.7 /s [us].
double residual_cost_us(const std::shared_ptr<const rod::RodModel>& m) {
  sim::Simulator sim(m, {.dynamics = sim::Dynamics::first_order});
  sim.set_tensions(Eigen::VectorXd::Constant(m->n_tendons(), 1.0));
  const int n = m->n_q();
  Eigen::VectorXd q_a = Eigen::VectorXd::Constant(n, 0.3), q_b = q_a, rate = Eigen::VectorXd::Constant(n, 0.7), r(n);
  q_b.array() += 1e-3;
  return median_cost_us([&](int i) {
    sim.first_order_residual(i % 2 == 0 ? q_a : q_b, rate, r);
    benchmark::DoNotOptimize(r.data());
  });
}

// Args: (method: 0 ROS34PW2 W-method, 1 CVODE BDF, 2 ARKODE ESDIRK, 3 IDA, 4 RODASPR2 (3, 4: first order);
// variant). Variant 0:
// the default tolerances (rel 1e-4, abs 1e-6, rates 1e-2); BDF variant 1: without re-initialization at input
// changes; ESDIRK variants 3, 5: the ESDIRK of that order; other variants v >= 2: every tolerance v / 10 times the
// default (3: 0.3 times, rel 3e-5; 30: rel 3e-4, abs 3e-6, rates 3e-2; 100: 10x looser; 300: 30x looser).
void babbling(benchmark::State& state, const std::string& name, sim::Dynamics dyn) {
  const auto m = model(name);
  sim::SolverOptions options;
  options.dynamics = dyn;
  options.method = state.range(0) == 1   ? sim::Method::bdf
                   : state.range(0) == 2 ? sim::Method::esdirk
                   : state.range(0) == 3 ? sim::Method::ida
                   : state.range(0) == 4 ? sim::Method::rodas
                                         : sim::Method::rosenbrock_w;
  if (options.method == sim::Method::bdf && state.range(1) == 1) options.reinit_on_input_change = false;
  const bool esdirk_order = options.method == sim::Method::esdirk && (state.range(1) == 3 || state.range(1) == 5);
  if (esdirk_order) options.esdirk_order = static_cast<int>(state.range(1));
  if (state.range(1) >= 2 && !esdirk_order) {
    // v / 10 times rel 1e-4 and abs 1e-6 (rates: 1e4 abs_tol), each the double nearest to its decimal value
    options.rel_tol = static_cast<double>(state.range(1)) / 1e5;
    options.abs_tol = static_cast<double>(state.range(1)) / 1e7;
  }
  const std::vector<Eigen::Vector3d>& tight = tight_solution(name, dyn);
  sim::Simulator sim(m, options);
  std::vector<Eigen::Vector3d> tip;
  double simulated = 0.0, cpu = 0.0;
  sim::SolverStats before = sim.stats();
  for (auto _ : state) {
    const double c0 = cpu_seconds();
    tip = run(sim);
    cpu += cpu_seconds() - c0;
    if (tip.size() != static_cast<std::size_t>(kSamples)) {
      state.SkipWithError("simulation failed");
      return;
    }
    simulated += kSamples * kDt;
  }
  const sim::SolverStats s = sim.stats();
  double err = 0.0;
  for (int k = 0; k < kSamples && k < static_cast<int>(tight.size()); ++k)
    err = std::max(err, (tip[static_cast<std::size_t>(k)] - tight[static_cast<std::size_t>(k)]).norm());
  const double rhs_us = rhs_cost_us(m, dyn);
  state.counters["rtf"] = simulated / cpu;
  state.counters["steps"] = static_cast<double>(s.steps - before.steps) / simulated;
  state.counters["rhs"] = static_cast<double>(s.rhs_evals - before.rhs_evals) / simulated;
  state.counters["jac"] = static_cast<double>(s.jac_evals - before.jac_evals) / simulated;
  state.counters["lu"] = static_cast<double>(s.lin_setups - before.lin_setups) / simulated;
  state.counters["proj"] = static_cast<double>(s.projections - before.projections) / simulated;
  state.counters["rhs_us"] = rhs_us;
  if (dyn == sim::Dynamics::first_order) state.counters["res_us"] = residual_cost_us(m);
  state.counters["work"] = cpu / simulated * 1e6 / rhs_us;
  state.counters["tip_err_um"] = err * 1e6;
}

void BM_Babbling_1section_second(benchmark::State& s) { babbling(s, "octopus-1section.pbtxt", sim::Dynamics::second_order); }
void BM_Babbling_1section_first(benchmark::State& s) { babbling(s, "octopus-1section.pbtxt", sim::Dynamics::first_order); }
void BM_Babbling_4section_second(benchmark::State& s) { babbling(s, "octopus-4section-tapered.pbtxt", sim::Dynamics::second_order); }
void BM_Babbling_4section_first(benchmark::State& s) { babbling(s, "octopus-4section-tapered.pbtxt", sim::Dynamics::first_order); }
#define SOFTLOOP_BABBLING_ARGS ->Args({1, 0})->Args({1, 1})->Args({2, 0})->Args({2, 30})->Args({0, 0})->Args({0, 30})->Unit(benchmark::kMillisecond)->Iterations(3)
// second order: also ESDIRK 30x looser and BDF at 0.3 times (rel 3e-5) (the cheapest settings within 10 um found for the arms);
// first order: also IDA, the W-method 10x looser, and RODASPR2 (1 section up to 300x looser: one step per interval)
BENCHMARK(BM_Babbling_1section_second) SOFTLOOP_BABBLING_ARGS->Args({2, 300});
BENCHMARK(BM_Babbling_1section_first) SOFTLOOP_BABBLING_ARGS->Args({3, 0})->Args({3, 100})->Args({0, 100})->Args({4, 0})->Args({4, 100})->Args({4, 1000})->Args({4, 3000});
BENCHMARK(BM_Babbling_4section_second) SOFTLOOP_BABBLING_ARGS->Args({1, 3});
BENCHMARK(BM_Babbling_4section_first) SOFTLOOP_BABBLING_ARGS->Args({3, 0})->Args({3, 30})->Args({4, 0})->Args({4, 100})->Args({4, 200})->Args({4, 250})->Args({4, 300})->Args({4, 1000})->Args({4, 3000});

// One second-order right-hand side's terms: kinematics, M, C q_dot, forces, tendons (the LLT solve excluded).
void rhs_terms(benchmark::State& state, const std::string& name) {
  const auto m = model(name);
  rod::RodData data(*m);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(m->n_q(), 0.3), q_dot = Eigen::VectorXd::Constant(m->n_q(), 0.7);
  Eigen::VectorXd T = Eigen::VectorXd::Constant(m->n_tendons(), 1.0);
  for (auto _ : state) {
    rod::dynamics(*m, q, q_dot, data);
    rod::tendon_forces(*m, q, T, data.tau);
    benchmark::DoNotOptimize(data.M.data());
    benchmark::DoNotOptimize(data.tau.data());
  }
}
void BM_RhsTerms_1section(benchmark::State& s) { rhs_terms(s, "octopus-1section.pbtxt"); }
void BM_RhsTerms_4section(benchmark::State& s) { rhs_terms(s, "octopus-4section-tapered.pbtxt"); }
BENCHMARK(BM_RhsTerms_1section);
BENCHMARK(BM_RhsTerms_4section);

// The analytic dF/dq that RODASPR2 evaluates at every step: d(F_gravity + F_tip + F_drag)/dq (with the forces and
// dF_drag/dq_dot from the same pass) and dtau/dq, at
// the state of rhs_terms, on the kinematics the residual at that state leaves (compare res_us: the forward
// differences it replaces took n residuals).
void force_jacobian_cost(benchmark::State& state, const std::string& name) {
  const auto m = model(name);
  rod::RodData data(*m);
  rod::ForceJacobianData work(*m);
  const int n = m->n_q();
  Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 0.3), q_dot = Eigen::VectorXd::Constant(n, 0.7);
  Eigen::VectorXd T = Eigen::VectorXd::Constant(m->n_tendons(), 1.0);
  Eigen::MatrixXd dQ(n, n), dQ_dv(n, n), dtau(n, n);
  Eigen::VectorXd Q(n);
  rod::static_forces(*m, q, data);
  for (auto _ : state) {
    rod::force_jacobian(*m, q, q_dot, data, work, Q, dQ, dQ_dv);
    rod::tendon_jacobian(*m, q, T, dtau);
    benchmark::DoNotOptimize(dQ.data());
    benchmark::DoNotOptimize(dtau.data());
  }
}
void BM_ForceJacobian_1section(benchmark::State& s) { force_jacobian_cost(s, "octopus-1section.pbtxt"); }
void BM_ForceJacobian_4section(benchmark::State& s) { force_jacobian_cost(s, "octopus-4section-tapered.pbtxt"); }
BENCHMARK(BM_ForceJacobian_1section);
BENCHMARK(BM_ForceJacobian_4section);

}  // namespace

BENCHMARK_MAIN();
