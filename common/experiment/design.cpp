#include "experiment/design.hpp"

#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include "app/number.hpp"
#include "app/printable.hpp"
#include "experiment/crossing.hpp"
#include "learn/sha256.hpp"
#include "orchestrate/scenario.hpp"
#include "rod/config.hpp"

namespace softloop::experiment {

namespace fs = std::filesystem;
namespace pb = google::protobuf;
using scenario::Scenario;

namespace {

std::string read_text(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw AxisError(what + ": cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string print(const pb::Message& m) {
  std::string out;
  pb::TextFormat::Printer printer;
  printer.PrintToString(m, &out);
  return out;
}

class Errors : public pb::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    if (text.empty())
      text = "line " + std::to_string(line + 1) + ", column " + std::to_string(column + 1) + ": " + app::printable(message, 200);
  }
  std::string text;
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) out.push_back(part);
  if (!s.empty() && s.back() == sep) out.push_back("");
  return out;
}

bool is_model_path(const std::string& path) { return path.rfind("model.", 0) == 0; }

// String fields holding file names: a relative value is a path from base_dir.
bool is_file_field(const FieldRef& f) {
  static const std::set<std::string> names{"robot_model", "model_file", "workspace_file", "models_dir"};
  return f.field->cpp_type() == pb::FieldDescriptor::CPPTYPE_STRING && names.count(f.field->name());
}

// The scenario with every option resolved (builtin <- defaults <- phase): where a factor finds its base value.
Scenario effective_view(const Scenario& s) {
  Scenario e = s;
  pb::Message* d = e.mutable_defaults();
  scenario::Processes defaults = orchestrate::builtin_defaults();
  defaults.MergeFrom(s.defaults());
  d->CopyFrom(defaults);
  for (int i = 0; i < e.phases_size(); ++i) {
    *e.mutable_phases(i)->mutable_processes() = orchestrate::effective_processes(s, s.phases(i));
  }
  *e.mutable_time() = orchestrate::effective_time(s);
  return e;
}

// Applies one assignment to the scenario (or, for model.*, to the robot model).
void apply(const Assignment& a, Scenario& s, config::RodModel& model, const std::string& base_dir) {
  const bool on_model = is_model_path(a.path);
  pb::Message& root = on_model ? static_cast<pb::Message&>(model) : static_cast<pb::Message&>(s);
  const std::string path = on_model ? a.path.substr(6) : a.path;
  Scenario view;
  std::vector<FieldRef> base;
  if (a.factor && !on_model) {
    view = effective_view(s);
    base = resolve_fields(view, path);
  }
  const std::vector<FieldRef> targets = resolve_fields(root, path);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const FieldRef& f = targets[i];
    if (!a.factor) {
      std::string v = a.value;
      if (is_file_field(f) && !v.empty() && !fs::path(v).is_absolute()) {
        v = fs::absolute(fs::path(base_dir) / v).lexically_normal().string();
      }
      set_field(f, v, a.path);
      continue;
    }
    if (!is_numeric(f)) {
      throw AxisError("path " + a.path + " *= " + a.value + ": " + f.where + " is a " + type_name(f.field) +
                      "; a factor needs a number field");
    }
    double k = 0;
    try {
      std::size_t used = 0;
      k = std::stod(a.value, &used);
      if (used != a.value.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw AxisError("path " + a.path + " *= " + a.value + ": the factor is not a number");
    }
    const double b = on_model ? numeric_value(f, a.path) : numeric_value(base[i], a.path);
    set_numeric(f, b * k, a.path, a.value);
  }
}

struct Resolved {
  Scenario scenario;
  config::RodModel model;
  bool model_changed = false;
};

// Scenario assignments first (they may change robot_model), then the model's, on the model file the scenario
// then names.
Resolved resolve(const Scenario& base, const std::vector<Assignment>& as, const std::string& base_dir,
                 std::map<std::string, config::RodModel>& model_cache) {
  Resolved r{base, {}, false};
  config::RodModel scratch;
  for (const auto& a : as) {
    if (!is_model_path(a.path)) apply(a, r.scenario, scratch, base_dir);
  }
  auto it = model_cache.find(r.scenario.robot_model());
  if (it == model_cache.end()) {
    config::RodModel m;
    Errors errors;
    pb::TextFormat::Parser parser;
    parser.RecordErrorsTo(&errors);
    const std::string text = read_text(r.scenario.robot_model(), "robot_model");
    if (!parser.ParseFromString(text, &m)) throw AxisError(r.scenario.robot_model() + ": " + errors.text);
    it = model_cache.emplace(r.scenario.robot_model(), m).first;
  }
  r.model = it->second;
  for (const auto& a : as) {
    if (is_model_path(a.path)) {
      apply(a, r.scenario, r.model, base_dir);
      r.model_changed = true;
    }
  }
  return r;
}

