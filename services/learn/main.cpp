// softloop-learn: offline motor babbling on the physics library, training of the forward (first- and
// second-order NARX) and inverse models, their evaluation, comparison of recorded runs, and CSV export. Every command prints a one-line
// JSON report as its last line on stdout; progress and errors go to stderr (errors: non-zero exit).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <functional>
#include <iostream>
#include <sstream>

#include "app/atomic_file.hpp"
#include "app/logging.hpp"
#include "app/same_file.hpp"
#include "app/shutdown.hpp"
#include "learn/babbling.hpp"
#include "learn/dataset.hpp"
#include "learn/excitation.hpp"
#include "learn/file_error.hpp"
#include "learn/json.hpp"
#include "learn/model_file.hpp"
#include "learn/recorder.hpp"
#include "learn/reports.hpp"
#include "learn/training.hpp"
#include "rod/config.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace softloop;
namespace fs = std::filesystem;

struct BabbleArgs {
  std::string model, out, signal = "babble";
  sim::Dynamics dynamics = sim::Dynamics::second_order;
  double duration_s = 70.0, rate_hz = 100.0, hold_min_s = 0.2, hold_max_s = 1.0, ramp_fraction = 1.0;
  double tension_cap = -1.0;  // [N], < 0: the model's tension_max
  long step_tendon = 0;
  double step_time_s = 2.0, amplitude = 1.0, period_s = 2.0, base = 0.0;
  double rel_tol = 1e-6, abs_tol = 1e-8, settle_s = 0.0;
  std::uint64_t seed = 1;
};

int babble(const BabbleArgs& a) {
  if (!(a.duration_s > 0.0) || !(a.rate_hz > 0.0))
    throw std::invalid_argument("--duration and --rate must be > 0 (got " + std::to_string(a.duration_s) + " s, " +
                                std::to_string(a.rate_hz) + " Hz)");
  app::refuse_output_over_input({"--out", a.out}, {{"--model", a.model}});
  const auto model = rod::load_model(a.model);
  const long m = model->n_tendons();
  Eigen::VectorXd lo(m), hi(m);
  for (long j = 0; j < m; ++j) {
    lo[j] = model->tendon(static_cast<int>(j)).tension_min;
    hi[j] = model->tendon(static_cast<int>(j)).tension_max;
    if (a.tension_cap >= 0.0) hi[j] = std::max(lo[j], std::min(hi[j], a.tension_cap));
  }
  sim::SolverOptions so;
  so.dynamics = a.dynamics;
  so.rel_tol = a.rel_tol;
  so.abs_tol = a.abs_tol;
  sim::Simulator simulator(model, so);

  const double T = 1.0 / a.rate_hz;
  const long n = std::lround(a.duration_s * a.rate_hz) + 1;
  std::function<Eigen::VectorXd(double)> signal;
  std::ostringstream source;
  source << "softloop-learn babble --model " << a.model << " --signal " << a.signal << " --duration " << a.duration_s
         << " --rate " << a.rate_hz << " --dynamics " << sim::to_string(a.dynamics) << " --settle " << a.settle_s;
  if (a.signal == "babble") {
    learn::BabblingOptions bo;
    bo.hold_min_s = a.hold_min_s;
    bo.hold_max_s = a.hold_max_s;
    bo.ramp_fraction = a.ramp_fraction;
    bo.horizon_s = a.duration_s + 1.0;
    auto b = std::make_shared<learn::BabblingSignal>(m, lo, hi, bo, a.seed);
    signal = [b](double t) { return b->at(t); };
    source << " --seed " << a.seed << " --hold-min " << a.hold_min_s << " --hold-max " << a.hold_max_s;
  } else {  // step or periodic
    if (a.step_tendon < 0 || a.step_tendon >= m)
      throw std::invalid_argument("--tendon = " + std::to_string(a.step_tendon) + ": the model has " + std::to_string(m) + " tendons");
    const Eigen::VectorXd base = Eigen::VectorXd::Constant(m, a.base).cwiseMax(lo).cwiseMin(hi);
    if (a.signal == "step") {
      learn::StepInput s{base, a.step_tendon, a.step_time_s, a.amplitude};
      signal = [s](double t) { return s.at(t); };
      source << " --tendon " << a.step_tendon << " --step-time " << a.step_time_s;
    } else {
      if (!(a.period_s > 0.0)) throw std::invalid_argument("--period must be > 0");
      learn::PeriodicInput s{base, a.step_tendon, a.period_s, a.amplitude};
      signal = [s](double t) { return s.at(t); };
      source << " --tendon " << a.step_tendon << " --period " << a.period_s;
    }
    source << " --amplitude " << a.amplitude << " --base " << a.base;
  }

  spdlog::info("recording {} samples at {} Hz ({} s) on {}", n, a.rate_hz, a.duration_s, a.model);
  const auto t0 = std::chrono::steady_clock::now();
  const long every = std::max(1L, std::lround(10.0 * a.rate_hz));
  const learn::Dataset d = learn::record(simulator, signal, n, T, lo, hi, source.str(), [&](long i) {
    if (app::stop_requested()) throw std::runtime_error("stopped by signal");
    if (i % every == 0) spdlog::info("t = {:.1f} s", static_cast<double>(i) * T);
  }, a.settle_s);
  learn::save_dataset(d, a.out);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Eigen::MatrixXd& x = d.tip_position;
  learn::Json j;
  j.add("out", a.out);
  j.add("n_samples", static_cast<long>(d.n_samples()));
  j.add("n_tendons", static_cast<long>(m));
  j.add("sample_period_s", T);
  j.add("signal", a.signal);
  j.add("workspace_extent_m", (x.rowwise().maxCoeff() - x.rowwise().minCoeff()).norm());
  j.add("rhs_evals", simulator.stats().rhs_evals);
  j.add("seconds", seconds);
  std::cout << j.str() << std::endl;
  return 0;
}

