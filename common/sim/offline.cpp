#include "sim/offline.hpp"

#include "app/atomic_file.hpp"
#include "app/csv.hpp"
#include "app/number.hpp"
#include "app/printable.hpp"
#include "app/same_file.hpp"
#include "cosim/tension_schedule.hpp"
#include "rod/config.hpp"
#include "rod/kinematics.hpp"
#include "rod/strain_domain.hpp"
#include "sim/initial_state.hpp"
#include "sim/statics.hpp"

#include <Eigen/Geometry>
#include <google/protobuf/util/json_util.h>

#include <proto/sim_report.pb.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace softloop::sim {

namespace {

void check_range(const rod::RodModel& model, int i, double T, const std::string& where) {
  const auto& td = model.tendon(i);
  if (T < td.tension_min || T > td.tension_max) {
    throw InputError(where + " = " + app::number(T) + ": outside the range [" + app::number(td.tension_min) + ", " +
                     app::number(td.tension_max) + "] N of tendon " + std::to_string(i) + " (" + td.name + ")");
  }
}

// A CSV cell: 9 significant digits, the trajectory file's format.
std::string cell(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

double parse_number(const std::string& text, const std::string& where) {
  if (text.empty()) throw InputError(where + ": empty value");
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (...) {
    throw InputError(where + " = '" + app::printable(text) + "': not a number");
  }
  if (used != text.size()) throw InputError(where + " = '" + app::printable(text) + "': not a number");
  if (!std::isfinite(v)) throw InputError(where + " = " + text + ": must be finite");
  return v;
}


Eigen::VectorXd TensionSchedule::at(double t, int n_tendons) const {
  // the last row with time <= t (a small tolerance for output times computed as k dt)
  auto it = std::upper_bound(time.begin(), time.end(), t + 1e-12);
  if (it == time.begin()) return Eigen::VectorXd::Zero(n_tendons);
  return tension[static_cast<std::size_t>(it - time.begin() - 1)];
}

TensionSchedule read_tension_csv(const std::string& path, const rod::RodModel& model) {
  cosim::TensionSchedule file;
  try {
    file = cosim::TensionSchedule::load_csv(path);
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
  const int m = model.n_tendons();
  if (file.n_tendons() != static_cast<std::size_t>(m))
    throw InputError(path + ": " + std::to_string(file.n_tendons()) + " tension columns, the model has " +
                     std::to_string(m) + " tendons");
  TensionSchedule s;
  for (const cosim::TensionRow& row : file.rows()) {
    Eigen::VectorXd T(m);
    for (int i = 0; i < m; ++i) {
      T(i) = row.tension[static_cast<std::size_t>(i)];
      check_range(model, i, T(i), path + ":" + std::to_string(row.line) + ": T" + std::to_string(i));
    }
    s.time.push_back(cosim::to_seconds(row.t));
    s.tension.push_back(T);
  }
  return s;
}

Eigen::VectorXd parse_tensions(const std::string& list, const rod::RodModel& model, const std::string& what) {
  const auto cells = app::split_csv_line(list);
  const int m = model.n_tendons();
  if (static_cast<int>(cells.size()) != m)
    throw InputError(what + " '" + list + "': " + std::to_string(cells.size()) + " tensions, the model has " +
                     std::to_string(m) + " tendons");
  Eigen::VectorXd T(m);
  for (int i = 0; i < m; ++i) {
    const std::string w = what + ": T" + std::to_string(i);
    T(i) = parse_number(cells[static_cast<std::size_t>(i)], w);
    check_range(model, i, T(i), w);
  }
  return T;
}

TensionSchedule parse_step(const std::string& spec, const rod::RodModel& model) {
  const auto at = spec.find('@');
  if (at == std::string::npos) throw InputError("--step '" + spec + "': expected T0,T1,...@t0");
  TensionSchedule s;
  const double t0 = parse_number(app::trim(spec.substr(at + 1)), "--step: t0");
  if (t0 < 0.0) throw InputError("--step: t0 = " + app::number(t0) + ": must be >= 0");
  s.time.push_back(t0);
  s.tension.push_back(parse_tensions(spec.substr(0, at), model, "--step"));
  return s;
}

namespace {

std::string csv_header(const rod::RodModel& model, bool rates) {
  std::string h = "t,x,y,z,qw,qx,qy,qz";
  for (int i = 0; i < model.n_tendons(); ++i) h += ",T" + std::to_string(i);
  for (int i = 0; i < model.n_q(); ++i) h += ",q" + std::to_string(i);
  if (rates)
    for (int i = 0; i < model.n_q(); ++i) h += ",qd" + std::to_string(i);
  return h;
}

// q_dot: empty, or the rates written after q
void write_row(std::ostream& out, double t, const Eigen::Vector3d& p, const Eigen::Quaterniond& o,
               const Eigen::VectorXd& T, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot = Eigen::VectorXd()) {
  out << cell(t) << ',' << cell(p.x()) << ',' << cell(p.y()) << ',' << cell(p.z()) << ',' << cell(o.w()) << ','
      << cell(o.x()) << ',' << cell(o.y()) << ',' << cell(o.z());
  for (int i = 0; i < T.size(); ++i) out << ',' << cell(T(i));
  for (int i = 0; i < q.size(); ++i) out << ',' << cell(q(i));
  for (int i = 0; i < q_dot.size(); ++i) out << ',' << cell(q_dot(i));
  out << '\n';
}

// The output, written to PATH.partial and renamed when complete (removed otherwise); InputError if it cannot
// be opened.
std::unique_ptr<app::AtomicFile> open_output(const std::string& path) {
  try {
    return std::make_unique<app::AtomicFile>(path);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
}

}  // namespace

OfflineSummary run_offline(const OfflineOptions& o) {
  if (o.out_path.empty()) throw InputError("--out: an output file is required");
  try {
    app::refuse_output_over_input({"--out", o.out_path}, {{"--model", o.model_path},
                                                           {"--inputs", o.inputs_path.value_or("")},
                                                           {"--initial", o.initial}});
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const auto model = rod::load_model(o.model_path);
  OfflineSummary summary;
  summary.model = model->name;
  summary.out = o.out_path;
  using clock = std::chrono::steady_clock;

  if (o.statics) {
    if (o.inputs_path || o.step) throw InputError("--statics: takes --tensions, not --inputs or --step");
    if (o.initial != "rest") throw InputError("--statics: takes no --initial (it solves for the equilibrium)");
    const Eigen::VectorXd T = o.tensions ? parse_tensions(*o.tensions, *model, "--tensions")
                                         : Eigen::VectorXd(Eigen::VectorXd::Zero(model->n_tendons()));
    const auto file = open_output(o.out_path);
    const auto start = clock::now();
    const StaticsResult r = solve_statics(*model, T);
    summary.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();
    if (!r.ok) throw std::runtime_error("statics failed: " + r.message);
    const lie::Pose g = rod::tip_pose(*model, r.q);
    file->stream() << csv_header(*model, o.rates) << '\n';
    Eigen::Quaterniond orientation(Eigen::Matrix3d(g.topLeftCorner<3, 3>()));
    if (const rod::Stretch stretch = rod::min_stretch(*model, r.q); !rod::in_domain(stretch)) {
      summary.rows_outside_domain = 1;
      summary.first_outside = rod::describe(*model, stretch);
    }
    write_row(file->stream(), 0.0, g.topRightCorner<3, 1>(), orientation.normalized(), T, r.q,
              o.rates ? Eigen::VectorXd(Eigen::VectorXd::Zero(model->n_q())) : Eigen::VectorXd());
    file->commit();
    summary.mode = "statics";
    summary.rows = 1;
    summary.steps = r.iterations;
    return summary;
  }

  if (o.tensions) throw InputError("--tensions: only with --statics (use --inputs or --step for dynamics)");
  if (!(o.duration > 0.0) || !std::isfinite(o.duration))
    throw InputError("--duration = " + app::number(o.duration) + ": must be > 0");
  if (!(o.dt_out > 0.0) || !std::isfinite(o.dt_out))
    throw InputError("--dt-out = " + app::number(o.dt_out) + ": must be > 0");
  // Output times are k dt_out on a double clock; the co-simulation's resolution is 1 ns (cosim::SimTime),
  // and a run writes at most kMaxOutputRows rows (1e7 rows of 1 section: about 2 GB of CSV).
  if (o.dt_out < kMinOutputPeriod)
    throw InputError("--dt-out = " + app::number(o.dt_out) + ": must be >= " + app::number(kMinOutputPeriod) +
                     " s (the time resolution)");
  if (o.duration / o.dt_out > static_cast<double>(kMaxOutputRows))
    throw InputError("--dt-out = " + app::number(o.dt_out) + ": --duration " + app::number(o.duration) + " s would give " +
                     app::number(std::floor(o.duration / o.dt_out)) + " rows, more than " + std::to_string(kMaxOutputRows));
  if (o.inputs_path && o.step) throw InputError("--inputs and --step: give one of them");
  TensionSchedule schedule;
  if (o.inputs_path) schedule = read_tension_csv(*o.inputs_path, *model);
  if (o.step) schedule = parse_step(*o.step, *model);

  const auto file = open_output(o.out_path);
  Simulator sim(model, {.dynamics = o.dynamics, .method = o.method, .rel_tol = o.rel_tol, .abs_tol = o.abs_tol,
                        .rate_abs_tol = o.rate_abs_tol});
  const InitialState start = initial_state(o.initial, *model, sim.equilibrium());
  sim.set_state(start.q, start.q_dot);
  file->stream() << csv_header(*model, o.rates) << '\n';
  const int m = model->n_tendons();
  const long n_out = std::lround(std::floor(o.duration / o.dt_out + 1e-9));
  // events: output times k dt_out and input change times, merged
  std::vector<double> changes;
  for (double t : schedule.time)
    if (t > 0.0 && t < o.duration) changes.push_back(t);
  std::size_t next_change = 0;
  double wall = 0.0;
  sim.set_tensions(schedule.at(0.0, m));
  auto write_current = [&] {
    const rod::Stretch stretch = rod::min_stretch(*model, sim.q());
    if (!rod::in_domain(stretch) && summary.rows_outside_domain++ == 0)
      summary.first_outside = "t = " + app::number(sim.time()) + " s: " + rod::describe(*model, stretch);
    const TipPose p = sim.tip_pose();
    write_row(file->stream(), sim.time(), p.position, p.orientation, sim.tensions(), sim.q(),
              o.rates ? sim.q_dot() : Eigen::VectorXd());
    ++summary.rows;
  };
  write_current();
  for (long k = 1; k <= n_out; ++k) {
    if (o.should_stop && o.should_stop()) throw std::runtime_error("interrupted at t = " + app::number(sim.time()) + " s");
    const double t_out = std::min(k * o.dt_out, o.duration);
    while (true) {
      const bool change_first = next_change < changes.size() && changes[next_change] < t_out - 1e-12;
      const double t_next = change_first ? changes[next_change] : t_out;
      const auto start = clock::now();
      const StepResult r = sim.advance(t_next - sim.time());
      wall += std::chrono::duration<double>(clock::now() - start).count();
      if (!r.ok()) throw std::runtime_error("simulation failed: " + r.message);
      if (!change_first) break;
      sim.set_tensions(schedule.at(changes[next_change], m));
      ++next_change;
    }
    while (next_change < changes.size() && std::abs(changes[next_change] - t_out) <= 1e-12) ++next_change;
    sim.set_tensions(schedule.at(t_out, m));
    write_current();
  }
  file->commit();
  const SolverStats st = sim.stats();
  summary.mode = o.dynamics == Dynamics::second_order ? "second" : "first";
  summary.sim_seconds = sim.time();
  summary.wall_seconds = wall;
  summary.real_time_factor = wall > 0.0 ? sim.time() / wall : 0.0;
  summary.steps = st.steps;
  summary.rhs_evals = st.rhs_evals;
  summary.jac_evals = st.jac_evals;
  return summary;
}

std::string to_json(const OfflineSummary& s) {
  sim_report::OfflineSummary m;
  m.set_model(s.model);
  m.set_mode(s.mode);
  m.set_sim_seconds(s.sim_seconds);
  m.set_wall_seconds(s.wall_seconds);
  m.set_real_time_factor(s.real_time_factor);
  m.set_steps(s.steps);
  m.set_rhs_evals(s.rhs_evals);
  m.set_jac_evals(s.jac_evals);
  m.set_rows(s.rows);
  m.set_rows_outside_domain(s.rows_outside_domain);
  m.set_out(s.out);
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  std::string json;
  if (!google::protobuf::util::MessageToJsonString(m, &json, o).ok())
    throw std::runtime_error("softloop-sim: cannot format the summary as JSON");
  return json;
}

}  // namespace softloop::sim
