#include "orchestrate/run.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include "app/atomic_file.hpp"
#include "app/shutdown.hpp"
#include "cosim/loop_latency.hpp"
#include "orchestrate/commands.hpp"
#include "orchestrate/domain.hpp"
#include "orchestrate/progress_line.hpp"
#include "orchestrate/scenario.hpp"
#include "orchestrate/shm.hpp"
#include "orchestrate/summary.hpp"
#include "orchestrate/supervisor.hpp"
#include "orchestrate/tracking.hpp"

#include <google/protobuf/util/json_util.h>
#include <spdlog/spdlog.h>

namespace softloop::orchestrate {

namespace fs = std::filesystem;
using namespace softloop::scenario;
using Clock = std::chrono::steady_clock;

namespace {

// With Scenario.models_dir the trained models are given: TRAIN phases are not run.
bool skipped(const Scenario& s, const Phase& phase) { return s.has_models_dir() && phase.kind() == TRAIN; }

// The babbling dataset of Scenario.models_dir ("" without one): the planner's workspace.
std::string trained_dataset(const Scenario& s) {
  return s.has_models_dir() ? (fs::path(s.models_dir()) / "dataset.pb").string() : std::string();
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The recorder runs and nothing else does: the phase's samples are all written.
bool only_recorder_left(const ProcessGroup& group) {
  bool recorder = false;
  for (const auto& p : group.statuses()) {
    if (!p.running) continue;
    if (p.name != "recorder") return false;
    recorder = true;
  }
  return recorder;
}

struct PhaseResult {
  std::string name;
  PhaseKind kind = PHASE_KIND_UNSPECIFIED;
  bool ok = false;
  std::string error;
  double wall_s = 0;
  double sim_s = 0;
  std::vector<ProcessStatus> processes;
  std::map<std::string, std::string> reports;  // process -> ProcessReport JSON
  std::optional<TrackingError> tracking;
  std::string models_dir, dataset_file, tracking_csv, recording;
  std::vector<std::string> leftover_processes, leftover_shm;
  std::string floor_report;  // softloop-ping's ProcessReport JSON (real-time phases)
};

// A progress file (app::ProgressFile): the simulated time [s], then an optional detail line.
struct Progress {
  double t = 0;        // [s]
  std::string detail;  // e.g. the trainer's epochs
};

Progress read_progress(const std::string& path) {
  std::ifstream in(path);
  Progress p;
  if (!(in >> p.t) || !std::isfinite(p.t)) p.t = 0;
  in >> std::ws;
  std::getline(in, p.detail);
  return p;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return "";
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Appends "PID PHASE NAME" of the process just started to RunOptions.pid_file.
void record_pid(const RunOptions& o, const std::string& phase, const ProcessGroup& group) {
  if (o.pid_file.empty() || group.statuses().empty()) return;
  std::ofstream out(o.pid_file, std::ios::app);
  const ProcessStatus& p = group.statuses().back();
  out << p.pid << " " << phase << " " << p.name << std::endl;
}

// Returns once the recorder's ready file exists; throws std::runtime_error when the recorder exits first, when
// `timeout_s` passes, or on SIGINT/SIGTERM.
void await_recorder(ProcessGroup& group, const std::string& ready_file, double timeout_s) {
  const auto give_up = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (!fs::exists(ready_file)) {
    for (const ProcessStatus& p : group.poll()) {
      if (p.name == "recorder") throw std::runtime_error("the recorder " + p.describe() + " before recording; log " + p.log_path);
    }
    if (app::stop_requested()) throw std::runtime_error("interrupted while waiting for the recorder");
    if (Clock::now() > give_up) {
      throw std::runtime_error("the recorder did not write " + ready_file + " within " + std::to_string(timeout_s) +
                               " s (time.step_timeout_s)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::string failure_text(const std::string& phase, const ProcessStatus& p) {
  std::string text = "phase " + phase + ": process " + p.name + " (pid " + std::to_string(p.pid) + ") " +
                     p.describe() + "; log " + p.log_path;
  const std::string tail = tail_of_file(p.log_path, 8);
  if (!tail.empty()) text += "\n--- last lines of " + p.log_path + " ---\n" + tail;
  return text;
}

PhaseResult run_phase(const Scenario& s, const Phase& phase, int index, const PhaseContext& ctx,
                      const RunOptions& o, ProgressLine& progress) {
  PhaseResult r;
  r.name = phase.name();
  r.kind = phase.kind();
  const Time time = effective_time(s);
  const double duration = phase_duration_s(s, phase);
  const auto grace = std::chrono::milliseconds(
      static_cast<long>(1000 * (s.has_stop_grace_s() ? s.stop_grace_s() : 5.0)));
  const auto t0 = Clock::now();
  const std::set<std::string> shm_before = shm_snapshot();

  if (time.mode() == REAL_TIME) {
    // The transport floor on this domain, measured before the phase's processes start (a few hundred ms).
    ProcessGroup ping;
    const ProcessSpec spec = floor_command(ctx);
    try {
      ping.start(spec);
      record_pid(o, phase.name(), ping);
      const auto deadline = Clock::now() + std::chrono::seconds(60);
      while (ping.any_running() && Clock::now() < deadline && !app::stop_requested()) {
        ping.poll();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      ping.stop_all(std::chrono::milliseconds(1000));
      r.floor_report = read_file(PhaseFiles::report(ctx.phase_dir, "ping"));
    } catch (const std::exception& e) {
      spdlog::warn("phase {}: cannot measure the transport floor: {}", phase.name(), e.what());
    }
    if (r.floor_report.empty()) spdlog::warn("phase {}: no transport floor measured; see {}", phase.name(), spec.log_path);
  }

  ProcessGroup group;
  std::vector<ProcessSpec> specs = phase_commands(s, phase, ctx);
  try {
    // the recorder first, the others once it is on the domain: their discovery finds it as they start, and it
    // matches their writers by the run's first steps (their transient-local history covers those)
    for (const auto& spec : specs) {
      if (spec.name == "recorder") {
        group.start(spec);
        record_pid(o, phase.name(), group);
        await_recorder(group, PhaseFiles::recorder_ready(ctx.phase_dir), time.step_timeout_s());
      }
    }
    for (const auto& spec : specs) {
      if (spec.name != "recorder") {
        group.start(spec);
        record_pid(o, phase.name(), group);
      }
    }
  } catch (const std::exception& e) {
    r.error = "phase " + phase.name() + ": " + e.what();
  }

  std::optional<Clock::time_point> physics_done;
  std::map<std::string, Clock::time_point> terminated_at;  // when the phase's end sent each one SIGTERM
  auto last_progress = Clock::now();
  while (r.error.empty()) {
    if (app::stop_requested()) {
      r.error = "phase " + phase.name() + ": interrupted (signal " + std::to_string(app::stop_signal()) +
                "); stopping every process";
      break;
    }
    for (const ProcessStatus& p : group.poll()) {
      const bool clean_stop = p.stopped_by_us && (p.succeeded() || p.signal == SIGTERM);
      if (!p.succeeded() && !clean_stop && r.error.empty()) r.error = failure_text(phase.name(), p);
      if (p.name == "physics" && p.succeeded()) physics_done = Clock::now();
    }
    if (!r.error.empty() || !group.any_running()) break;
    if (physics_done) {
      // Simulation over: the trainer may still be training; everyone else is told to finish.
      const double since = seconds_since(*physics_done);
      for (const auto& p : group.statuses()) {
        if (!p.running || p.stopped_by_us) continue;
        if (p.name == "trainer") {
          if (since > time.finish_timeout_s()) {
            r.error = "phase " + phase.name() + ": trainer still running " + std::to_string(since) +
                      " s after the simulation ended (time.finish_timeout_s = " +
                      std::to_string(time.finish_timeout_s()) + "); log " + p.log_path;
          }
        } else if (since > 1.0 || (p.name == "recorder" && only_recorder_left(group))) {
          // the others end with the run's last Clock; the recorder, at once when they are gone (their writers
          // waited for its acknowledgements before exiting, and it takes what is still arriving before it closes)
          group.terminate(p.name);
          terminated_at.emplace(p.name, Clock::now());
        }
      }
      // One that ignores SIGTERM for the whole grace is killed below (stop_all) and the phase fails naming it.
      bool overdue = false;
      for (const auto& p : group.statuses()) {
        const auto t = terminated_at.find(p.name);
        if (p.running && t != terminated_at.end() && Clock::now() - t->second > grace) overdue = true;
      }
      if (overdue) break;
    }
    if (o.progress && seconds_since(last_progress) >= o.progress_period_s) {
      last_progress = Clock::now();
      const Progress p = read_progress(PhaseFiles::progress(ctx.phase_dir));
      const double t = physics_done ? duration : p.t;
      const double wall = seconds_since(t0);
      char line[256];
      std::snprintf(line, sizeof line, "[%d/%d] %-14s t = %7.2f / %.2f s   real-time factor %6.2f   wall %6.1f s",
                    index + 1, s.phases_size(), phase.name().c_str(), t, duration, wall > 0 ? t / wall : 0.0, wall);
      std::string text = line;
      if (physics_done && phase.kind() == TRAIN) text += "   training: " + (p.detail.empty() ? "starting" : p.detail);
      progress.status(text);
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(o.poll_period_s));
  }
  group.stop_all(grace);
  for (const auto& p : group.statuses()) {
    if (p.killed_by_us && r.error.empty()) {
      r.error = "phase " + phase.name() + ": process " + p.name + " ignored SIGTERM and was killed; log " + p.log_path;
    }
  }
  r.processes = group.statuses();
  r.wall_s = seconds_since(t0);
  r.sim_s = physics_done ? duration : read_progress(PhaseFiles::progress(ctx.phase_dir)).t;

  r.leftover_processes = group.leftovers();
  if (!r.leftover_processes.empty() && r.error.empty()) {
    r.error = "phase " + phase.name() + ": processes left running: " + r.leftover_processes.front();
  }
  // Fast DDS releases its segments on clean exit; give the kernel a moment to drop the last mappings.
  r.leftover_shm = shm_leftovers(shm_before);
  if (!r.leftover_shm.empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    r.leftover_shm = shm_leftovers(shm_before);
  }
  if (!r.leftover_shm.empty() && r.error.empty()) {
    r.error = "phase " + phase.name() + ": left behind in /dev/shm: " + r.leftover_shm.front() + " (and " +
              std::to_string(r.leftover_shm.size() - 1) + " more)";
  }

  if (records(s) && fs::exists(PhaseFiles::recording(ctx.phase_dir))) r.recording = PhaseFiles::recording(ctx.phase_dir);
  for (const auto& spec : specs) {
    const std::string report = read_file(PhaseFiles::report(ctx.phase_dir, spec.name));
    if (!report.empty()) r.reports[spec.name] = report;
  }
  if (r.error.empty()) {
    try {
      if (phase.kind() == TRAIN) {
        r.models_dir = PhaseFiles::models_dir(ctx.phase_dir);
        r.dataset_file = PhaseFiles::dataset(ctx.phase_dir);
        std::vector<std::string> files{r.dataset_file};
        for (const char* kind : {"forward1", "forward2", "inverse", "inverse2"})
          files.push_back(PhaseFiles::model(r.models_dir, kind));
        for (const auto& f : files) {
          if (!fs::exists(f)) throw std::runtime_error("the trainer did not write " + f);
        }
      } else {
        r.tracking_csv = PhaseFiles::tracking_csv(ctx.phase_dir);
        r.tracking = tracking_error(read_csv(r.tracking_csv));
      }
    } catch (const std::exception& e) {
      r.error = "phase " + phase.name() + ": " + e.what();
    }
  }
  r.ok = r.error.empty();
  return r;
}

run_summary::PhaseSummary phase_summary(const PhaseResult& r) {
  run_summary::PhaseSummary p;
  p.set_kind(to_string(r.kind));
  p.set_ok(r.ok);
  if (!r.ok) p.set_error(r.error);
  p.set_wall_seconds(r.wall_s);
  p.set_sim_seconds(r.sim_s);
  p.set_real_time_factor(r.wall_s > 0 ? r.sim_s / r.wall_s : 0.0);
  if (r.tracking) {
    p.set_rms_error_m(r.tracking->rms_m);
    p.set_max_error_m(r.tracking->max_m);
    p.set_final_error_m(r.tracking->final_m);
    p.set_samples(static_cast<std::int32_t>(r.tracking->samples));
    p.set_tracking_csv(r.tracking_csv);
  }
  if (!r.models_dir.empty()) {
    p.set_models(r.models_dir);
    p.set_dataset(r.dataset_file);
  }
  for (const auto& proc : r.processes) {
    run_summary::ProcessSummary& ps = (*p.mutable_processes())[proc.name];
    ps.set_status(proc.describe());
    ps.set_exit_code(proc.exit_code);
    ps.set_signal(proc.signal);
    ps.set_stopped_by_run(proc.stopped_by_us);
    ps.set_wall_seconds(proc.wall_s);
    ps.set_log(proc.log_path);
    const auto it = r.reports.find(proc.name);
    if (it != r.reports.end() && !google::protobuf::util::JsonStringToMessage(it->second, ps.mutable_report()).ok()) {
      spdlog::warn("phase {}: the report of {} is not a ProcessReport; left out of summary.json", r.name, proc.name);
      ps.clear_report();
    }
  }
  const auto physics = p.processes().find("physics");
  if (physics != p.processes().end() && physics->second.has_report()) {
    const auto& c = physics->second.report().counters();
    const auto counter = [](const auto& map, const char* key) {
      const auto it = map.find(key);
      return it == map.end() ? 0.0 : static_cast<double>(it->second);
    };
    if (counter(c, "loop_latency_samples") > 0) {
      run_summary::LoopLatency& l = *p.mutable_latency_us();
      l.set_samples(static_cast<std::uint64_t>(counter(c, "loop_latency_samples")));
      l.set_p50(counter(c, "loop_latency_p50_ns") / 1e3);
      l.set_p99(counter(c, "loop_latency_p99_ns") / 1e3);
      l.set_max(counter(c, "loop_latency_max_ns") / 1e3);
      for (std::size_t i = 0; i <= cosim::kLatencyBinEdgesUs.size(); ++i) {
        run_summary::LatencyBin& b = *l.add_histogram();
        if (i < cosim::kLatencyBinEdgesUs.size()) b.set_upper_us(cosim::kLatencyBinEdgesUs[i]);
        b.set_count(static_cast<std::uint64_t>(counter(c, cosim::latency_bin_counter(i).c_str())));
      }
      scenario::ProcessReport floor;
      if (!r.floor_report.empty() && google::protobuf::util::JsonStringToMessage(r.floor_report, &floor).ok()) {
        l.set_floor_one_way(counter(floor.counters(), "one_way_p50_ns") / 1e3);
        l.set_floor_one_way_p99(counter(floor.counters(), "one_way_p99_ns") / 1e3);
      }
    }
  }
  if (!r.recording.empty()) p.set_recording(r.recording);
  for (const auto& l : r.leftover_processes) p.add_leftover_processes(l);
  for (const auto& l : r.leftover_shm) p.add_leftover_shm(l);
  return p;
}

}  // namespace

unsigned run_domain(const Scenario& s, const RunOptions& o) {
  if (s.has_domain()) return s.domain();
  const std::set<unsigned> shm_busy = domains_with_shm_ports(shm_snapshot());
  return pick_domain(getpid(), [&](unsigned d) {
    return shm_busy.count(d) || reserved_by_another(d, getpid()) || (o.domain_in_use && o.domain_in_use(d));
  });
}

std::string print_commands(const Scenario& s, const RunOptions& o) {
  const std::string results = o.results_dir.empty() ? s.results_dir() : o.results_dir;
  std::string out;
  std::string models_dir = s.models_dir(), dataset_file = trained_dataset(s);
  const unsigned domain = run_domain(s, o);
  for (const Phase& phase : s.phases()) {
    if (skipped(s, phase)) continue;
    // run by hand, on a domain nobody reserved: the processes watch it for duplicates (own_domain false)
    PhaseContext ctx{o.bin_dir, (fs::path(results) / phase.name()).string(), domain, models_dir, dataset_file,
                     o.security_dir};
    for (const auto& spec : phase_commands(s, phase, ctx)) {
      out += phase.name() + " " + spec.name + " " + command_line(spec.argv) + "\n";
    }
    if (phase.kind() == TRAIN) {
      models_dir = PhaseFiles::models_dir(ctx.phase_dir);
      dataset_file = PhaseFiles::dataset(ctx.phase_dir);
    }
  }
  return out;
}

RunResult run_scenario(const Scenario& s, const RunOptions& o) {
  RunResult result;
  const auto t0 = Clock::now();
  const std::string results = o.results_dir.empty() ? s.results_dir() : o.results_dir;
  fs::create_directories(results);
  result.summary_path = (fs::path(results) / "summary.json").string();
  // The scenario's domain, or a free one reserved for this run until it returns.
  const unsigned domain = s.has_domain() ? s.domain() : choose_and_reserve_domain(getpid(), o.domain_in_use);
  struct Release {
    bool reserved;
    unsigned d;
    ~Release() {
      if (reserved) release_domain(d, getpid());
    }
  } release{!s.has_domain(), domain};

  std::vector<PhaseResult> phases;
  ProgressLine progress(o.progress, o.progress_in_place);
  std::string models_dir = s.models_dir(), dataset_file = trained_dataset(s);
  std::vector<std::string> skipped_phases;
  for (int i = 0; i < s.phases_size(); ++i) {
    const Phase& phase = s.phases(i);
    if (skipped(s, phase)) {
      skipped_phases.push_back(phase.name());
      progress.print("[" + std::to_string(i + 1) + "/" + std::to_string(s.phases_size()) + "] " + phase.name() +
                     ": skipped, models from " + s.models_dir());
      continue;
    }
    const std::string dir = (fs::path(results) / phase.name()).string();
    fs::remove_all(dir);
    fs::create_directories(dir);
    PhaseContext ctx{o.bin_dir, dir, domain, models_dir, dataset_file, o.security_dir, !s.has_domain()};
    {
      std::ostringstream line;
      line << "[" << i + 1 << "/" << s.phases_size() << "] " << phase.name() << ": " << to_string(phase.kind()) << ", "
           << phase_duration_s(s, phase) << " s simulated, domain " << domain << ", logs in " << dir;
      progress.print(line.str());
    }
    phases.push_back(run_phase(s, phase, i, ctx, o, progress));
    const PhaseResult& r = phases.back();
    if (!r.ok) {
      result.error = r.error;
      result.interrupted = app::stop_requested();
      break;
    }
    if (r.kind == TRAIN) {
      models_dir = r.models_dir;
      dataset_file = r.dataset_file;
    }
    {
      std::ostringstream line;
      line << "[" << i + 1 << "/" << s.phases_size() << "] " << phase.name() << ": done in " << r.wall_s << " s wall";
      if (r.tracking) line << ", RMS tracking error " << r.tracking->rms_m * 1e3 << " mm";
      progress.print(line.str());
    }
  }
  result.ok = result.error.empty();

  std::vector<std::string> plots;
  std::string plot_error;
  const bool any_track = std::any_of(phases.begin(), phases.end(), [](const PhaseResult& r) { return r.kind == TRACK; });
  if (result.ok && !o.plot_script.empty() && any_track) {
    const std::string log = (fs::path(results) / "plot.log").string();
    std::vector<std::string> argv{o.python, o.plot_script, results};
    for (const auto& r : phases) {
      if (r.kind == TRACK) argv.push_back(r.name);
    }
    const std::string cmd = command_line(argv) + " > " + command_line({log}) + " 2>&1";
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
      plot_error = "plotting failed (" + cmd + "), see " + log;
    }
    for (const auto& e : fs::recursive_directory_iterator(results)) {
      if (e.path().extension() == ".png") plots.push_back(e.path().string());
    }
    std::sort(plots.begin(), plots.end());
  }
  result.wall_s = seconds_since(t0);

  run_summary::RunSummary summary;
  summary.set_scenario(s.name());
  summary.set_seed(s.seed());
  summary.set_time_mode(to_string(effective_time(s).mode()));
  summary.set_domain(domain);
  summary.set_ok(result.ok);
  if (!result.ok) summary.set_error(result.error);
  summary.set_wall_seconds(result.wall_s);
  double sim = 0;
  for (const auto& r : phases) sim += r.sim_s;
  summary.set_sim_seconds(sim);
  summary.set_real_time_factor(result.wall_s > 0 ? sim / result.wall_s : 0.0);
  std::vector<run_summary::PhaseSummary> phase_summaries;
  for (const auto& r : phases) {
    summary.add_phases(r.name);
    phase_summaries.push_back(phase_summary(r));
  }
  if (s.has_models_dir()) summary.set_models_dir(s.models_dir());
  for (const auto& p : skipped_phases) summary.add_skipped_phases(p);
  for (const auto& p : plots) summary.add_plots(p);
  if (!plot_error.empty()) summary.set_plot_error(plot_error);
  app::write_file_atomically(result.summary_path, summary_json(summary, phase_summaries));
  return result;
}

}  // namespace softloop::orchestrate
