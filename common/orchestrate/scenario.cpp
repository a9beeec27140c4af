#include "orchestrate/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <system_error>

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include "app/number.hpp"
#include "app/printable.hpp"
#include "cosim/time.hpp"
#include "learn/model_file.hpp"
#include "planner/paths.hpp"
#include "rod/config.hpp"

namespace softloop::orchestrate {

namespace fs = std::filesystem;
using namespace softloop::scenario;

namespace {

Processes make_builtin() {
  Processes p;
  auto* ph = p.mutable_physics();
  ph->set_rate_hz(100);
  ph->set_dynamics("second");
  auto* se = p.mutable_sensing();
  se->set_rate_hz(100);
  se->set_latency_s(0);
  se->set_jitter_s(0);
  se->set_noise_sigma_m(0);
  se->set_drop_probability(0);
  auto* tr = p.mutable_trainer();
  tr->set_rate_hz(100);
  tr->set_latency_s(0);
  tr->set_babble_duration_s(70);
  tr->set_epochs(100);
  tr->set_hidden_forward(40);
  tr->set_hidden_inverse(30);
  tr->set_divide("random");
  auto* co = p.mutable_controller();
  co->set_rate_hz(100);
  co->set_latency_s(0);
  co->set_mode(CLOSED);
  co->set_start_delay_s(0);
  co->set_measurement_timeout_s(0.05);
  co->set_on_loss(HOLD);
  co->set_max_target_step_m(0);
  {
    const control::LawOptions law;  // the library's defaults
    co->set_law(control::to_string(law.kind));
    co->set_relax_alpha(law.relax_alpha);
    co->set_integral_gain(law.integral_gain);
    co->set_integral_limit_m(law.integral_limit_m);
    co->set_mpc_horizon(static_cast<std::uint32_t>(law.mpc.horizon));
    co->set_mpc_moves(static_cast<std::uint32_t>(law.mpc.moves));
    co->set_mpc_rate_weight(law.mpc.rate_weight);
    co->set_mpc_disturbance_gain(law.mpc.disturbance_gain);
    co->set_mpc_iterations(static_cast<std::uint32_t>(law.mpc.iterations));
    co->set_mpc_extrapolate(law.mpc.extrapolate);
  }
  auto* pl = p.mutable_planner();
  pl->set_rate_hz(100);
  pl->set_latency_s(0);
  pl->set_paths(3);
  pl->set_segment_s(2.0);
  pl->set_dwell_s(1.0);
  pl->set_max_step_m(0.0005);
  pl->set_min_segment_m(0.005);
  pl->set_snap(false);
  for (Launch* l : {ph->mutable_launch(), se->mutable_launch(), tr->mutable_launch(), co->mutable_launch(),
                    pl->mutable_launch()}) {
    l->set_log_level("info");
  }
  return p;
}

Time make_builtin_time() {
  Time t;
  t.set_mode(LOCKSTEP);
  t.set_macro_step_s(0.01);
  t.set_real_time_factor(1.0);
  t.set_step_timeout_s(30.0);
  t.set_finish_timeout_s(600.0);
  return t;
}

// Collects protobuf parse errors with line and column.
class ErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    if (text.empty())
      text = "line " + std::to_string(line + 1) + ", column " + std::to_string(column + 1) + ": " + app::printable(message, 200);
  }
  void AddWarning(int, int, const std::string&) override {}
  std::string text;
};

