// Where an integrator's tip error comes from under 100 Hz babbling. Every 10 ms interval of the babbling run
// of physics_bench (seed 42, 300 samples) is integrated twice from the state the run under test reached: by
// the method under test, as in the run, and by a tight solution (CVODE BDF, rel 1e-10, abs 1e-12) from the same
// state and tensions. Their tip difference at the interval's end is the interval's local error, at the tip. The
// tight solution is sampled every 0.25 ms for sign changes of the lateral body velocities v_y, v_z at the
// quadrature points: the drag law f_i = -drag_i |v_i| v_i (rod/point_loads.hpp) has a jump in its second
// derivative at v_i = 0, so the first-order model's rates have a kink there (eq. 3: D - dF_drag/dq_dot, whose
// drag term 2 drag_i |v_i| vanishes with v_i), which a method of order 4 steps across at a lower order.
//
//   build/bin/physics_local_error                                  # 4 sections, RODASPR2 25x looser
//   build/bin/physics_local_error --config octopus-1section.pbtxt --looser 300
//
// Prints the run's largest tip error against a tight run of the whole schedule; the intervals' local errors
// grouped by the outermost quadrature point whose lateral velocity crosses 0 in them (count, sum, share,
// median); and the largest ones with their crossings.
#include "babbling.hpp"
#include "rod/config.hpp"
#include "rod/data.hpp"
#include "rod/kinematics.hpp"
#include "sim/simulator.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace softloop;

constexpr int kSubsamples = 40;  // the tight solution's samples per interval (every 0.25 ms)

// A lateral body velocity of a quadrature point that changed sign between two samples.
struct Crossing {
  int point;       // index into rod::RodData::points, base to tip
  char component;  // 'y' or 'z'
  double after;    // [s] from the interval's start, the sample after the sign change
};

struct Interval {
  int sample;
  double local_um;  // [um] |tip - tight tip| at the interval's end, both from the run's state at its start
  std::vector<Crossing> crossings;
};

// The sign changes of v_y and v_z at the quadrature points between two kinematics passes.
void add_crossings(const rod::RodData& before, const rod::RodData& after, double t, std::vector<Crossing>& out) {
  for (std::size_t p = 0; p < before.points.size(); ++p)
    for (int c = 1; c < 3; ++c) {
      const int i = 3 + c;  // eta = [omega; v]: v_y, v_z
      if (before.points[p].eta(i) * after.points[p].eta(i) < 0.0)
        out.push_back({static_cast<int>(p), c == 1 ? 'y' : 'z', t});
    }
}