// The assignments of one axis level.
std::vector<Assignment> level_assignments(const Axis& a, int level) {
  std::vector<Assignment> out;
  if (a.levels_size() > 0) {
    for (const auto& text : a.levels(level).set()) out.push_back(parse_assignment(text));
  } else {
    for (const auto& p : a.paths()) out.push_back({p, a.values(level), a.factor()});
  }
  return out;
}

std::string describe(const std::vector<std::pair<std::string, std::string>>& axes) {
  std::string out;
  for (const auto& [name, value] : axes) out += (out.empty() ? "" : ", ") + name + " = " + value;
  return out;
}

// Validates a resolved point: the scenario as softloop-run would, and a changed robot model as the physics would.
void validate(const Resolved& r, const std::string& origin) {
  try {
    orchestrate::validate_scenario(r.scenario, origin);
  } catch (const orchestrate::ScenarioError& e) {
    throw AxisError(std::string(e.what()));
  }
  if (r.model_changed) {
    try {
      rod::build_model(r.model, origin + ": robot model");
    } catch (const std::exception& e) {
      throw AxisError(e.what());
    }
  }
}

// Everything a training depends on, as text: the robot model's content, the seed, the time settings and the
// TRAIN phase with every option resolved (log levels aside).
std::string training_text(const Scenario& s, const scenario::Phase& train, const std::string& model_text) {
  Scenario t;
  t.set_seed(s.seed());
  t.set_robot_model("sha256:" + learn::sha256_hex(model_text));
  *t.mutable_time() = orchestrate::effective_time(s);
  scenario::Phase* p = t.add_phases();
  p->set_name(train.name());
  p->set_kind(train.kind());
  scenario::Processes procs = orchestrate::effective_processes(s, train);
  procs.clear_controller();
  procs.clear_planner();
  procs.mutable_physics()->mutable_launch()->clear_log_level();
  procs.mutable_sensing()->mutable_launch()->clear_log_level();
  procs.mutable_trainer()->mutable_launch()->clear_log_level();
  *p->mutable_processes() = procs;
  return print(t);
}

const scenario::Phase* train_phase(const Scenario& s, const std::string& origin) {
  const scenario::Phase* train = nullptr;
  for (const auto& ph : s.phases()) {
    if (ph.kind() != scenario::TRAIN) continue;
    if (train) {
      throw AxisError(origin + ": scenario phases \"" + train->name() + "\" and \"" + ph.name() +
                      "\" both TRAIN; an experiment trains once per point (one TRAIN phase)");
    }
    train = &ph;
  }
  return train;
}

Experiment with_quick(const Experiment& e, const std::string& origin) {
  Experiment q = e;
  for (const auto& a : e.quick().axes()) {
    bool replaced = false;
    for (auto& b : *q.mutable_axes()) {
      if (axis_name(b) == axis_name(a)) {
        b = a;
        replaced = true;
      }
    }
    if (!replaced) throw AxisError(origin + ": quick.axes: \"" + axis_name(a) + "\" is not an axis of the experiment");
  }
  for (const auto& s : e.quick().set()) q.add_set(s);
  if (e.quick().has_repeats()) q.set_repeats(e.quick().repeats());
  if (e.quick().has_evaluation()) *q.mutable_evaluation() = e.quick().evaluation();
  return q;
}

}  // namespace

Assignment parse_assignment(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw AxisError("\"" + text + "\": an assignment is PATH=VALUE or PATH*=FACTOR");
  }
  Assignment a;
  a.factor = text[eq - 1] == '*';
  a.path = text.substr(0, a.factor ? eq - 1 : eq);
  a.value = text.substr(eq + 1);
  if (a.path.empty()) throw AxisError("\"" + text + "\": no path before =");
  return a;
}

Axis parse_vary(const std::string& text) {
  const Assignment a = parse_assignment(text);
  Axis axis;
  for (const auto& p : split(a.path, '+')) {
    if (p.empty()) throw AxisError("--vary " + text + ": empty path in " + a.path);
    axis.add_paths(p);
  }
  if (a.value.empty()) throw AxisError("--vary " + text + ": no value after = (write PATH=V1,V2,...)");
  for (const auto& v : split(a.value, ',')) {
    if (v.empty()) throw AxisError("--vary " + text + ": empty value (write PATH=V1,V2,...)");
    axis.add_values(v);
  }
  axis.set_factor(a.factor);
  return axis;
}