struct Check {
  std::string origin;
  // `value` may quote the file's strings: escaped for the terminal (app::printable)
  [[noreturn]] void fail(const std::string& field, const std::string& value, const std::string& why) const {
    throw ScenarioError(origin + ": " + field + " = " + app::printable(value, 400) + ": " + why);
  }
  static std::string num(double v) { return app::number(v); }
  void positive(const std::string& field, double v) const {
    if (!(v > 0) || !std::isfinite(v)) fail(field, num(v), "must be a positive number");
  }
  void non_negative(const std::string& field, double v) const {
    if (!(v >= 0) || !std::isfinite(v)) fail(field, num(v), "must be a finite number >= 0");
  }
  // period = 1 / rate must be a whole number of macro steps (lockstep runs on the macro-step grid).
  void on_grid(const std::string& field, double rate_hz, double step_s) const {
    positive(field, rate_hz);
    const double n = 1.0 / (rate_hz * step_s);
    if (std::abs(n - std::round(n)) > 1e-6 || std::round(n) < 1) {
      fail(field, num(rate_hz),
           "the period 1/rate must be a whole multiple of time.macro_step_s = " + num(step_s) + " s");
    }
  }
  // A delay takes effect at macro-step boundaries only (lockstep runs on the macro-step grid): a latency must
  // be a whole number of macro steps, as a period is, or the run would silently use the next multiple.
  void latency(const std::string& field, double v, double step_s) const {
    non_negative(field, v);
    const double n = v / step_s;
    if (std::abs(n - std::round(n)) > 1e-6) {
      fail(field, num(v), "must be a whole multiple of time.macro_step_s = " + num(step_s) +
                              " s (a delay takes effect at a macro-step boundary: this one would act as " +
                              num(std::ceil(n) * step_s) + " s)");
    }
  }
  void log_level(const std::string& field, const Launch& l) const {
    static const std::set<std::string> levels{"trace", "debug", "info", "warn", "error", "critical", "off"};
    if (!levels.count(l.log_level())) fail(field + ".log_level", "\"" + l.log_level() + "\"", "unknown log level");
  }
};

std::string resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return fs::absolute(fs::path(base_dir) / path).lexically_normal().string();
}

void resolve_paths(Processes* p, const std::string& base_dir) {
  if (p->physics().has_model_file()) {
    p->mutable_physics()->set_model_file(resolve(p->physics().model_file(), base_dir));
  }
  if (p->controller().has_model_file()) {
    p->mutable_controller()->set_model_file(resolve(p->controller().model_file(), base_dir));
  }
  if (p->planner().has_workspace_file()) {
    p->mutable_planner()->set_workspace_file(resolve(p->planner().workspace_file(), base_dir));
  }
}

// "" when `path` names an existing file (or folder); else why not: "no such file" / "no such folder", or the
// system's reason when it cannot even look the path up (a name too long, a loop of links), which fs::exists
// would throw.
std::string missing(const std::string& path, bool folder = false) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) return "cannot be looked up: " + ec.message();
  if (folder ? fs::is_directory(st) : fs::exists(st)) return "";
  return folder ? "no such folder" : "no such file";
}

// Loads a rod model file for validation; its own errors (file, field, value) are passed on under `field`.
std::shared_ptr<const rod::RodModel> load_rod(const Check& c, const std::string& field, const std::string& path) {
  if (const auto why = missing(path); !why.empty()) c.fail(field, "\"" + path + "\"", why);
  try {
    return rod::load_model(path);
  } catch (const std::exception& e) {
    c.fail(field, "\"" + path + "\"", e.what());
  }
}

// What a TRAIN phase leaves in its models folder.
constexpr const char* kTrainedFiles[] = {"dataset.pb", "forward1.pb", "forward2.pb", "inverse.pb", "inverse2.pb"};

