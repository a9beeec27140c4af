// softloop-experiment: an experiment (a base scenario, axes, repeats) as one command.
//   run FILE.pbtxt | --scenario S --vary PATH=V1,V2 ...   run every point (softloop-run each), then report
//   plan  (the same)                                       the files and job lists for GNU parallel / Slurm
//   report DIR... [--out DIR]                              results.csv, plots, report.md from points run anywhere
// Last line of output: the path of experiment.json. Exit 0 when every point is done, 1 when some failed,
// 2 on bad input, 130 when interrupted.

#include <filesystem>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include "app/shutdown.hpp"
#include "experiment/crossing.hpp"
#include "experiment/design.hpp"
#include "experiment/results.hpp"
#include "experiment/runner.hpp"
#include "orchestrate/commands.hpp"

namespace fs = std::filesystem;
using namespace softloop;

namespace {

struct Options {
  std::string file, scenario, results_dir, cache_dir, bin_dir, name, shard = "0/1";
  std::string plot_script = std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/experiment_plot.py";
  std::vector<std::string> vary, set, metrics, crossings;
  int repeats = 0;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool quick = false, no_plots = false, point_plots = false;
};

void add_design_options(CLI::App* c, Options& o) {
  c->add_option("file", o.file, "experiment file (Protobuf text, softloop.experiment.Experiment)");
  c->add_option("--scenario", o.scenario, "base scenario, for an experiment given on the command line");
  c->add_option("--vary", o.vary, "an axis: PATH=V1,V2,... | PATH*=F1,F2,... (factors) | PATH1+PATH2=V1,V2");
  c->add_option("--set", o.set, "a fixed assignment applied to the base scenario: PATH=VALUE | PATH*=FACTOR");
  c->add_option("--repeats", o.repeats, "seeds per point (seed, seed + 1, ...)")->check(CLI::PositiveNumber);
  c->add_option("--metric", o.metrics, "PhaseSummary field for report.md and the plots (default rms_error_m)");
  c->add_option("--crossing", o.crossings,
                 "AXIS:PHASE:VERSUS_PHASE[:METRIC]: the AXIS value where PHASE's mean METRIC (default rms_error_m) "
                 "reaches VERSUS_PHASE's (report.md, crossings.csv)");
  c->add_option("--name", o.name, "experiment name (command line experiments)");
  c->add_option("--results-dir", o.results_dir, "results folder (default: the file's results_dir, else runs/experiments/NAME)");
  c->add_option("--cache-dir", o.cache_dir, "trainings cache, may be shared by experiments (default RESULTS/training)");
  c->add_flag("--quick", o.quick, "the file's quick variant (small grid, short training)");
  c->add_option("--shard", o.shard, "K/N: only the points with index % N == K (split across machines)");
  c->add_flag("--point-plots", o.point_plots, "softloop-run's plots (path, error, tensions) in every point's folder");
  c->add_option("--bin-dir", o.bin_dir, "folder of softloop-run (default: this program's folder)");
}

// The command as typed, from the folder it was typed in.
std::string this_command(int argc, char** argv) {
  std::vector<std::string> a{"softloop-experiment"};
  for (int i = 1; i < argc; ++i) a.emplace_back(argv[i]);
  return "cd " + orchestrate::command_line({fs::current_path().string()}) + " && " + orchestrate::command_line(a);
}

experiment::Design design(const Options& o, std::string& results_dir) {
  experiment::Experiment e;
  std::string origin = "command line", base_dir = fs::current_path().string();
  if (!o.file.empty()) {
    if (!o.scenario.empty()) throw experiment::AxisError("give an experiment file or --scenario, not both");
    e = experiment::load_experiment(o.file);
    origin = o.file;
    base_dir = fs::absolute(o.file).parent_path().string();
  } else {
    if (o.scenario.empty()) throw experiment::AxisError("give an experiment file, or --scenario and --vary");
    e.set_scenario(fs::absolute(o.scenario).lexically_normal().string());
    e.set_name(o.name.empty() ? fs::path(o.scenario).stem().string() + " sweep" : o.name);
  }
  for (const auto& v : o.vary) *e.add_axes() = experiment::parse_vary(v);
  for (const auto& s : o.set) e.add_set(s);
  if (o.repeats > 0) e.set_repeats(static_cast<unsigned>(o.repeats));
  for (const auto& m : o.metrics) e.add_metrics(m);
  for (const auto& x : o.crossings) *e.add_crossings() = experiment::parse_crossing(x);
  if (!o.name.empty()) e.set_name(o.name);
  results_dir = o.results_dir;
  if (results_dir.empty()) results_dir = e.results_dir();
  if (results_dir.empty()) {
    const std::string stem = o.file.empty() ? fs::path(o.scenario).stem().string() : fs::path(o.file).stem().string();
    results_dir = "runs/experiments/" + stem + (o.quick ? "-quick" : "");
  }
  return experiment::make_design(e, origin, base_dir, o.quick);
}

// A crossing the results could not give (no successful run of a phase, say): on stderr as well as in report.md.
void report_crossing_errors(const experiment::ExperimentRecord& rec) {
  for (const auto& x : rec.crossing_results()) {
    if (x.has_error()) std::cerr << "softloop-experiment: crossing " << x.crossing().axis() << ": " << x.error() << "\n";
  }
}

bool parse_shard(const std::string& text, int* k, int* n) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return false;
  try {
    *k = std::stoi(text.substr(0, slash));
    *n = std::stoi(text.substr(slash + 1));
  } catch (const std::exception&) {
    return false;
  }
  return *n >= 1 && *k >= 0 && *k < *n;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"softloop-experiment: an experiment (base scenario, axes, repeats) as one command, each point an "
               "independent softloop-run, training cached, results in a report"};
  cli.require_subcommand(1);
  Options o;
  CLI::App* run = cli.add_subcommand("run", "run every point not done yet, then write the results and report.md");
  add_design_options(run, o);
  run->add_option("--jobs", o.jobs, "points run at once (default: the number of cores)")->check(CLI::PositiveNumber);
  run->add_flag("--no-plots", o.no_plots, "no PNG plots");
  run->add_option("--plot-script", o.plot_script, "plot script (/usr/bin/python3 SCRIPT RESULTS_DIR)");
  CLI::App* plan = cli.add_subcommand("plan", "write the points and the job lists (jobs/train.jobs, jobs/points.jobs) "
                                              "for GNU parallel or deploy/slurm/experiment-array.sh");
  add_design_options(plan, o);
  CLI::App* report = cli.add_subcommand("report", "merge the results of one or more folders of the same experiment");
  std::vector<std::string> dirs;
  std::string out_dir;
  report->add_option("dirs", dirs, "results folders")->required();
  report->add_option("--out", out_dir, "where the merged results go (default: the first folder)");
  report->add_flag("--no-plots", o.no_plots, "no PNG plots");
  report->add_option("--plot-script", o.plot_script, "plot script");
  CLI11_PARSE(cli, argc, argv);

  experiment::RunConfig c;
  c.command = this_command(argc, argv);
  c.report.plot_script = o.no_plots ? "" : o.plot_script;
  try {
    if (report->parsed()) {
      if (out_dir.empty()) out_dir = dirs.front();
      fs::create_directories(out_dir);
      experiment::ExperimentRecord rec = experiment::merge_records(dirs, out_dir);
      experiment::write_results(rec, out_dir, c.report);
      report_crossing_errors(rec);
      std::cout << "softloop-experiment: " << rec.points_done() << "/" << rec.points_total() << " runs done, "
                << rec.points_failed() << " failed\n";
      std::cout << (fs::path(out_dir) / "experiment.json").string() << std::endl;
      return rec.points_done() == rec.points_total() ? 0 : 1;
    }
    if (!parse_shard(o.shard, &c.shard, &c.shards)) {
      std::cerr << "softloop-experiment: --shard " << o.shard << ": must be K/N with 0 <= K < N\n";
      return 2;
    }
    experiment::Design d = design(o, c.results_dir);
    c.cache_dir = o.cache_dir;
    const std::string bin = o.bin_dir.empty() ? fs::read_symlink("/proc/self/exe").parent_path().string() : o.bin_dir;
    c.run_program = (fs::path(bin) / "softloop-run").string();
    c.learn_program = (fs::path(bin) / "softloop-learn").string();
    c.jobs = o.jobs;
    c.point_plots = o.point_plots;
    if (plan->parsed()) {
      const auto [train, points] = experiment::plan_experiment(d, c);
      const std::string results = fs::absolute(c.results_dir).string();
      std::cout << "softloop-experiment: " << d.points.size() << " runs, " << d.trainings.size() << " trainings\n"
                << "locally:    parallel --jobs 2 < " << train << " && parallel --jobs 2 < " << points
                << " ; softloop-experiment report " << results << "\n"
                << "on Slurm:   deploy/slurm/experiment-array.sh " << results << "\n";
      std::cout << (fs::path(results) / "experiment.json").string() << std::endl;
      return 0;
    }
    app::install_stop_handlers();
    c.progress = &std::cout;
    std::cout << "softloop-experiment: " << d.points.size() << " runs (" << d.trainings.size()
              << " distinct trainings), " << c.jobs << " at a time, results in " << c.results_dir << std::endl;
    const experiment::RunOutcome r = experiment::run_experiment(d, c);
    report_crossing_errors(r.record);
    std::cout << "softloop-experiment: " << r.record.points_done() << "/" << r.record.points_total() << " runs done, "
              << r.record.points_failed() << " failed, " << r.record.trainings_run() << " trainings run, "
              << r.record.wall_seconds() << " s wall; report " << (fs::path(c.results_dir) / "report.md").string() << "\n";
    std::cout << fs::absolute(fs::path(c.results_dir) / "experiment.json").lexically_normal().string() << std::endl;
    if (r.interrupted) return 130;
    return r.record.ok() ? 0 : 1;
  } catch (const experiment::AxisError& e) {
    std::cerr << "softloop-experiment: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "softloop-experiment: " << e.what() << "\n";
    return 2;
  }
}