std::string axis_name(const Axis& a) {
  if (!a.name().empty()) return a.name();
  return a.paths_size() > 0 ? a.paths(0) : "";
}

std::vector<std::string> axis_labels(const Axis& a) {
  std::vector<std::string> out;
  if (a.levels_size() > 0) {
    for (const auto& l : a.levels()) out.push_back(l.label());
  } else {
    for (const auto& v : a.values()) out.push_back(a.factor() ? "x" + v : v);
  }
  return out;
}

AxisRecord axis_record(const Axis& a) {
  AxisRecord r;
  r.set_name(axis_name(a));
  for (const auto& p : a.paths()) r.add_paths(p);
  for (const auto& v : axis_labels(a)) r.add_values(v);
  r.set_factor(a.factor());
  return r;
}

Experiment parse_experiment(const std::string& text, const std::string& origin, const std::string& base_dir) {
  Experiment e;
  Errors errors;
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &e)) throw AxisError(origin + ": " + errors.text);
  if (e.scenario().empty()) throw AxisError(origin + ": scenario = \"\": a base scenario file is required");
  if (!fs::path(e.scenario()).is_absolute()) {
    e.set_scenario(fs::absolute(fs::path(base_dir) / e.scenario()).lexically_normal().string());
  }
  return e;
}

Experiment load_experiment(const std::string& path) {
  return parse_experiment(read_text(path, path), path, fs::path(path).parent_path().string());
}

std::string short_hash(const std::string& bytes) { return learn::sha256_hex(bytes).substr(0, 16); }

std::string model_file_name(const std::string& model_text) { return "models/" + short_hash(model_text) + ".pbtxt"; }

