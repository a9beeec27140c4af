#include "experiment/runner.hpp"

#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <thread>

#include <unistd.h>

#include <google/protobuf/text_format.h>

#include "app/atomic_file.hpp"
#include "app/number.hpp"
#include "app/shutdown.hpp"
#include "orchestrate/commands.hpp"
#include "orchestrate/scenario.hpp"
#include "orchestrate/supervisor.hpp"

namespace softloop::experiment {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using orchestrate::command_line;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) return "";
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string print(const google::protobuf::Message& m) {
  std::string out;
  google::protobuf::TextFormat::PrintToString(m, &out);
  return out;
}

// Writes `text` unless the file already holds exactly it (so that an unchanged point keeps its file).
void write_if_changed(const std::string& path, const std::string& text) {
  if (fs::exists(path) && read_text(path) == text) return;
  fs::create_directories(fs::path(path).parent_path());
  app::write_file_atomically(path, text);
}

std::string abs(const std::string& p) { return fs::absolute(p).lexically_normal().string(); }

std::string rel(const std::string& path, const std::string& base) {
  const fs::path r = fs::path(path).lexically_relative(base);
  return (r.empty() || r.native().rfind("..", 0) == 0) ? path : r.string();
}

std::string cache_dir(const RunConfig& c) {
  return abs(c.cache_dir.empty() ? (fs::path(c.results_dir) / "training").string() : c.cache_dir);
}

std::string header(const Design& d) {
  return "# A point of the experiment \"" + d.experiment.name() +
         "\", written by softloop-experiment. Schema: idl/scenario.proto.\n";
}

std::string duration_text(double s) {
  char b[32];
  if (s < 60) {
    std::snprintf(b, sizeof b, "%.0fs", s);
  } else if (s < 3600) {
    std::snprintf(b, sizeof b, "%dm%02ds", int(s) / 60, int(s) % 60);
  } else {
    std::snprintf(b, sizeof b, "%dh%02dm", int(s) / 3600, (int(s) % 3600) / 60);
  }
  return b;
}

// softloop-run on the scenario; every process it starts is listed in `pids` beside the scenario (--pid-file).
std::vector<std::string> run_argv(const RunConfig& c, const std::string& scenario_file) {
  std::vector<std::string> argv{c.run_program, "--scenario", scenario_file, "--pid-file",
                                (fs::path(scenario_file).parent_path() / "pids").string()};
  if (!c.point_plots) argv.push_back("--no-plots");
  return argv;
}