struct TrainArgs {
  std::string data, out, history_csv;
  learn::ModelKind kind = learn::ModelKind::forward1;
  learn::Divide divide = learn::Divide::random;
  long hidden = 0;
  int epochs = 100, max_fail = 6;
  std::uint64_t seed = 1;
  bool quiet = false;
};

int train(const TrainArgs& a) {
  learn::TrainOptions o;
  o.kind = a.kind;
  o.hidden = a.hidden;
  o.lm.epochs = a.epochs;
  o.lm.max_fail = a.max_fail;
  o.divide = a.divide;
  o.seed = a.seed;
  // Before anything is read or trained: the outputs must not destroy an input, and must be writable (both
  // are written aside and renamed into place together when training is done, so a failure leaves neither).
  app::refuse_output_over_input({"--out", a.out}, {{"--data", a.data}});
  app::refuse_output_over_input({"--history-csv", a.history_csv}, {{"--data", a.data}, {"--out", a.out}});
  if (!a.history_csv.empty() && fs::absolute(a.history_csv).lexically_normal() == fs::absolute(a.out).lexically_normal())
    throw std::invalid_argument("--history-csv = " + a.history_csv + ": is the same file as --out = " + a.out);
  std::string sha;
  const learn::Dataset d = learn::load_dataset(a.data, &sha);
  learn::check_hidden(a.kind, d.n_tendons(), a.hidden, "--hidden");
  app::AtomicFile model_file(a.out);
  std::optional<app::AtomicFile> history;
  if (!a.history_csv.empty()) history.emplace(a.history_csv);
  spdlog::info("training {} (hidden {}) on {} samples of {}", learn::to_string(a.kind), o.hidden ? o.hidden : learn::default_hidden(o.kind),
               d.n_samples(), a.data);
  const learn::TrainedModel m = learn::train_model(d, sha, o, [&](const learn::EpochInfo& e) {
    if (app::stop_requested()) throw std::runtime_error("stopped by signal");
    if (!a.quiet)
      std::printf("epoch %3d  mu %8.1e  train_mse %10.4e  validation_mse %10.4e  gradient %9.3e\n", e.epoch, e.mu,
                  e.train_mse, e.validation_mse, e.gradient);
    std::fflush(stdout);
  });
  const std::string bytes = learn::serialize_model(m);
  model_file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (history) {
    learn::write_history_csv(m, history->stream());
    history->commit();
  }
  model_file.commit();
  std::cout << learn::report_json(m) << std::endl;
  return 0;
}