Design make_design(const Experiment& input, const std::string& origin, const std::string& base_dir, bool quick) {
  Design d;
  d.experiment = quick ? with_quick(input, origin) : input;
  d.origin = origin;
  d.quick = quick;
  const Experiment& e = d.experiment;
  if (e.axes_size() == 0) throw AxisError(origin + ": no axes (give at least one --vary or axes { ... })");
  Scenario base;
  try {
    base = orchestrate::load_scenario(e.scenario());
  } catch (const std::exception& ex) {
    throw AxisError(origin + ": scenario: " + ex.what());
  }
  const scenario::Phase* train = train_phase(base, origin);

  std::map<std::string, config::RodModel> models;
  static const std::regex input_re("[a-z0-9_]+");
  static const std::set<std::string> kinds{"forward1", "forward2", "inverse", "inverse2"};
  for (const auto& m : e.evaluation().models()) {
    if (!kinds.count(m)) throw AxisError(origin + ": evaluation.models = \"" + m + "\": must be forward1, forward2, inverse or inverse2");
  }
  for (const auto& in : e.evaluation().inputs()) {
    if (!std::regex_match(in.name(), input_re)) throw AxisError(origin + ": evaluation.inputs.name = \"" + in.name() + "\": must match [a-z0-9_]+");
  }
  if (e.evaluation().inputs_size() > 0 && !train) {
    throw AxisError(origin + ": evaluation: the scenario has no TRAIN phase, so there are no models to evaluate");
  }
  // The fixed assignments, each checked on its own.
  std::vector<Assignment> fixed;
  for (const auto& text : e.set()) {
    try {
      fixed.push_back(parse_assignment(text));
      validate(resolve(base, fixed, base_dir, models), origin + ": set " + text);
    } catch (const AxisError& ex) {
      const std::string what = ex.what();
      throw AxisError(what.rfind(origin, 0) == 0 ? what : origin + ": set " + text + ": " + what);
    }
  }
  d.base = resolve(base, fixed, base_dir, models).scenario;

  // Every axis level on its own: a path or a value of the wrong type is refused at once; a value the scenario
  // refuses with the other axes at their base values is remembered, so that a point it breaks names it.
  std::set<std::string> names;
  std::map<std::pair<int, int>, std::string> refused_alone;  // (axis, level) -> the refusal
  for (int k = 0; k < e.axes_size(); ++k) {
    const Axis& a = e.axes(k);
    const std::string name = axis_name(a);
    if (name.empty()) throw AxisError(origin + ": an axis has neither a name nor paths");
    if (!names.insert(name).second) throw AxisError(origin + ": axis \"" + name + "\" appears twice");
    if (a.levels_size() == 0 && a.paths_size() == 0) throw AxisError(origin + ": axis " + name + ": no paths");
    if (a.levels_size() == 0 && a.values_size() == 0) throw AxisError(origin + ": axis " + name + ": no values");
    if (a.levels_size() > 0 && (a.paths_size() > 0 || a.values_size() > 0)) {
      throw AxisError(origin + ": axis " + name + ": give either levels or paths and values");
    }
    static const std::regex label_re("[^,\\s\"]+");
    const auto labels = axis_labels(a);
    std::set<std::string> seen;
    for (int i = 0; i < static_cast<int>(labels.size()); ++i) {
      if (!std::regex_match(labels[i], label_re)) {
        throw AxisError(origin + ": axis " + name + " = \"" + labels[i] + "\": a value has no blanks, commas or quotes");
      }
      if (!seen.insert(labels[i]).second) throw AxisError(origin + ": axis " + name + " = " + labels[i] + ": given twice");
      const std::string at = origin + ": axis " + name + " = " + labels[i];
      std::vector<Assignment> as = fixed;
      Resolved r;
      try {
        for (auto& x : level_assignments(a, i)) as.push_back(x);
        r = resolve(base, as, base_dir, models);
      } catch (const AxisError& ex) {
        throw AxisError(at + ": " + ex.what());
      }
      try {
        validate(r, at);
      } catch (const AxisError& ex) {
        refused_alone[{k, i}] = ex.what();
      }
    }
  }

  check_crossings(e, d.base, origin);

  // The grid, first axis slowest, repeats innermost.
  const int repeats = e.has_repeats() ? static_cast<int>(e.repeats()) : 1;
  if (repeats < 1) throw AxisError(origin + ": repeats = 0: must be at least 1");
  std::size_t n = 1;
  for (const Axis& a : e.axes()) n *= axis_labels(a).size();
  for (std::size_t index = 0; index < n; ++index) {
    std::vector<int> level(e.axes_size());
    std::size_t rest = index;
    for (int k = e.axes_size() - 1; k >= 0; --k) {
      const std::size_t size = axis_labels(e.axes(k)).size();
      level[k] = static_cast<int>(rest % size);
      rest /= size;
    }
    std::vector<Assignment> as = fixed;
    std::vector<std::pair<std::string, std::string>> axes;
    for (int k = 0; k < e.axes_size(); ++k) {
      for (auto& x : level_assignments(e.axes(k), level[k])) as.push_back(x);
      axes.emplace_back(axis_name(e.axes(k)), axis_labels(e.axes(k))[level[k]]);
    }
    for (int r = 0; r < repeats; ++r) {
      Point p;
      char id[48];
      std::snprintf(id, sizeof id, "p%04zu-r%d", index, r);
      p.id = id;
      p.index = static_cast<int>(index);
      p.repeat = r;
      p.axes = axes;
      Resolved res = resolve(base, as, base_dir, models);
      res.scenario.set_seed(base.seed() + static_cast<std::uint64_t>(r));
      p.seed = res.scenario.seed();
      try {
        validate(res, origin + ": point " + p.id + " (" + describe(axes) + ")");
      } catch (const AxisError&) {
        // A value the scenario refuses on its own is named alone; otherwise the combination is.
        for (int k = 0; k < e.axes_size(); ++k) {
          const auto it = refused_alone.find({k, level[k]});
          if (it != refused_alone.end()) throw AxisError(it->second);
        }
        throw;
      }
      p.scenario = res.scenario;
      p.model_text = res.model_changed ? print(res.model) : "";
      if (const scenario::Phase* t = train_phase(p.scenario, origin)) {
        // The model as parsed and printed: an arm scaled by x1 is the base arm, and trains once with it.
        const std::string model_text = print(res.model);
        p.training_key = short_hash(training_text(p.scenario, *t, model_text));
        if (!d.trainings.count(p.training_key)) {
          Training tr;
          tr.key = p.training_key;
          tr.phase = t->name();
          tr.model_text = p.model_text;
          tr.scenario = p.scenario;
          tr.scenario.clear_phases();
          *tr.scenario.add_phases() = *t;
          d.trainings.emplace(tr.key, tr);
        }
      }
      d.points.push_back(std::move(p));
    }
  }
  return d;
}

}  // namespace softloop::experiment
