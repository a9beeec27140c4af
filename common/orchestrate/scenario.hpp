#pragma once
// Loading, validating and resolving a run scenario (idl/scenario.proto, Protobuf text format).
//
// The options a process runs with in a phase are resolved in three layers, each overriding the previous one
// only where it sets a field: builtin_defaults()  <-  Scenario.defaults  <-  Phase.processes.

#include <stdexcept>
#include <string>

#include <proto/scenario.pb.h>

#include "control/law.hpp"

namespace softloop::orchestrate {

// Bad scenario input; what() reads "FILE: FIELD = VALUE: why".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Every option of every process, set to the paper's values (100 Hz, no latency, no noise, closed loop).
const scenario::Processes& builtin_defaults();
const scenario::Time& builtin_time();

// Parses and validates `path`; relative robot_model, model_file and workspace_file paths are made relative
// to the scenario file's folder. Throws ScenarioError.
scenario::Scenario load_scenario(const std::string& path);

// Parses scenario text (`origin` names it in errors) and validates it; paths are resolved against `base_dir`.
scenario::Scenario parse_scenario(const std::string& text, const std::string& origin, const std::string& base_dir);

// Validates an already-parsed scenario (paths as they are); `origin` names it in errors. Throws ScenarioError.
void validate_scenario(const scenario::Scenario& s, const std::string& origin);

// The resolved options of each process of `phase` (all fields set).
scenario::Processes effective_processes(const scenario::Scenario& s, const scenario::Phase& phase);
scenario::Time effective_time(const scenario::Scenario& s);

// Simulated duration of a phase [s]: TRAIN = babble_duration_s (with time.train_step_s: up to the first step
// after the last babbling instant, plus that step); TRACK = the planner's trajectory + tail_s.
double phase_duration_s(const scenario::Scenario& s, const scenario::Phase& phase);
// The lockstep macro step of a phase [s]: time.train_step_s for a TRAIN phase when it is set, else macro_step_s.
double phase_step_s(const scenario::Scenario& s, const scenario::Phase& phase);

// Names of the processes a phase starts, in start order.
std::vector<std::string> phase_process_names(const scenario::Phase& phase);

// The control law options of a resolved controller (all fields set); std::invalid_argument for an unknown law.
control::LawOptions law_options(const scenario::Controller& controller);

const char* to_string(scenario::TimeMode m);
const char* to_string(scenario::ControlMode m);
const char* to_string(scenario::LossPolicy p);
const char* to_string(scenario::PhaseKind k);

}  // namespace softloop::orchestrate