// [m] the arc length of quadrature point p (an index into rod::RodData::points) from the arm's base.
double arc_length(const rod::RodModel& m, int p) {
  const rod::Piece& piece = m.pieces[static_cast<std::size_t>(p / m.quadrature_points)];
  return piece.X_start + piece.points[static_cast<std::size_t>(p % m.quadrature_points)].X;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

sim::SolverOptions tight_options() {
  return {.dynamics = sim::Dynamics::first_order, .method = sim::Method::bdf, .rel_tol = 1e-10, .abs_tol = 1e-12,
          .rate_abs_tol = 1e-11, .max_steps = 10000000};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"physics_local_error: each babbling interval's local tip error and the drag velocities' sign changes"};
  std::string config = "octopus-4section-tapered.pbtxt";
  sim::Method method = sim::Method::rodas;
  double looser = 25.0;
  int top = 5;
  cli.add_option("--config", config, "rod model: a file name in deploy/configs or a path")->capture_default_str();
  cli.add_option("--method", method, "integrator under test (first-order model)")
      ->transform(CLI::CheckedTransformer(sim::method_names()))
      ->capture_default_str();
  cli.add_option("--looser", looser, "every tolerance this many times the default (rel 1e-4, abs 1e-6)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli.add_option("--top", top, "how many of the largest local errors to list")->check(CLI::NonNegativeNumber);
  CLI11_PARSE(cli, argc, argv);
  try {
    const std::string path = config.find('/') == std::string::npos
                                 ? std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/configs/" + config
                                 : config;
    const auto model = rod::load_model(path);
    sim::SolverOptions options{.dynamics = sim::Dynamics::first_order, .method = method};
    options.rel_tol *= looser;
    options.abs_tol *= looser;
    sim::Simulator run(model, options), tight(model, tight_options()), whole(model, tight_options());
    rod::RodData before(*model), after(*model);
    bench::Babbling babble(*model, 42);
    std::vector<Interval> intervals;
    double global_um = 0.0, global_t = 0.0;
    for (int k = 0; k < bench::kSamples; ++k) {
      const Eigen::VectorXd T = babble.at(k);
      tight.set_tensions(T);
      tight.set_state(run.q(), run.q());  // the first-order model solves q_dot at q: the rate after the change
      Interval iv{k, 0.0, {}};
      rod::forward_kinematics(*model, tight.q(), tight.q_dot(), before);
      for (int j = 1; j <= kSubsamples; ++j) {
        if (!tight.advance(bench::kDt / kSubsamples).ok()) throw std::runtime_error("the tight solution failed");
        rod::forward_kinematics(*model, tight.q(), tight.q_dot(), after);
        add_crossings(before, after, j * bench::kDt / kSubsamples, iv.crossings);
        std::swap(before, after);
      }
      run.set_tensions(T);
      const sim::StepResult r = run.advance(bench::kDt);
      if (!r.ok()) throw std::runtime_error("the run failed at sample " + std::to_string(k) + ": " + r.message);
      whole.set_tensions(T);
      if (!whole.advance(bench::kDt).ok()) throw std::runtime_error("the tight run failed");
      iv.local_um = (run.tip_pose().position - tight.tip_pose().position).norm() * 1e6;
      const double g = (run.tip_pose().position - whole.tip_pose().position).norm() * 1e6;
      if (g > global_um) {
        global_um = g;
        global_t = run.time();
      }
      intervals.push_back(iv);
    }
    // each interval under the outermost quadrature point whose lateral velocity crossed 0 in it (-1: none)
    std::map<int, std::vector<double>> by_point;
    std::vector<double> all;
    for (const Interval& iv : intervals) {
      int outermost = -1;
      for (const Crossing& c : iv.crossings) outermost = std::max(outermost, c.point);
      by_point[outermost].push_back(iv.local_um);
      all.push_back(iv.local_um);
    }
    const double total = std::max(sum(all), 1e-300);  // [um] the shares' denominator
    const sim::SolverStats s = run.stats();
    std::printf("%s, first order, %s at %g x the default tolerances (rel %g, abs %g): %ld steps, %ld evaluations\n",
                config.c_str(), sim::to_string(method).c_str(), looser, options.rel_tol, options.abs_tol, s.steps,
                s.rhs_evals);
    std::printf("largest tip error against a tight run of the whole schedule: %.2f um at t = %.2f s\n", global_um,
                global_t);
    std::printf("local tip error of the %d intervals: sum %.2f um, median %.3f um\n", bench::kSamples, total,
                median(all));
    std::printf("by the outermost quadrature point whose v_y or v_z crosses 0 in the interval:\n");
    std::printf("  %-9s %9s %9s %6s %11s\n", "X [m]", "intervals", "sum [um]", "share", "median [um]");
    for (auto it = by_point.rbegin(); it != by_point.rend(); ++it) {
      char where[16] = "none";
      if (it->first >= 0) std::snprintf(where, sizeof where, "%.3f", arc_length(*model, it->first));
      std::printf("  %-9s %9zu %9.2f %5.0f%% %11.3f\n", where, it->second.size(), sum(it->second),
                  100.0 * sum(it->second) / total, median(it->second));
    }
    // the intervals whose crossings include the arm's outermost quadrature point, against all the others
    const int tip_point = model->n_points() - 1;
    std::vector<double> tip, rest;
    for (const auto& [point, errors] : by_point) {
      std::vector<double>& into = point == tip_point ? tip : rest;
      into.insert(into.end(), errors.begin(), errors.end());
    }
    const double tip_share = sum(tip) / total;
    std::printf("outermost point (X = %.3f m): %zu intervals, %.0f %% of the sum, median %.3f um; the other %zu: "
                "median %.3f um\n",
                arc_length(*model, tip_point), tip.size(), 100.0 * tip_share, median(tip), rest.size(), median(rest));
    std::sort(intervals.begin(), intervals.end(),
              [](const Interval& a, const Interval& b) { return a.local_um > b.local_um; });
    for (int i = 0; i < top && i < static_cast<int>(intervals.size()); ++i) {
      const Interval& iv = intervals[static_cast<std::size_t>(i)];
      std::printf("  t = %.2f-%.2f s: %.3f um;", iv.sample * bench::kDt, (iv.sample + 1) * bench::kDt, iv.local_um);
      if (iv.crossings.empty()) std::printf(" no crossing");
      for (const Crossing& c : iv.crossings) {
        std::printf(" v_%c at X = %.3f m, +%.2f ms;", c.component, arc_length(*model, c.point), c.after * 1e3);
      }
      std::printf("\n");
    }
    // the summary as one line of JSON, last (tests/results/expected.json, group bench)
    std::printf("{\"steps\": %ld, \"evaluations\": %ld, \"max_tip_err_um\": %.4g, \"max_at_s\": %.2f, "
                "\"local_sum_um\": %.4g, \"tip_point\": {\"intervals\": %zu, \"share\": %.4f, \"median_um\": %.4g}, "
                "\"others\": {\"intervals\": %zu, \"median_um\": %.4g}}\n",
                s.steps, s.rhs_evals, global_um, global_t, total, tip.size(), tip_share, median(tip), rest.size(),
                median(rest));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "physics_local_error: %s\n", e.what());
    return 1;
  }
}
