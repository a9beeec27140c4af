#pragma once
// The command lines a phase's processes run with: one function, used by softloop-run to start them, by
// `softloop-run --print-commands`, and (through that) by the test that holds deploy/compose.yaml to the same
// options.

#include <cstdint>
#include <string>
#include <vector>

#include <proto/scenario.pb.h>

namespace softloop::orchestrate {

struct PhaseContext {
  std::string bin_dir;       // folder of the softloop-* executables
  std::string phase_dir;     // results/<phase>/: logs, CSVs, reports
  unsigned domain = 0;       // DDS domain id
  std::string models_dir;    // TRACK: the last TRAIN phase's models (dataset.pb, forward1/2.pb, inverse/2.pb)
  std::string dataset_file;  // TRACK: babbling dataset for the planner's workspace
  std::string security_dir;  // DDS Security folder of deploy/security/make-security.sh (each process takes
                             // security_dir/<process>); empty: unsecured
  bool own_domain = false;   // softloop-run chose and reserved the domain, with no participant on it: its
                             // processes need not watch it for a duplicate first (--discovery-wait 0)
};

struct ProcessSpec {
  std::string name;               // physics | sensing | trainer | planner | controller
  std::vector<std::string> argv;  // argv[0] is the program
  std::string log_path;           // stdout and stderr go here
};

// Files a phase leaves in its folder, by the process that writes them.
struct PhaseFiles {
  static std::string tracking_csv(const std::string& phase_dir);  // planner: t, x_d, ground-truth x, tensions
  static std::string robot_state_csv(const std::string& phase_dir);  // physics: every published state
  static std::string commands_csv(const std::string& phase_dir);  // controller: t, reason, tau
  static std::string models_dir(const std::string& phase_dir);    // trainer: dataset.pb, forward1/2.pb, inverse/2.pb
  static std::string dataset(const std::string& phase_dir);
  static std::string model(const std::string& models_dir, const std::string& kind);  // models_dir/kind.pb
  static std::string report(const std::string& phase_dir, const std::string& process);  // ProcessReport JSON
  static std::string log(const std::string& phase_dir, const std::string& process);
  static std::string progress(const std::string& phase_dir);  // "sim_time_s" written by planner / trainer
  static std::string recording(const std::string& phase_dir);  // recorder: every sample of the phase (SQLite)
  static std::string recorder_ready(const std::string& phase_dir);  // recorder: exists while it records
};

// Per-process seeds, derived from the scenario's: the same in every phase, so TRACK phases share their paths.
std::uint64_t process_seed(std::uint64_t scenario_seed, const std::string& process);

// softloop-ping on the phase's domain (the transport floor, run before a real-time phase; report "ping").
ProcessSpec floor_command(const PhaseContext& ctx);

// The phase's processes: physics first, then the others, last the recorder when the scenario records
// (Scenario.record, default true; softloop-run starts it first and the others once its --ready-file exists, so that
// their discovery finds it and it is subscribed by their first steps).
std::vector<ProcessSpec> phase_commands(const scenario::Scenario& s, const scenario::Phase& phase,
                                        const PhaseContext& ctx);

// Scenario.record with its default (true).
bool records(const scenario::Scenario& s);

// argv as one shell-quoted line.
std::string command_line(const std::vector<std::string>& argv);

}  // namespace softloop::orchestrate
