#pragma once
// Running an experiment's points: every point an independent `softloop-run` on its own DDS domain, at most
// `jobs` at a time; each distinct training once (cached by its key in the cache folder: found done, it is not
// run again); points already done (the same scenario file, summary.json ok) skipped, so an interrupted
// experiment resumes where it stopped; a failed point is recorded with its error and log and does not stop the
// others. Or, for scale-out, only the files and two job lists (plan_experiment) for GNU parallel or Slurm.
//
// Folder layout under the results folder:
//   points/<id>/scenario.pbtxt     the point's resolved scenario (models_dir naming its training's models)
//   points/<id>/run/               its softloop-run folder (summary.json, phase folders, logs)
//   points/<id>/softloop-run.log   softloop-run's own output
//   models/<hash>.pbtxt            robot models changed by model.* axes
//   <cache>/<key>/scenario.pbtxt, run/, softloop-run.log   one training (default cache: training/)
//   <cache>/<key>/eval-<hash>/eval.sh, eval.log, *.json    its offline evaluation (Experiment.evaluation)
//   jobs/train.jobs, jobs/points.jobs   (plan) one shell command per line

#include <iosfwd>
#include <string>

#include <proto/experiment.pb.h>

#include "experiment/design.hpp"
#include "experiment/results.hpp"

namespace softloop::experiment {

struct RunConfig {
  std::string results_dir;             // absolute or relative to the current folder
  std::string cache_dir;               // trainings; "" = RESULTS/training
  std::string run_program;             // softloop-run
  std::string learn_program;           // softloop-learn (Experiment.evaluation)
  int jobs = 1;                        // points run at once
  bool point_plots = false;            // softloop-run's own plots in every point's folder (deploy/plot.py)
  int shard = 0, shards = 1;           // run only the points with index % shards == shard
  std::string command;                 // the command that reproduces the experiment (report.md)
  std::ostream* progress = nullptr;    // progress lines
  double progress_period_s = 1.0;      // [s]
  double poll_period_s = 0.05;         // [s]
  double stop_grace_s = 20.0;          // [s] SIGTERM -> SIGKILL for softloop-run children on Ctrl-C
  ReportOptions report;
};

// Writes the point and training files and the initial record (statuses from the folders: done, cached,
// pending). Used by run and plan.
ExperimentRecord prepare(const Design& d, const RunConfig& c);

struct RunOutcome {
  ExperimentRecord record;
  bool interrupted = false;
};

// Runs what is not done yet, then writes results.csv, the plots, report.md and experiment.json.
RunOutcome run_experiment(const Design& d, const RunConfig& c);

// Writes the files, experiment.json and jobs/train.jobs, jobs/points.jobs (only what is not done); returns the
// paths of the two job lists.
std::pair<std::string, std::string> plan_experiment(const Design& d, const RunConfig& c);

}  // namespace softloop::experiment