void validate(const Scenario& s, const Check& c) {
  if (s.robot_model().empty()) c.fail("robot_model", "\"\"", "a rod model file is required");
  if (const auto why = missing(s.robot_model()); !why.empty()) c.fail("robot_model", "\"" + s.robot_model() + "\"", why);
  std::shared_ptr<const rod::RodModel> trained_model;  // loaded only to compare with a phase's physics.model_file
  if (s.results_dir().empty()) c.fail("results_dir", "\"\"", "a results folder is required");
  if (s.has_domain() && s.domain() > 232) c.fail("domain", std::to_string(s.domain()), "must be 0-232");
  if (s.phases_size() == 0) c.fail("phases", "[]", "at least one phase is required");
  if (s.has_stop_grace_s()) c.positive("stop_grace_s", s.stop_grace_s());
  const Time t = effective_time(s);
  c.positive("time.macro_step_s", t.macro_step_s());
  if (std::abs(t.macro_step_s() * 1e9 - std::round(t.macro_step_s() * 1e9)) > 1e-3) {
    c.fail("time.macro_step_s", Check::num(t.macro_step_s()), "must be a whole number of nanoseconds");
  }
  if (t.has_train_step_s()) {
    c.positive("time.train_step_s", t.train_step_s());
    const double n = t.train_step_s() / t.macro_step_s();
    if (std::abs(n - std::round(n)) > 1e-6) {
      c.fail("time.train_step_s", Check::num(t.train_step_s()),
             "must be a whole multiple of time.macro_step_s = " + Check::num(t.macro_step_s()) + " s");
    }
    if (t.mode() != LOCKSTEP) {
      c.fail("time.train_step_s", Check::num(t.train_step_s()),
             "only in LOCKSTEP mode (in real time the step's commands would be sent before their instant)");
    }
  }
  c.positive("time.real_time_factor", t.real_time_factor());
  if (t.real_time_priority() > 99) {
    c.fail("time.real_time_priority", std::to_string(t.real_time_priority()), "must be in 1..99 (0: the default policy)");
  }
  if (t.real_time_priority() != 0 && t.mode() != REAL_TIME) {
    c.fail("time.real_time_priority", std::to_string(t.real_time_priority()),
           "only in REAL_TIME mode (a lockstep run takes every core it can: at real-time priority it would starve the "
           "machine)");
  }
  c.positive("time.step_timeout_s", t.step_timeout_s());
  c.positive("time.finish_timeout_s", t.finish_timeout_s());

  static const std::regex name_re("[a-z0-9_]+");
  std::set<std::string> names;
  bool trained = false;
  // [s] the sample period of the models a TRACK phase gets from models_dir or an earlier TRAIN phase (0: none
  // known yet); a learned model only predicts one step of the period it was trained at
  double trained_period_s = 0;
  std::string trained_from;
  if (s.has_models_dir()) {
    // Already-trained models stand in for every TRAIN phase: the folder must hold what a TRAIN phase writes.
    if (const auto why = missing(s.models_dir(), true); !why.empty()) c.fail("models_dir", "\"" + s.models_dir() + "\"", why);
    for (const char* file : kTrainedFiles) {
      if (!missing(fs::path(s.models_dir()) / file).empty()) {
        c.fail("models_dir", "\"" + s.models_dir() + "\"", std::string("has no ") + file + " (not a TRAIN phase's models folder)");
      }
    }
    trained = true;
  }
  // The sample period [s] of a model file, read before anything runs so that a controller rate the model cannot
  // run at is refused here, not after a training phase; 0 for a file that is not a readable model (the
  // controller refuses that one itself, naming the file and the field).
  const auto model_period = [](const std::string& path) {
    try {
      return learn::load_model_file(path).sample_period_s;
    } catch (const std::exception&) {
      return 0.0;
    }
  };
  for (int i = 0; i < s.phases_size(); ++i) {
    const Phase& ph = s.phases(i);
    const std::string at = "phases[" + std::to_string(i) + "]";
    if (!std::regex_match(ph.name(), name_re)) c.fail(at + ".name", "\"" + ph.name() + "\"", "must match [a-z0-9_]+");
    if (!names.insert(ph.name()).second) c.fail(at + ".name", "\"" + ph.name() + "\"", "used by an earlier phase");
    if (ph.kind() == PHASE_KIND_UNSPECIFIED) c.fail(at + ".kind", "unset", "must be TRAIN or TRACK");
    if (ph.has_tail_s()) c.non_negative(at + ".tail_s", ph.tail_s());
    const Processes p = effective_processes(s, ph);
    const std::string pp = at + ".processes.";
    const double step = t.macro_step_s();
    c.on_grid(pp + "physics.rate_hz", p.physics().rate_hz(), step);
    if (p.physics().dynamics() != "second" && p.physics().dynamics() != "first") {
      c.fail(pp + "physics.dynamics", "\"" + p.physics().dynamics() + "\"", "must be second or first");
    }
    if (p.physics().has_model_file() && ph.kind() == TRAIN) {
      c.fail(pp + "physics.model_file", "\"" + p.physics().model_file() + "\"",
             "only TRACK phases may run another plant (a TRAIN phase learns robot_model)");
    }
    if (p.physics().has_model_file()) {
      // The controller takes its tendon ranges from robot_model: the plant must have as many tendons.
      const auto plant = load_rod(c, pp + "physics.model_file", p.physics().model_file());
      if (!trained_model) trained_model = load_rod(c, "robot_model", s.robot_model());
      if (plant->n_tendons() != trained_model->n_tendons()) {
        c.fail(pp + "physics.model_file", "\"" + p.physics().model_file() + "\"",
               "has " + std::to_string(plant->n_tendons()) + " tendons, robot_model \"" + s.robot_model() + "\" has " +
                   std::to_string(trained_model->n_tendons()) + " (the controller commands robot_model's tendons)");
      }
    }
    if (p.physics().has_relax_after_s()) c.non_negative(pp + "physics.relax_after_s", p.physics().relax_after_s());
    c.log_level(pp + "physics.launch", p.physics().launch());
    if (ph.kind() == TRAIN && t.has_train_step_s()) {
      // a step's samples of one topic must fit its writer's history (dds/qos.hpp: data topics keep 256), which a
      // lost datagram is repaired from
      for (const auto& [field, rate] : {std::pair{"physics.rate_hz", p.physics().rate_hz()},
                                        {"sensing.rate_hz", p.sensing().rate_hz()}, {"trainer.rate_hz", p.trainer().rate_hz()}}) {
        if (rate * t.train_step_s() > 256 + 1e-9) {
          c.fail(pp + field, Check::num(rate),
                 "gives " + Check::num(rate * t.train_step_s()) + " samples per step of time.train_step_s = " +
                     Check::num(t.train_step_s()) + " s: at most 256 fit a writer's history");
        }
      }
    }
    c.on_grid(pp + "sensing.rate_hz", p.sensing().rate_hz(), step);
    c.latency(pp + "sensing.latency_s", p.sensing().latency_s(), step);
    c.non_negative(pp + "sensing.jitter_s", p.sensing().jitter_s());
    c.non_negative(pp + "sensing.noise_sigma_m", p.sensing().noise_sigma_m());
    const double drop = p.sensing().drop_probability();
    if (!(drop >= 0 && drop < 1)) c.fail(pp + "sensing.drop_probability", Check::num(drop), "must be in [0, 1)");
    c.log_level(pp + "sensing.launch", p.sensing().launch());
    if (ph.kind() == TRAIN) {
      const Trainer& tr = p.trainer();
      c.on_grid(pp + "trainer.rate_hz", tr.rate_hz(), step);
      c.latency(pp + "trainer.latency_s", tr.latency_s(), step);
      c.positive(pp + "trainer.babble_duration_s", tr.babble_duration_s());
      if (tr.epochs() < 1) c.fail(pp + "trainer.epochs", std::to_string(tr.epochs()), "must be at least 1");
      if (tr.hidden_forward() < 1) c.fail(pp + "trainer.hidden_forward", std::to_string(tr.hidden_forward()), "must be at least 1");
      if (tr.hidden_inverse() < 1) c.fail(pp + "trainer.hidden_inverse", std::to_string(tr.hidden_inverse()), "must be at least 1");
      if (tr.divide() != "random" && tr.divide() != "block") {
        c.fail(pp + "trainer.divide", "\"" + tr.divide() + "\"", "must be random or block");
      }
      c.log_level(pp + "trainer.launch", tr.launch());
      trained = true;
      if (!s.has_models_dir()) {  // (with models_dir the phase is skipped: the models come from there)
        trained_period_s = 1.0 / tr.rate_hz();  // the trainer samples at its rate (DatasetBuilder period)
        trained_from = at + ".processes.trainer.rate_hz = " + Check::num(tr.rate_hz()) + " Hz";
      }
    } else if (ph.kind() == TRACK) {
      const Controller& co = p.controller();
      c.on_grid(pp + "controller.rate_hz", co.rate_hz(), step);
      c.latency(pp + "controller.latency_s", co.latency_s(), step);
      c.non_negative(pp + "controller.start_delay_s", co.start_delay_s());
      c.positive(pp + "controller.measurement_timeout_s", co.measurement_timeout_s());
      c.non_negative(pp + "controller.max_target_step_m", co.max_target_step_m());
      try {
        control::validate(law_options(co));
      } catch (const std::exception& e) {
        c.fail(pp + "controller", "{ law: \"" + co.law() + "\" }", e.what());
      }
      c.log_level(pp + "controller.launch", co.launch());
      double period_s = trained_period_s;
      std::string period_from = trained_from;
      if (co.has_model_file()) {
        if (const auto why = missing(co.model_file()); !why.empty()) c.fail(pp + "controller.model_file", "\"" + co.model_file() + "\"", why);
        period_s = model_period(co.model_file());
        period_from = pp + "controller.model_file \"" + co.model_file() + "\"";
      } else if (!trained) {
        c.fail(pp + "controller.model_file", "unset", "no model file and no earlier TRAIN phase to take it from");
      } else if (trained_from.empty()) {
        // models_dir, no TRAIN phase run before this one: the file the law will load
        const std::string file =
            (fs::path(s.models_dir()) / (std::string(control::required_model(law_options(co).kind)) + ".pb")).string();
        period_s = model_period(file);
        period_from = "models_dir \"" + file + "\"";
      }
      if (period_s > 0 && !(std::abs(1.0 / co.rate_hz() - period_s) <= 1e-9 * period_s)) {
        c.fail(pp + "controller.rate_hz", Check::num(co.rate_hz()),
               "the " + std::string(control::required_model(law_options(co).kind)) + " model is trained at the sample period " +
                   Check::num(period_s) + " s (" + period_from + "); a learned model only predicts one step of the "
                   "period it was trained at, so the controller must run at " + Check::num(1.0 / period_s) + " Hz");
      }
      const Planner& pl = p.planner();
      c.on_grid(pp + "planner.rate_hz", pl.rate_hz(), step);
      c.latency(pp + "planner.latency_s", pl.latency_s(), step);
      c.log_level(pp + "planner.launch", pl.launch());
      if (pl.has_workspace_file()) {
        if (const auto why = missing(pl.workspace_file()); !why.empty()) c.fail(pp + "planner.workspace_file", "\"" + pl.workspace_file() + "\"", why);
      } else if (!trained) {
        c.fail(pp + "planner.workspace_file", "unset", "no dataset file and no earlier TRAIN phase to take it from");
      }
      planner::PathOptions o;
      o.rate_hz = pl.rate_hz();
      o.paths = static_cast<int>(pl.paths());
      o.segment_s = pl.segment_s();
      o.dwell_s = pl.dwell_s();
      o.max_step_m = pl.max_step_m();
      o.min_segment_m = pl.min_segment_m();
      try {
        planner::validate(o);
      } catch (const std::invalid_argument& e) {
        c.fail(pp + "planner", "{...}", e.what());
      }
    }
  }
}

}  // namespace