// The error of a finished softloop-run: its summary's, else the tail of its output.
std::string failure(const std::string& run_dir, const std::string& log, const orchestrate::ProcessStatus& st) {
  std::string error;
  const std::string summary = (fs::path(run_dir) / "summary.json").string();
  if (fs::exists(summary)) {
    try {
      error = read_summary(summary).run.error();
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (error.empty()) {
    error = "softloop-run " + st.describe();
    const std::string tail = orchestrate::tail_of_file(log, 6);
    if (!tail.empty()) error += "\n" + tail;
  }
  return error;
}

// The offline evaluation of one training's models: held-out inputs recorded by softloop-learn on the training's
// robot model at its rate, each model's `softloop-learn eval` on each (and the first-order physics' compare), one
// JSON line per file; the time series as `softloop-learn export` CSVs: INPUT.csv (the ground truth), INPUT-MODEL.csv
// (the model's one-step and free-run predictions), INPUT-physics1.csv (the first-order physics); `done` last. Runs
// in its own folder.
std::string eval_script(const Evaluation& ev, const RunConfig& c, const scenario::Scenario& training,
                        const std::string& phase) {
  const scenario::Processes p = orchestrate::effective_processes(training, training.phases(0));
  const std::string models = orchestrate::PhaseFiles::models_dir((fs::path(training.results_dir()) / phase).string());
  const std::string L = command_line({c.learn_program}), M = command_line({training.robot_model()});
  const std::string rate = app::number(p.trainer().rate_hz());
  std::string sh = "#!/bin/sh\n# softloop-experiment: offline evaluation of the models in " + models +
                   " (Experiment.evaluation); generated.\nset -e\ncd \"$(dirname \"$0\")\"\nrm -f done\n";
  for (const auto& in : ev.inputs()) {
    std::string args;
    for (const auto& a : in.babble_args()) {
      args += ' ';
      args += command_line({a});
    }
    const std::string& n = in.name();
    sh += L + " babble --model " + M + " --rate " + rate + args + " --out " + n + ".pb > " + n + ".babble.log 2>&1\n";
    sh += L + " export --data " + n + ".pb --out " + n + ".csv > " + n + ".export.log 2>&1\n";
    for (const auto& m : ev.models()) {
      const std::string model = command_line({orchestrate::PhaseFiles::model(models, m)});
      sh += L + " eval --model " + model + " --data " + n + ".pb 2> " + n + "-" + m + ".log | tail -n 1 > " + n + "-" + m +
            ".json\n";
      sh += L + " export --data " + n + ".pb --model " + model + " --out " + n + "-" + m + ".csv > " + n + "-" + m +
            ".export.log 2>&1\n";
    }
    if (in.first_order_physics()) {
      sh += L + " babble --model " + M + " --rate " + rate + args + " --dynamics first_order --out " + n +
            "-physics1.pb > " + n + "-physics1.babble.log 2>&1\n";
      sh += L + " compare --data " + n + "-physics1.pb --reference " + n + ".pb 2> " + n + "-physics1.log | tail -n 1 > " +
            n + "-physics1.json\n";
      sh += L + " export --data " + n + "-physics1.pb --out " + n + "-physics1.csv > " + n + "-physics1.export.log 2>&1\n";
    }
  }
  return sh + "touch done\n";
}

}  // namespace

ExperimentRecord prepare(const Design& d, const RunConfig& c) {
  const std::string results = abs(c.results_dir);
  const std::string cache = cache_dir(c);
  fs::create_directories(results);
  ExperimentRecord rec;
  const Experiment& e = d.experiment;
  rec.set_name(e.name().empty() ? "experiment" : e.name());
  rec.set_description(e.description());
  rec.set_experiment_file(d.origin == "command line" ? "" : d.origin);
  rec.set_scenario(e.scenario());
  rec.set_command(c.command);
  rec.set_quick(d.quick);
  rec.set_repeats(e.has_repeats() ? e.repeats() : 1);
  for (const auto& m : e.metrics()) rec.add_metrics(m);
  if (rec.metrics_size() == 0) rec.add_metrics("rms_error_m");
  for (const auto& a : e.axes()) *rec.add_axes() = axis_record(a);
  *rec.mutable_evaluation() = e.evaluation();
  *rec.mutable_crossings() = e.crossings();
  for (const auto& [key, t] : d.trainings) {
    const std::string dir = (fs::path(cache) / key).string();
    scenario::Scenario s = t.scenario;
    if (!t.model_text.empty()) {
      const std::string model = (fs::path(results) / model_file_name(t.model_text)).string();
      write_if_changed(model, t.model_text);
      s.set_robot_model(model);
    }
    s.set_results_dir((fs::path(dir) / "run").string());
    s.clear_domain();
    write_if_changed((fs::path(dir) / "scenario.pbtxt").string(), header(d) + print(s));
    TrainingRecord* tr = rec.add_trainings();
    tr->set_key(key);
    tr->set_dir(rel((fs::path(dir) / "run").string(), results));
    tr->set_models_dir(rel(orchestrate::PhaseFiles::models_dir((fs::path(dir) / "run" / t.phase).string()), results));
    tr->set_status("pending");
    if (e.evaluation().inputs_size() > 0) {
      const std::string script = eval_script(e.evaluation(), c, s, t.phase);
      const fs::path eval_dir = fs::path(dir) / ("eval-" + short_hash(script));
      write_if_changed((eval_dir / "eval.sh").string(), script);
      tr->set_eval_dir(rel(eval_dir.string(), results));
      tr->set_eval_status(fs::exists(eval_dir / "done") ? "done" : "pending");
    }
  }
  for (const Point& p : d.points) {
    const fs::path dir = fs::path(results) / "points" / p.id;
    scenario::Scenario s = p.scenario;
    if (!p.model_text.empty()) {
      const std::string model = (fs::path(results) / model_file_name(p.model_text)).string();
      write_if_changed(model, p.model_text);
      s.set_robot_model(model);
    }
    if (!p.training_key.empty()) {
      const Training& t = d.trainings.at(p.training_key);
      s.set_models_dir(
          orchestrate::PhaseFiles::models_dir((fs::path(cache) / p.training_key / "run" / t.phase).string()));
    }
    s.set_results_dir((dir / "run").string());
    s.clear_domain();
    const std::string file = (dir / "scenario.pbtxt").string();
    const std::string text = header(d) + print(s);
    const bool same = fs::exists(file) && read_text(file) == text;
    if (!same) fs::remove_all(dir / "run");  // an earlier run of another scenario is stale
    write_if_changed(file, text);
    PointRecord* pr = rec.add_points();
    pr->set_id(p.id);
    pr->set_index(static_cast<std::uint32_t>(p.index));
    pr->set_repeat(static_cast<std::uint32_t>(p.repeat));
    pr->set_seed(p.seed);
    for (const auto& [name, value] : p.axes) (*pr->mutable_axes())[name] = value;
    pr->set_scenario(rel(file, results));
    pr->set_dir(rel((dir / "run").string(), results));
    pr->set_log(rel((dir / "softloop-run.log").string(), results));
    pr->set_training(p.training_key);
    pr->set_status("pending");
  }
  refresh_statuses(rec, results);
  for (auto& p : *rec.mutable_points()) {
    if (p.status() == "done") p.set_status("skipped");  // done by an earlier invocation
    if (p.status() == "failed") {
      // A failed (or killed) point is tried again from scratch.
      fs::remove_all(fs::path(results) / p.dir());
      p.set_status("pending");
      p.clear_error();
    }
  }
  refresh_statuses(rec, results);
  app::write_file_atomically((fs::path(results) / "experiment.json").string(), record_json(rec));
  return rec;
}

RunOutcome run_experiment(const Design& d, const RunConfig& c) {
  const auto t0 = Clock::now();
  const std::string results = abs(c.results_dir);
  RunOutcome out;
  ExperimentRecord& rec = out.record;
  rec = prepare(d, c);

  std::map<std::string, int> training_at;
  for (int i = 0; i < rec.trainings_size(); ++i) training_at[rec.trainings(i).key()] = i;

  // What this invocation runs: the trainings its pending points need, then the points.
  enum class Kind { training, evaluation, point };
  struct Task {
    Kind kind;
    int at;  // index into trainings (training, evaluation) or points
    bool training_like() const { return kind != Kind::point; }
  };
  std::deque<Task> todo;
  std::set<std::string> needed;
  for (int i = 0; i < rec.points_size(); ++i) {
    const PointRecord& p = rec.points(i);
    if (static_cast<int>(p.index() % static_cast<std::uint32_t>(c.shards)) != c.shard) continue;
    if (p.status() != "pending") continue;
    todo.push_back({Kind::point, i});
    if (!p.training().empty()) needed.insert(p.training());
  }
  const std::size_t planned_points = todo.size();
  for (const auto& key : needed) {
    const TrainingRecord& t = rec.trainings(training_at[key]);
    if (t.status() == "pending") {
      todo.push_front({Kind::training, training_at[key]});
    } else if (t.eval_status() == "pending") {
      todo.push_front({Kind::evaluation, training_at[key]});
    }
  }

  orchestrate::ProcessGroup group;
  struct Running {
    Task task;
    int slot;
    std::string name;
    Clock::time_point start;
  };
  std::vector<Running> running;
  std::vector<bool> slot_busy(static_cast<std::size_t>(std::max(1, c.jobs)), false);
  std::size_t points_finished = 0, failed = 0;
  double point_wall_sum = 0, training_wall_sum = 0;
  int trainings_finished = 0;
  auto last_progress = Clock::now() - std::chrono::hours(1);

  const auto save = [&] {
    app::write_file_atomically((fs::path(results) / "experiment.json").string(), record_json(rec));
  };
  const auto progress = [&](bool force) {
    if (!c.progress) return;
    if (!force && std::chrono::duration<double>(Clock::now() - last_progress).count() < c.progress_period_s) return;
    last_progress = Clock::now();
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    std::size_t trainings_left = 0;
    for (const auto& t : todo) trainings_left += t.kind == Kind::training;
    for (const auto& r : running) trainings_left += r.task.kind == Kind::training;
    const std::size_t points_left = planned_points - points_finished;
    const double per_point = points_finished ? point_wall_sum / points_finished : 0;
    const double per_training = trainings_finished ? training_wall_sum / trainings_finished : 0;
    std::string eta = "?";
    if (points_left == 0 && trainings_left == 0) {
      eta = "0s";
    } else if (points_finished > 0 && (trainings_left == 0 || trainings_finished > 0)) {
      eta = "~" + duration_text((points_left * per_point + trainings_left * per_training) / std::max(1, c.jobs));
    }
    unsigned skipped = 0;
    for (const auto& p : rec.points()) skipped += p.status() == "skipped";
    char line[320];
    std::snprintf(line, sizeof line,
                  "[experiment] points %zu/%zu done, %zu failed, %zu running (%u done earlier); trainings %d/%zu; "
                  "elapsed %s, remaining %s",
                  points_finished, planned_points, failed, running.size(), skipped, trainings_finished,
                  static_cast<std::size_t>(trainings_finished) + trainings_left, duration_text(elapsed).c_str(),
                  eta.c_str());
    *c.progress << line << std::endl;
  };

  bool interrupted = false;
  while (!todo.empty() || !running.empty()) {
    if (app::stop_requested()) {
      interrupted = true;
      break;
    }
    // Start what is ready in the free slots: a point waits for its training.
    for (std::size_t slot = 0; slot < slot_busy.size(); ++slot) {
      if (slot_busy[slot]) continue;
      auto it = todo.begin();
      for (; it != todo.end(); ++it) {
        if (it->training_like()) break;
        const PointRecord& p = rec.points(it->at);
        if (p.training().empty()) break;
        const std::string& st = rec.trainings(training_at[p.training()]).status();
        if (st == "cached" || st == "trained" || st == "failed") break;
      }
      if (it == todo.end()) break;
      const Task task = *it;
      todo.erase(it);
      std::string name, scenario_file, log;
      std::vector<std::string> argv;
      if (task.kind == Kind::evaluation) {
        TrainingRecord& t = *rec.mutable_trainings(task.at);
        name = "evaluation " + t.key();
        argv = {"/bin/sh", (fs::path(results) / t.eval_dir() / "eval.sh").string()};
        log = (fs::path(results) / t.eval_dir() / "eval.log").string();
      } else if (task.kind == Kind::training) {
        TrainingRecord& t = *rec.mutable_trainings(task.at);
        name = "training " + t.key();
        const fs::path dir = fs::path(results) / t.dir();
        scenario_file = (dir.parent_path() / "scenario.pbtxt").string();
        log = (dir.parent_path() / "softloop-run.log").string();
      } else {
        PointRecord& p = *rec.mutable_points(task.at);
        if (!p.training().empty() && rec.trainings(training_at[p.training()]).status() == "failed") {
          const TrainingRecord& t = rec.trainings(training_at[p.training()]);
          p.set_status("failed");
          p.set_error("its training " + t.key() + " failed: " + t.error());
          ++points_finished;
          ++failed;
          --slot;  // the slot is still free
          continue;
        }
        name = "point " + p.id();
        scenario_file = (fs::path(results) / p.scenario()).string();
        log = (fs::path(results) / p.log()).string();
      }
      // Each softloop-run chooses a free DDS domain and reserves it while it runs (orchestrate/domain.hpp), so
      // concurrent points never share one.
      if (task.kind != Kind::evaluation) argv = run_argv(c, scenario_file);
      try {
        group.start({name, argv, log});
        slot_busy[slot] = true;
        running.push_back({task, static_cast<int>(slot), name, Clock::now()});
      } catch (const std::exception& e) {
        // softloop-run cannot be started: every task would fail the same way.
        throw std::runtime_error(std::string("softloop-experiment: ") + e.what());
      }
    }
    for (const orchestrate::ProcessStatus& st : group.poll()) {
      const auto r = std::find_if(running.begin(), running.end(), [&](const Running& x) { return x.name == st.name; });
      if (r == running.end()) continue;
      const double wall = std::chrono::duration<double>(Clock::now() - r->start).count();
      if (r->task.kind == Kind::evaluation) {
        TrainingRecord& t = *rec.mutable_trainings(r->task.at);
        const fs::path eval_dir = fs::path(results) / t.eval_dir();
        if (st.succeeded() && fs::exists(eval_dir / "done")) {
          t.set_eval_status("done");
        } else {
          t.set_eval_status("failed");
          t.set_error("evaluation " + st.describe() + "; log " + (eval_dir / "eval.log").string() + "\n" +
                      orchestrate::tail_of_file((eval_dir / "eval.log").string(), 6));
          if (c.progress) *c.progress << "[experiment] evaluation of training " << t.key() << " failed; log "
                                      << (eval_dir / "eval.log").string() << std::endl;
        }
      } else if (r->task.kind == Kind::training) {
        TrainingRecord& t = *rec.mutable_trainings(r->task.at);
        const std::string dir = (fs::path(results) / t.dir()).string();
        t.set_wall_seconds(wall);
        if (st.succeeded() && run_ok(dir)) {
          t.set_status("trained");
          rec.set_trainings_run(rec.trainings_run() + 1);
          if (t.eval_status() == "pending") todo.push_front({Kind::evaluation, r->task.at});
        } else {
          t.set_status("failed");
          t.set_error(failure(dir, (fs::path(dir).parent_path() / "softloop-run.log").string(), st));
        }
        ++trainings_finished;
        training_wall_sum += wall;
      } else {
        PointRecord& p = *rec.mutable_points(r->task.at);
        const std::string dir = (fs::path(results) / p.dir()).string();
        p.set_wall_seconds(wall);
        if (st.succeeded() && run_ok(dir)) {
          p.set_status("done");
          p.clear_error();
        } else {
          p.set_status("failed");
          p.set_error(failure(dir, (fs::path(results) / p.log()).string(), st));
          ++failed;
          if (c.progress) *c.progress << "[experiment] point " << p.id() << " failed: " << p.error().substr(0, p.error().find('\n'))
                                      << " (log " << (fs::path(results) / p.log()).string() << ")" << std::endl;
        }
        ++points_finished;
        point_wall_sum += wall;
      }
      slot_busy[static_cast<std::size_t>(r->slot)] = false;
      running.erase(r);
      refresh_statuses(rec, results);
      save();
      progress(true);
    }
    progress(false);
    std::this_thread::sleep_for(std::chrono::duration<double>(c.poll_period_s));
  }
  if (interrupted) {
    group.stop_all(std::chrono::milliseconds(static_cast<long>(c.stop_grace_s * 1000)));
    for (const auto& r : running) {
      if (r.task.kind == Kind::training) {
        rec.mutable_trainings(r.task.at)->set_status("pending");
      } else if (r.task.kind == Kind::evaluation) {
        rec.mutable_trainings(r.task.at)->set_eval_status("pending");
      } else {
        rec.mutable_points(r.task.at)->set_status("interrupted");
      }
    }
    if (c.progress) *c.progress << "[experiment] interrupted; run the same command again to resume" << std::endl;
  }
  refresh_statuses(rec, results);
  rec.set_wall_seconds(std::chrono::duration<double>(Clock::now() - t0).count());
  bool evaluated = true;
  for (const auto& t : rec.trainings()) evaluated = evaluated && (t.eval_dir().empty() || t.eval_status() == "done");
  rec.set_ok(!interrupted && evaluated && rec.points_failed() == 0 && rec.points_done() == rec.points_total());
  write_results(rec, results, c.report);
  out.interrupted = interrupted;
  return out;
}

std::pair<std::string, std::string> plan_experiment(const Design& d, const RunConfig& c) {
  const std::string results = abs(c.results_dir);
  ExperimentRecord rec = prepare(d, c);
  std::string train, points;
  std::set<std::string> needed;
  for (const auto& p : rec.points()) {
    if (static_cast<int>(p.index() % static_cast<std::uint32_t>(c.shards)) != c.shard) continue;
    if (p.status() != "pending") continue;
    const std::string log = (fs::path(results) / p.log()).string();
    points += command_line(run_argv(c, (fs::path(results) / p.scenario()).string())) + " > " + command_line({log}) +
              " 2>&1\n";
    if (!p.training().empty()) needed.insert(p.training());
  }
  for (const auto& t : rec.trainings()) {
    if (!needed.count(t.key()) || t.status() != "pending") continue;
    const fs::path dir = (fs::path(results) / t.dir()).parent_path();
    train += command_line(run_argv(c, (dir / "scenario.pbtxt").string())) + " > " +
             command_line({(dir / "softloop-run.log").string()}) + " 2>&1";
    if (!t.eval_dir().empty()) {
      const fs::path e = fs::path(results) / t.eval_dir();
      train += " && /bin/sh " + command_line({(e / "eval.sh").string()}) + " > " + command_line({(e / "eval.log").string()}) +
               " 2>&1";
    }
    train += "\n";
  }
  const std::string jobs = (fs::path(results) / "jobs").string();
  fs::create_directories(jobs);
  const std::string tf = (fs::path(jobs) / "train.jobs").string(), pf = (fs::path(jobs) / "points.jobs").string();
  app::write_file_atomically(tf, train);
  app::write_file_atomically(pf, points);
  return {tf, pf};
}

}  // namespace softloop::experiment
