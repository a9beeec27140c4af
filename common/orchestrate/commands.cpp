#include "orchestrate/commands.hpp"

#include <filesystem>
#include <sstream>

#include "app/number.hpp"
#include "orchestrate/scenario.hpp"

namespace softloop::orchestrate {

namespace fs = std::filesystem;
using namespace softloop::scenario;

std::string PhaseFiles::tracking_csv(const std::string& d) { return (fs::path(d) / "tracking.csv").string(); }
std::string PhaseFiles::robot_state_csv(const std::string& d) { return (fs::path(d) / "robot_state.csv").string(); }
std::string PhaseFiles::commands_csv(const std::string& d) { return (fs::path(d) / "commands.csv").string(); }
std::string PhaseFiles::models_dir(const std::string& d) { return (fs::path(d) / "models").string(); }
std::string PhaseFiles::dataset(const std::string& d) { return (fs::path(d) / "models" / "dataset.pb").string(); }
std::string PhaseFiles::model(const std::string& models_dir, const std::string& kind) {
  return (fs::path(models_dir) / (kind + ".pb")).string();
}
std::string PhaseFiles::report(const std::string& d, const std::string& p) {
  return (fs::path(d) / (p + ".report.json")).string();
}
std::string PhaseFiles::log(const std::string& d, const std::string& p) { return (fs::path(d) / (p + ".log")).string(); }
std::string PhaseFiles::progress(const std::string& d) { return (fs::path(d) / "progress").string(); }
std::string PhaseFiles::recording(const std::string& d) { return (fs::path(d) / "recording.db").string(); }
std::string PhaseFiles::recorder_ready(const std::string& d) { return (fs::path(d) / "recorder.ready").string(); }

bool records(const Scenario& s) { return !s.has_record() || s.record(); }

std::uint64_t process_seed(std::uint64_t scenario_seed, const std::string& process) {
  // FNV-1a of the name, mixed with the scenario seed: independent streams per process.
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : process) h = (h ^ ch) * 1099511628211ULL;
  return (scenario_seed * 0x9E3779B97F4A7C15ULL) ^ h;
}

namespace {

std::string num(double v) { return app::number(v); }

// --security DIR/IDENTITY when the run is secured (the identities of deploy/security/make-security.sh).
void security(std::vector<std::string>& a, const PhaseContext& ctx, const std::string& identity) {
  if (!ctx.security_dir.empty()) a.insert(a.end(), {"--security", (fs::path(ctx.security_dir) / identity).string()});
}

std::string program(const Launch& l, const PhaseContext& ctx, const std::string& name) {
  if (l.has_program()) return l.program();
  return (fs::path(ctx.bin_dir) / ("softloop-" + name)).string();
}

// Options every DDS service takes (dds::add_service_options, app::add_log_level_option). Lockstep or real time
// is the physics' choice (--real-time-factor); the others follow its Clock.
void common(std::vector<std::string>& a, const Scenario& s, const Launch& l, const PhaseContext& ctx,
            const std::string& identity) {
  const Time t = effective_time(s);
  a.insert(a.end(), {"--domain", std::to_string(ctx.domain), "--log-level", l.log_level(), "--timeout",
                     num(t.step_timeout_s())});
  if (ctx.own_domain) a.insert(a.end(), {"--discovery-wait", "0"});
  security(a, ctx, identity);
}

// --rt-priority P for a process of the loop when the scenario asks for it (Time.real_time_priority).
void rt_priority(std::vector<std::string>& a, const Time& t) {
  if (t.mode() == REAL_TIME && t.real_time_priority() != 0) {
    a.insert(a.end(), {"--rt-priority", std::to_string(t.real_time_priority())});
  }
}

void finish(std::vector<std::string>& a, const Launch& l) { a.insert(a.end(), l.extra_args().begin(), l.extra_args().end()); }

}  // namespace

