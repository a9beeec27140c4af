#pragma once
// The offline simulation behind softloop-sim: tension inputs (CSV or a step), a run writing the tip
// trajectory CSV, statics, and the one-line JSON summary. Bad input throws InputError naming the file,
// the line or flag, and the value; the output file appears only complete (written aside, then renamed).

#include "sim/simulator.hpp"

#include <Eigen/Core>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace softloop::sim {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The finite number that is all of `text` (a CSV cell); InputError naming `where` otherwise.
double parse_number(const std::string& text, const std::string& where);

// Piecewise-constant tensions: tension[i] holds from time[i] on; zero before time[0].
struct TensionSchedule {
  std::vector<double> time;             // [s], strictly increasing, >= 0
  std::vector<Eigen::VectorXd> tension; // [N], n_tendons each
  Eigen::VectorXd at(double t, int n_tendons) const;
};

// CSV with header `t,T0,T1,...` (one column per tendon), values checked against the model's ranges.
TensionSchedule read_tension_csv(const std::string& path, const rod::RodModel& model);

// "T0,T1,...@t0": zero tensions before t0, the given ones from t0 on.
TensionSchedule parse_step(const std::string& spec, const rod::RodModel& model);

// "T0,T1,..." checked against the model (for --tensions).
Eigen::VectorXd parse_tensions(const std::string& list, const rod::RodModel& model, const std::string& what);

constexpr double kMinOutputPeriod = 1e-9;  // [s] the smallest --dt-out: the time resolution (1 ns)
constexpr long kMaxOutputRows = 10'000'000;  // the most rows --duration / --dt-out may ask for

struct OfflineOptions {
  std::string model_path;
  std::string out_path;
  std::optional<std::string> inputs_path;
  std::optional<std::string> step;
  double duration = 5.0;   // [s]
  double dt_out = 0.01;    // [s]
  Dynamics dynamics = Dynamics::second_order;
  double rel_tol = 1e-4;
  double abs_tol = 1e-6;
  double rate_abs_tol = -1.0;  // < 0: 1e4 abs_tol
  std::string initial = "rest";  // rest | straight | a CSV file (sim/initial_state.hpp); the first output row
  bool rates = false;            // also write the rates qd0..qd{n-1} [1/s] (a file --initial can restart from)
  Method method = Method::bdf;    // the integrator (sim/simulator.hpp)
  bool statics = false;
  std::optional<std::string> tensions;  // for statics
  bool (*should_stop)() = nullptr;      // polled every output row: true aborts the run (no file left)
};

struct OfflineSummary {
  std::string model;
  std::string mode;          // "second", "first" or "statics"
  double sim_seconds = 0.0;
  double wall_seconds = 0.0; // in the integrator (or the statics solver)
  double real_time_factor = 0.0;
  long steps = 0, rhs_evals = 0, jac_evals = 0;
  long rows = 0;
  long rows_outside_domain = 0;  // rows outside the model's strain domain (rod/strain_domain.hpp)
  std::string first_outside;     // where the first of them is (rod::describe), "" if none
  std::string out;
};

// Runs it and writes the CSV: header t,x,y,z,qw,qx,qy,qz,T0..T{m-1},q0..q{n-1} (then qd0..qd{n-1} with
// rates); its first row is the initial state. Throws InputError for bad
// input and std::runtime_error for a solver failure; in both cases no file is left at out_path.
OfflineSummary run_offline(const OfflineOptions& options);

std::string to_json(const OfflineSummary& summary);

}  // namespace softloop::sim
