#pragma once
// Running a scenario: phase after phase, start the phase's processes, supervise them, stop them, check that
// nothing is left (processes, /dev/shm), collect results, and write summary.json (+ plots).
//
// A phase ends when physics (the clock master) has simulated the phase's duration and exited 0. The planner,
// sensing and controller are then given a short grace to exit on their own and are stopped with SIGTERM (they
// flush their files on it); the trainer is waited for up to time.finish_timeout_s, since it trains after
// babbling ends. A phase fails when any process exits non-zero or is killed by a signal we did not send, when
// Ctrl-C arrives, or when something is left behind; the run then stops everything and reports which process
// failed, its exit status and the tail of its log.

#include <functional>
#include <iosfwd>
#include <string>

#include <proto/scenario.pb.h>

namespace softloop::orchestrate {

struct RunOptions {
  std::string bin_dir;                       // folder of the softloop-* executables
  std::string results_dir;                   // overrides Scenario.results_dir when not empty
  std::string plot_script;                   // deploy/plot.py; "" = no plots
  std::string python = "/usr/bin/python3";   // Debian's python3 (with python3-matplotlib)
  std::ostream* progress = nullptr;          // progress lines (phase, simulated time, real-time factor)
  bool progress_in_place = false;            // rewrite the status line in place (progress is a terminal)
  double progress_period_s = 1.0;            // [s] wall time between progress lines
  double poll_period_s = 0.02;               // [s] supervision period
  // Whether someone is on a DDS domain (softloop-run: dds::participants_on_domain); empty = not checked.
  std::function<bool(unsigned)> domain_in_use;
  // "PID PHASE NAME" of every process started, one line each, appended as it starts; "" = not written.
  std::string pid_file;
  std::string security_dir;                  // DDS Security folder (deploy/security/make-security.sh); "" = open
};

struct RunResult {
  bool ok = false;
  bool interrupted = false;   // Ctrl-C / SIGTERM
  std::string error;          // first failure, naming the phase and the process
  std::string summary_path;   // results_dir/summary.json (written in every case)
  double wall_s = 0;
};

// The DDS domain a run would use: the scenario's, or the first free one for this process id (orchestrate/domain.hpp).
// run_scenario also reserves the free one for the run.
unsigned run_domain(const scenario::Scenario& s, const RunOptions& options);

RunResult run_scenario(const scenario::Scenario& s, const RunOptions& options);

// One line per process and phase: "PHASE PROCESS COMMAND-LINE" (what run_scenario would start).
std::string print_commands(const scenario::Scenario& s, const RunOptions& options);

}  // namespace softloop::orchestrate