struct EvalArgs {
  std::string model, data;
};

int eval(const EvalArgs& a) {
  const learn::TrainedModel m = learn::load_model_file(a.model);
  const learn::Dataset d = learn::load_dataset(a.data);
  std::cout << learn::evaluation_json(m, d) << std::endl;
  return 0;
}

struct CompareArgs {
  std::string data, reference;
};

int compare(const CompareArgs& a) {
  const learn::ErrorStats e = learn::compare_runs(learn::load_dataset(a.data), learn::load_dataset(a.reference));
  learn::Json j;
  j.add("n_samples", e.n);
  j.add("rss_m", e.rss_m);
  j.add("rmse_m", e.rmse_m);
  j.add("max_m", e.max_m);
  std::cout << j.str() << std::endl;
  return 0;
}

struct ExportArgs {
  std::string data, model, out;
};

int export_csv(const ExportArgs& a) {
  app::refuse_output_over_input({"--out", a.out}, {{"--data", a.data}, {"--model", a.model}});
  const learn::Dataset d = learn::load_dataset(a.data);
  // written aside and renamed when complete: a failure leaves no CSV
  app::AtomicFile out(a.out);
  if (a.model.empty()) {
    learn::write_dataset_csv(d, out.stream());
  } else {
    learn::write_prediction_csv(learn::load_model_file(a.model), d, out.stream());
  }
  out.commit();
  learn::Json j;
  j.add("out", a.out);
  j.add("rows", static_cast<long>(d.n_samples()));
  std::cout << j.str() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"softloop-learn: motor babbling, NARX forward models and the inverse model, trained by Levenberg-Marquardt"};
  cli.require_subcommand(0, 1);
  cli.fallthrough();
  std::string level = "info";
  app::add_log_level_option(cli, level);

  BabbleArgs ba;
  auto* b = cli.add_subcommand("babble", "record tensions and tip positions on the physics library (no DDS)");
  b->add_option("--model", ba.model, "rod model file (.pbtxt)")->required()->check(CLI::ExistingFile);
  b->add_option("--out", ba.out, "dataset file to write (.pb)")->required();
  b->add_option("--duration", ba.duration_s, "recorded time [s]")->capture_default_str();
  b->add_option("--rate", ba.rate_hz, "sample rate [Hz]")->capture_default_str();
  b->add_option("--seed", ba.seed, "babbling seed")->capture_default_str();
  b->add_option("--signal", ba.signal, "babble | step | periodic")
      ->check(CLI::IsMember({"babble", "step", "periodic"}))->capture_default_str();
  b->add_option("--hold-min", ba.hold_min_s, "babbling: shortest hold of a target [s]")->capture_default_str();
  b->add_option("--hold-max", ba.hold_max_s, "babbling: longest hold of a target [s]")->capture_default_str();
  b->add_option("--ramp-fraction", ba.ramp_fraction, "babbling: share of a hold spent ramping, (0, 1]")->capture_default_str();
  b->add_option("--tension-cap", ba.tension_cap, "babbling: cap every tendon's tension_max at this [N] (< 0: none)")->capture_default_str();
  b->add_option("--tendon", ba.step_tendon, "step/periodic: the driven tendon")->capture_default_str();
  b->add_option("--step-time", ba.step_time_s, "step: time of the step [s]")->capture_default_str();
  b->add_option("--amplitude", ba.amplitude, "step/periodic: tension added [N]")->capture_default_str();
  b->add_option("--period", ba.period_s, "periodic: period [s]")->capture_default_str();
  b->add_option("--base", ba.base, "step/periodic: tension of every tendon before the input [N]")->capture_default_str();
  b->add_option("--settle", ba.settle_s, "time spent at the signal's t = 0 tensions before recording starts [s]")->capture_default_str();
  b->add_option("--dynamics", ba.dynamics, "second_order | first_order physics")
      ->transform(CLI::CheckedTransformer(std::map<std::string, sim::Dynamics>{
          {"second_order", sim::Dynamics::second_order}, {"first_order", sim::Dynamics::first_order}}))
      ->default_str("second_order");
  b->add_option("--rel-tol", ba.rel_tol, "integrator relative tolerance")->capture_default_str();
  b->add_option("--abs-tol", ba.abs_tol, "integrator absolute tolerance")->capture_default_str();

  TrainArgs ta;
  auto* t = cli.add_subcommand("train", "train a forward1 | forward2 | inverse model on a dataset");
  t->add_option("--data", ta.data, "dataset file (.pb)")->required();
  t->add_option("--kind", ta.kind, "forward1 | forward2 | inverse | inverse2")
      ->required()
      ->transform(CLI::CheckedTransformer(std::map<std::string, learn::ModelKind>{
          {"forward1", learn::ModelKind::forward1}, {"forward2", learn::ModelKind::forward2},
          {"inverse", learn::ModelKind::inverse}, {"inverse2", learn::ModelKind::inverse2}}));
  t->add_option("--out", ta.out, "model file to write (.pb)")->required();
  t->add_option("--hidden", ta.hidden, "hidden neurons (0: 40 forward, 30 inverse)")->capture_default_str();
  t->add_option("--epochs", ta.epochs, "maximum epochs")->capture_default_str();
  t->add_option("--max-fail", ta.max_fail, "validation checks before stopping")->capture_default_str();
  t->add_option("--divide", ta.divide, "random (dividerand) | block (divideblock)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, learn::Divide>{
          {"random", learn::Divide::random}, {"block", learn::Divide::block}}))
      ->default_str("random");
  t->add_option("--seed", ta.seed, "initialisation and division seed")->capture_default_str();
  t->add_option("--history-csv", ta.history_csv, "also write the per-epoch history as CSV");
  t->add_flag("--quiet", ta.quiet, "no per-epoch lines");

  EvalArgs ea;
  auto* e = cli.add_subcommand("eval", "one-step and free-run errors of a model on a dataset");
  e->add_option("--model", ea.model, "model file (.pb)")->required();
  e->add_option("--data", ea.data, "dataset file (.pb)")->required();

  CompareArgs ca;
  auto* c = cli.add_subcommand("compare", "tip-trajectory error of one recorded run against another under the same inputs");
  c->add_option("--data", ca.data, "dataset file (.pb)")->required();
  c->add_option("--reference", ca.reference, "reference dataset file (.pb), recorded with the same signal")->required();

  ExportArgs xa;
  auto* x = cli.add_subcommand("export", "write a dataset (and a model's predictions on it) as CSV");
  x->add_option("--data", xa.data, "dataset file (.pb)")->required();
  x->add_option("--model", xa.model, "model file (.pb): add its one-step / free-run predictions");
  x->add_option("--out", xa.out, "CSV file to write")->required();

  CLI11_PARSE(cli, argc, argv);
  if (cli.get_subcommands().empty()) {
    std::cerr << "softloop-learn: a command is required: babble, train, eval, compare or export (see --help)\n";
    return 2;
  }
  try {
    app::init_logging("learn", level);
    app::install_stop_handlers();
    if (*b) return babble(ba);
    if (*t) return train(ta);
    if (*e) return eval(ea);
    if (*x) return export_csv(xa);
    if (*c) return compare(ca);
  } catch (const std::exception& ex) {
    spdlog::error("{}", ex.what());
    return 1;
  }
  return 2;
}