const Processes& builtin_defaults() {
  static const Processes p = make_builtin();
  return p;
}

const Time& builtin_time() {
  static const Time t = make_builtin_time();
  return t;
}

Processes effective_processes(const Scenario& s, const Phase& phase) {
  Processes p = builtin_defaults();
  p.MergeFrom(s.defaults());
  p.MergeFrom(phase.processes());
  return p;
}

Time effective_time(const Scenario& s) {
  Time t = builtin_time();
  t.MergeFrom(s.time());
  return t;
}

double phase_step_s(const Scenario& s, const Phase& phase) {
  const Time t = effective_time(s);
  return phase.kind() == TRAIN && t.has_train_step_s() ? t.train_step_s() : t.macro_step_s();
}

double phase_duration_s(const Scenario& s, const Phase& phase) {
  const Processes p = effective_processes(s, phase);
  if (phase.kind() == TRAIN) {
    const double babble = p.trainer().babble_duration_s();
    if (!s.time().has_train_step_s()) return babble;
    // the last instant t_{n-1} is recorded at the first step t_k >= t_{n-1}, which must not be the run's end
    const std::int64_t n = std::llround(babble * p.trainer().rate_hz());
    const cosim::SimTime last = cosim::RateGrid::from_hz(p.trainer().rate_hz(), "trainer rate").time_of(n - 1);
    const std::int64_t h = std::llround(phase_step_s(s, phase) * 1e9);
    const std::int64_t steps = (last + h - 1) / h + 1;
    return std::max(babble, static_cast<double>(steps * h) * 1e-9);
  }
  planner::PathOptions o;
  o.rate_hz = p.planner().rate_hz();
  o.paths = static_cast<int>(p.planner().paths());
  o.segment_s = p.planner().segment_s();
  o.dwell_s = p.planner().dwell_s();
  const double tail = phase.has_tail_s() ? phase.tail_s() : 0.5;
  return static_cast<double>(planner::trajectory_samples(o)) / o.rate_hz + tail;
}