ProcessSpec floor_command(const PhaseContext& ctx) {
  std::vector<std::string> a{(fs::path(ctx.bin_dir) / "softloop-ping").string(), "--domain", std::to_string(ctx.domain),
                             "--count", "500", "--report", PhaseFiles::report(ctx.phase_dir, "ping")};
  security(a, ctx, "ping");
  return {"ping", a, PhaseFiles::log(ctx.phase_dir, "ping")};
}

std::vector<ProcessSpec> phase_commands(const Scenario& s, const Phase& phase, const PhaseContext& ctx) {
  const Processes p = effective_processes(s, phase);
  const Time t = effective_time(s);
  const std::vector<std::string> names = phase_process_names(phase);
  std::vector<ProcessSpec> out;
  auto spec = [&](const std::string& name, std::vector<std::string> argv) {
    out.push_back({name, std::move(argv), PhaseFiles::log(ctx.phase_dir, name)});
  };


  {  // physics: the clock master; waits for every other process of the phase
    const Physics& o = p.physics();
    std::vector<std::string> a{program(o.launch(), ctx, "physics")};
    common(a, s, o.launch(), ctx, "physics");
    std::string participants;
    for (std::size_t i = 1; i < names.size(); ++i) participants += (i > 1 ? "," : "") + names[i];
    a.insert(a.end(), {"--model", o.has_model_file() ? o.model_file() : s.robot_model(), "--dynamics", o.dynamics(), "--state-rate", num(o.rate_hz()),
                       "--step", num(phase_step_s(s, phase)), "--duration", num(phase_duration_s(s, phase)),
                       "--participants", participants, "--out", PhaseFiles::robot_state_csv(ctx.phase_dir),
                       "--report", PhaseFiles::report(ctx.phase_dir, "physics")});
    if (t.mode() == REAL_TIME) a.insert(a.end(), {"--real-time", num(t.real_time_factor())});
    rt_priority(a, t);
    if (o.has_on_command_loss()) a.insert(a.end(), {"--on-command-loss", to_string(o.on_command_loss())});
    if (o.has_relax_after_s()) a.insert(a.end(), {"--relax-after", num(o.relax_after_s())});
    finish(a, o.launch());
    spec("physics", a);
  }
  {
    const Sensing& o = p.sensing();
    std::vector<std::string> a{program(o.launch(), ctx, "sensing")};
    common(a, s, o.launch(), ctx, "sensing");
    a.insert(a.end(), {"--rate", num(o.rate_hz()), "--latency", num(o.latency_s()), "--jitter", num(o.jitter_s()),
                       "--noise-sigma", num(o.noise_sigma_m()), "--drop", num(o.drop_probability()), "--seed",
                       std::to_string(process_seed(s.seed(), "sensing")), "--report",
                       PhaseFiles::report(ctx.phase_dir, "sensing")});
    rt_priority(a, t);
    finish(a, o.launch());
    spec("sensing", a);
  }
  if (phase.kind() == TRAIN) {
    const Trainer& o = p.trainer();
    std::vector<std::string> a{program(o.launch(), ctx, "trainer")};
    common(a, s, o.launch(), ctx, "trainer");
    a.insert(a.end(), {"--robot-model", s.robot_model(), "--rate", num(o.rate_hz()), "--latency", num(o.latency_s()),
                       "--duration", num(o.babble_duration_s()), "--epochs", std::to_string(o.epochs()),
                       "--hidden-forward", std::to_string(o.hidden_forward()), "--hidden-inverse",
                       std::to_string(o.hidden_inverse()), "--divide", o.divide(), "--seed",
                       std::to_string(process_seed(s.seed(), "trainer")), "--out", PhaseFiles::models_dir(ctx.phase_dir),
                       "--report", PhaseFiles::report(ctx.phase_dir, "trainer"), "--progress",
                       PhaseFiles::progress(ctx.phase_dir)});
    finish(a, o.launch());
    spec("trainer", a);
  } else {
    const Planner& o = p.planner();
    std::vector<std::string> a{program(o.launch(), ctx, "planner")};
    common(a, s, o.launch(), ctx, "planner");
    a.insert(a.end(), {"--workspace", o.has_workspace_file() ? o.workspace_file() : ctx.dataset_file, "--rate",
                       num(o.rate_hz()), "--latency", num(o.latency_s()), "--paths", std::to_string(o.paths()),
                       "--segment", num(o.segment_s()), "--dwell", num(o.dwell_s()), "--max-step", num(o.max_step_m()),
                       "--min-segment", num(o.min_segment_m()), "--snap", o.snap() ? "true" : "false", "--seed",
                       std::to_string(process_seed(s.seed(), "planner")), "--tracking-csv",
                       PhaseFiles::tracking_csv(ctx.phase_dir), "--report", PhaseFiles::report(ctx.phase_dir, "planner"),
                       "--progress", PhaseFiles::progress(ctx.phase_dir)});
    rt_priority(a, t);
    finish(a, o.launch());
    spec("planner", a);

    const Controller& c = p.controller();
    std::vector<std::string> b{program(c.launch(), ctx, "controller")};
    common(b, s, c.launch(), ctx, "controller");
    const control::LawOptions law = law_options(c);
    b.insert(b.end(), {"--robot-model", s.robot_model(), "--law", c.law(), "--model",
                       c.has_model_file() ? c.model_file()
                                          : PhaseFiles::model(ctx.models_dir, control::required_model(law.kind)),
                       "--rate", num(c.rate_hz()), "--latency", num(c.latency_s()), "--mode", to_string(c.mode()),
                       "--start-delay", num(c.start_delay_s()), "--measurement-timeout", num(c.measurement_timeout_s()),
                       "--on-loss", to_string(c.on_loss())});
    if (law.kind == control::LawKind::mpc) {
      b.insert(b.end(), {"--mpc-horizon", std::to_string(law.mpc.horizon), "--mpc-moves", std::to_string(law.mpc.moves),
                         "--mpc-rate-weight", num(law.mpc.rate_weight), "--mpc-disturbance-gain",
                         num(law.mpc.disturbance_gain), "--mpc-iterations", std::to_string(law.mpc.iterations),
                         "--mpc-extrapolate", law.mpc.extrapolate ? "true" : "false"});
    } else {
      b.insert(b.end(), {"--max-target-step", num(law.max_target_step_m)});
      if (law.kind == control::LawKind::integral) {
        b.insert(b.end(), {"--relax-alpha", num(law.relax_alpha), "--integral-gain", num(law.integral_gain),
                           "--integral-limit", num(law.integral_limit_m)});
      }
    }
    b.insert(b.end(), {"--commands-csv", PhaseFiles::commands_csv(ctx.phase_dir), "--report",
                       PhaseFiles::report(ctx.phase_dir, "controller")});
    rt_priority(b, t);
    finish(b, c.launch());
    spec("controller", b);
  }
  if (records(s)) {  // every topic of the phase; stopped with SIGTERM when the phase ends (it commits and exits 0)
    std::vector<std::string> a{(fs::path(ctx.bin_dir) / "softloop-record").string(), "--domain",
                               std::to_string(ctx.domain), "--log-level", "warn", "--out",
                               PhaseFiles::recording(ctx.phase_dir), "--ready-file",
                               PhaseFiles::recorder_ready(ctx.phase_dir)};
    security(a, ctx, "record");
    spec("recorder", a);
  }
  return out;
}

std::string command_line(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& a : argv) {
    if (!line.empty()) line += ' ';
    const bool plain = !a.empty() && a.find_first_not_of(
        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_=./,:+@%") == std::string::npos;
    if (plain) {
      line += a;
    } else {
      line += '\'';
      for (char ch : a) line += (ch == '\'') ? std::string("'\\''") : std::string(1, ch);
      line += '\'';
    }
  }
  return line;
}

}  // namespace softloop::orchestrate
