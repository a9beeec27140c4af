#pragma once
// From an experiment (idl/experiment.proto) to its points: the base scenario with the fixed assignments, the
// Cartesian product of the axes' levels, each point repeated with the seeds seed, seed + 1, ...; every point's
// scenario (and robot model, when an axis changes it) resolved and validated before anything runs; the
// training each point needs, keyed by a hash of everything the training depends on.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <proto/experiment.pb.h>
#include <proto/rod_model.pb.h>
#include <proto/scenario.pb.h>

#include "experiment/field_path.hpp"

namespace softloop::experiment {

// "PATH=VALUE" (set) or "PATH*=FACTOR" (multiply the base value).
struct Assignment {
  std::string path;
  std::string value;
  bool factor = false;
};
Assignment parse_assignment(const std::string& text);

// A command-line axis, Hydra-style: "PATH=V1,V2,...", "PATH*=F1,F2,..." (factors); several paths set to the
// same values: "PATH1+PATH2=V1,V2". Throws AxisError naming the text.
Axis parse_vary(const std::string& text);

// The axis' name (its own, or its first path) and its value labels in grid order.
std::string axis_name(const Axis& a);
std::vector<std::string> axis_labels(const Axis& a);
// The axis as experiment.json records it: name, paths, value labels, factor.
AxisRecord axis_record(const Axis& a);

// Parses an experiment file; the scenario path is made relative to the file's folder. Throws AxisError
// ("FILE: ...").
Experiment load_experiment(const std::string& path);
// The same from the file's text (`origin` names it in errors); the scenario path is made relative to `base_dir`.
Experiment parse_experiment(const std::string& text, const std::string& origin, const std::string& base_dir);

struct Point {
  std::string id;                                        // p0003-r1
  int index = 0;                                         // grid index
  int repeat = 0;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> axes;  // axis name, value label
  scenario::Scenario scenario;                           // resolved; TRAIN phase kept (softloop-run skips it)
  std::string model_text;                                // the robot model when an axis changed it, else ""
  std::string training_key;                              // "" when the scenario has no TRAIN phase
};

struct Training {
  std::string key;
  scenario::Scenario scenario;  // the TRAIN phase alone
  std::string phase;            // its name: models in RUN/PHASE/models
  std::string model_text;       // as Point::model_text
};

struct Design {
  Experiment experiment;      // as run (quick applied)
  std::string origin;         // the experiment file, or "command line"
  bool quick = false;
  scenario::Scenario base;    // the base scenario after the fixed assignments
  std::vector<Point> points;  // grid order, repeats innermost
  std::map<std::string, Training> trainings;
};

// Builds and validates every point. `base_dir` resolves relative file paths in values (the experiment file's
// folder, or the current folder for command-line axes). Throws AxisError naming the origin, the axis and the
// value: a path that names nothing, a value of the wrong type, a value the scenario or the rod model refuses, a
// crossing that names no numeric axis or no phase of the scenario (experiment/crossing.hpp).
Design make_design(const Experiment& e, const std::string& origin, const std::string& base_dir, bool quick);

// The file a modified robot model is written to: models/<sha256 of its text, 16 hex>.pbtxt under the results.
std::string model_file_name(const std::string& model_text);

// The 16-hex-digit SHA-256 prefix of `bytes`.
std::string short_hash(const std::string& bytes);

}  // namespace softloop::experiment