std::vector<std::string> phase_process_names(const Phase& phase) {
  if (phase.kind() == TRAIN) return {"physics", "sensing", "trainer"};
  return {"physics", "sensing", "planner", "controller"};
}

Scenario parse_scenario(const std::string& text, const std::string& origin, const std::string& base_dir) {
  Scenario s;
  google::protobuf::TextFormat::Parser parser;
  ErrorCollector errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &s)) {
    throw ScenarioError(origin + ": " + (errors.text.empty() ? "not a softloop.scenario.Scenario" : errors.text));
  }
  if (!s.robot_model().empty()) s.set_robot_model(resolve(s.robot_model(), base_dir));
  if (s.has_models_dir()) s.set_models_dir(resolve(s.models_dir(), base_dir));
  resolve_paths(s.mutable_defaults(), base_dir);
  for (auto& ph : *s.mutable_phases()) resolve_paths(ph.mutable_processes(), base_dir);
  validate(s, Check{origin});
  return s;
}

void validate_scenario(const Scenario& s, const std::string& origin) { validate(s, Check{origin}); }

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path, fs::path(path).parent_path().string());
}

const char* to_string(TimeMode m) { return m == REAL_TIME ? "real_time" : "lockstep"; }
const char* to_string(ControlMode m) { return m == OPEN ? "open" : "closed"; }
const char* to_string(LossPolicy p) { return p == RELAX ? "relax" : "hold"; }
const char* to_string(PhaseKind k) { return k == TRAIN ? "train" : k == TRACK ? "track" : "unspecified"; }

control::LawOptions law_options(const scenario::Controller& c) {
  control::LawOptions o;
  o.kind = control::parse_law_kind(c.law());
  o.max_target_step_m = c.max_target_step_m();
  o.relax_alpha = c.relax_alpha();
  o.integral_gain = c.integral_gain();
  o.integral_limit_m = c.integral_limit_m();
  o.mpc.horizon = static_cast<int>(c.mpc_horizon());
  o.mpc.moves = static_cast<int>(c.mpc_moves());
  o.mpc.rate_weight = c.mpc_rate_weight();
  o.mpc.disturbance_gain = c.mpc_disturbance_gain();
  o.mpc.iterations = static_cast<int>(c.mpc_iterations());
  o.mpc.extrapolate = c.mpc_extrapolate();
  return o;
}

}  // namespace softloop::orchestrate
