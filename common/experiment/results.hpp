#pragma once
// What an experiment leaves in its results folder, from the points' softloop-run summaries:
//   results.csv      one row per point x repeat x phase: point, repeat, seed, every axis value, phase, kind, ok,
//                    every number of the phase's PhaseSummary and every process counter (PROCESS.COUNTER)
//   experiment.json  the ExperimentRecord (idl/experiment.proto), Protobuf's JSON mapping
//   plots/*.png      deploy/experiment_plot.py: a line plot per axis (spread over repeats), heat maps for two axes
//   crossings.csv    Experiment.crossings: per crossing x combination of the other axes x axis value, the means
//                    and the crossing (experiment/crossing.hpp)
//   report.md        the command that reproduces it, the axes, the table of means over repeats, the crossings,
//                    the plots
// Paths inside the record are relative to the results folder (points/...), so a folder copied from another
// machine reads the same.

#include <string>
#include <vector>

#include <proto/experiment.pb.h>
#include <proto/run_summary.pb.h>

namespace softloop::experiment {

// A softloop-run summary.json: the run and its phases in run order. Throws std::runtime_error naming the file.
struct RunResult {
  run_summary::RunSummary run;
  std::vector<std::pair<std::string, run_summary::PhaseSummary>> phases;
};
RunResult read_summary(const std::string& path);

// The numeric fields of a PhaseSummary (idl/run_summary.proto), in field order: results.csv's metric columns.
std::vector<std::string> phase_metric_names();

// A number for report.md: 4 significant digits (%.4g).
std::string short_number(double v);

// True when `dir`/summary.json exists and says ok.
bool run_ok(const std::string& dir);

// The results table: header and rows (cells as text).
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};
Table results_table(const ExperimentRecord& record, const std::string& results_dir);
std::string to_csv(const Table& t);

// Re-reads every point's and training's state from its folder (done / failed / pending).
void refresh_statuses(ExperimentRecord& record, const std::string& results_dir);

// report.md: the command, the axes, the failures, the per-point table of each metric (mean +- sd over repeats,
// per phase), the crossings (record.crossing_results), the plots, and the offline evaluation's tip plots.
std::string report_markdown(const ExperimentRecord& record, const Table& table);

struct ReportOptions {
  std::string plot_script;  // deploy/experiment_plot.py; "" = no plots
  std::string python = "/usr/bin/python3";
};

// Writes results.csv, crossings.csv (with Experiment.crossings), the plots, report.md and experiment.json into
// `results_dir` (the record's crossing results, plots and counts are filled in; a crossing the results cannot
// give keeps its error in its CrossingResult).
void write_results(ExperimentRecord& record, const std::string& results_dir, const ReportOptions& options);

// experiment.json of a results folder. Throws std::runtime_error naming the file.
ExperimentRecord read_record(const std::string& results_dir);
std::string record_json(const ExperimentRecord& record);

// One record from the records of several folders of the same experiment (same axes and repeats; else
// std::runtime_error naming the folder): per point the folder where it is done (or failed), paths made
// relative to `out_dir`.
ExperimentRecord merge_records(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace softloop::experiment
