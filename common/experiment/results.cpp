#include "experiment/results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include "app/atomic_file.hpp"
#include "app/number.hpp"
#include "experiment/crossing.hpp"
#include "orchestrate/commands.hpp"

namespace softloop::experiment {

namespace fs = std::filesystem;
namespace pb = google::protobuf;
using pb::util::JsonParseOptions;
using pb::util::JsonPrintOptions;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string under(const std::string& results_dir, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(results_dir) / path).string();
}

// The numbers of a PhaseSummary, in field order: every singular numeric field.
std::vector<const pb::FieldDescriptor*> metric_fields() {
  std::vector<const pb::FieldDescriptor*> out;
  const pb::Descriptor* d = run_summary::PhaseSummary::descriptor();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->is_repeated()) continue;
    switch (f->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_DOUBLE: case pb::FieldDescriptor::CPPTYPE_INT32:
        out.push_back(f);
        break;
      default:
        break;
    }
  }
  return out;
}

std::string metric_cell(const run_summary::PhaseSummary& p, const pb::FieldDescriptor* f) {
  const pb::Reflection* r = p.GetReflection();
  if (f->has_presence() && !r->HasField(p, f)) return "";
  if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_DOUBLE) return app::number(r->GetDouble(p, f));
  return std::to_string(r->GetInt32(p, f));
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

struct Stats {
  double mean = 0, sd = 0;
  int n = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= s.n;
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = s.n > 1 ? std::sqrt(s.sd / (s.n - 1)) : 0;
  return s;
}

}  // namespace

std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::vector<std::string> phase_metric_names() {
  std::vector<std::string> out;
  for (const auto* f : metric_fields()) out.push_back(f->name());
  return out;
}

RunResult read_summary(const std::string& path) {
  const std::string text = read_text(path);
  RunResult r;
  JsonParseOptions lenient;
  lenient.ignore_unknown_fields = true;
  if (!pb::util::JsonStringToMessage(text, &r.run, lenient).ok()) throw std::runtime_error(path + ": not a softloop-run summary");
  pb::Struct all;
  if (!pb::util::JsonStringToMessage(text, &all).ok()) throw std::runtime_error(path + ": not JSON");
  for (const auto& name : r.run.phases()) {
    const auto it = all.fields().find(name);
    if (it == all.fields().end()) throw std::runtime_error(path + ": no object for phase " + name);
    std::string json;
    (void)pb::util::MessageToJsonString(it->second, &json);
    run_summary::PhaseSummary p;
    if (!pb::util::JsonStringToMessage(json, &p, lenient).ok()) throw std::runtime_error(path + ": phase " + name + " is not a PhaseSummary");
    r.phases.emplace_back(name, p);
  }
  return r;
}

bool run_ok(const std::string& dir) {
  const std::string path = (fs::path(dir) / "summary.json").string();
  if (!fs::exists(path)) return false;
  try {
    return read_summary(path).run.ok();
  } catch (const std::exception&) {
    return false;
  }
}

void refresh_statuses(ExperimentRecord& rec, const std::string& results_dir) {
  for (auto& t : *rec.mutable_trainings()) {
    if (!t.eval_dir().empty()) {
      if (fs::exists(fs::path(under(results_dir, t.eval_dir())) / "done")) {
        t.set_eval_status("done");
      } else if (t.eval_status() == "done") {
        t.set_eval_status("pending");
      }
    }
    if (run_ok(under(results_dir, t.dir()))) {
      if (t.status() != "trained") t.set_status("cached");
    } else if (t.status() == "cached" || t.status() == "trained") {
      t.set_status("pending");
    }
  }
  rec.set_points_done(0);
  rec.set_points_failed(0);
  for (auto& p : *rec.mutable_points()) {
    const std::string dir = under(results_dir, p.dir());
    const std::string summary = (fs::path(dir) / "summary.json").string();
    if (run_ok(dir)) {
      if (p.status() != "done" && p.status() != "skipped") p.set_status("done");
      p.clear_error();
    } else if (fs::exists(summary) && p.status() != "failed" && p.status() != "interrupted") {
      p.set_status("failed");
      try {
        p.set_error(read_summary(summary).run.error());
      } catch (const std::exception& e) {
        p.set_error(e.what());
      }
    } else if (!fs::exists(summary) && (p.status() == "done" || p.status() == "skipped")) {
      p.set_status("pending");
    }
    if (p.status() == "done" || p.status() == "skipped") rec.set_points_done(rec.points_done() + 1);
    if (p.status() == "failed") rec.set_points_failed(rec.points_failed() + 1);
  }
  rec.set_points_total(static_cast<std::uint32_t>(rec.points_size()));
}

Table results_table(const ExperimentRecord& rec, const std::string& results_dir) {
  Table t;
  t.header = {"point", "repeat", "seed"};
  for (const auto& a : rec.axes()) t.header.push_back(a.name());
  for (const char* h : {"phase", "kind", "ok"}) t.header.push_back(h);
  const auto metrics = metric_fields();
  for (const auto* f : metrics) t.header.push_back(f->name());

  struct Row {
    const PointRecord* point;
    std::string phase;
    run_summary::PhaseSummary summary;
    const std::map<std::string, std::string>* numbers;  // evaluation rows: softloop-learn's numbers
  };
  std::vector<Row> rows;
  std::map<std::string, RunResult> trainings;
  for (const auto& tr : rec.trainings()) {
    const std::string path = (fs::path(under(results_dir, tr.dir())) / "summary.json").string();
    if (fs::exists(path)) {
      try {
        trainings.emplace(tr.key(), read_summary(path));
      } catch (const std::exception&) {
      }
    }
  }
  // Experiment.evaluation: per training, one row per input x model (and the first-order physics), the numbers of
  // softloop-learn's JSON line.
  struct EvalRow {
    std::string phase;
    std::map<std::string, std::string> numbers;
    bool ok = false;
  };
  std::map<std::string, std::vector<EvalRow>> evals;
  std::vector<std::string> eval_columns;
  for (const auto& tr : rec.trainings()) {
    if (tr.eval_dir().empty() || tr.eval_status() != "done") continue;
    const fs::path d = under(results_dir, tr.eval_dir());
    std::vector<std::pair<std::string, std::string>> files;  // phase, json file
    for (const auto& in : rec.evaluation().inputs()) {
      for (const auto& m : rec.evaluation().models()) files.emplace_back("eval_" + in.name() + "_" + m, in.name() + "-" + m + ".json");
      if (in.first_order_physics()) files.emplace_back("eval_" + in.name() + "_physics1", in.name() + "-physics1.json");
    }
    for (const auto& [phase, file] : files) {
      EvalRow row{phase, {}, false};
      pb::Struct json;
      std::string text;
      try {
        text = read_text((d / file).string());
      } catch (const std::exception&) {
      }
      if (!text.empty() && pb::util::JsonStringToMessage(text, &json).ok()) {
        row.ok = true;
        for (const auto& [k, v] : json.fields()) {
          if (v.kind_case() != pb::Value::kNumberValue) continue;
          row.numbers[k] = app::number(v.number_value());
          if (std::find(eval_columns.begin(), eval_columns.end(), k) == eval_columns.end()) eval_columns.push_back(k);
        }
      }
      evals[tr.key()].push_back(row);
    }
  }
  std::sort(eval_columns.begin(), eval_columns.end());
  for (const auto& c : eval_columns) {
    if (std::find(t.header.begin(), t.header.end(), c) == t.header.end()) t.header.push_back(c);
  }
  std::set<std::string> counters;
  for (const auto& p : rec.points()) {
    std::vector<std::pair<std::string, run_summary::PhaseSummary>> phases;
    if (!p.training().empty() && trainings.count(p.training())) {
      for (const auto& ph : trainings.at(p.training()).phases) phases.push_back(ph);
    }
    const std::string path = (fs::path(under(results_dir, p.dir())) / "summary.json").string();
    bool any = false;
    if (fs::exists(path)) {
      try {
        for (const auto& ph : read_summary(path).phases) {
          phases.push_back(ph);
          any = true;
        }
      } catch (const std::exception&) {
      }
    }
    if (!any) {
      run_summary::PhaseSummary none;
      none.set_ok(false);
      phases.emplace_back("", none);
    }
    for (auto& [name, s] : phases) {
      for (const auto& [proc, ps] : s.processes()) {
        for (const auto& [c, v] : ps.report().counters()) counters.insert(proc + "." + c);
      }
      rows.push_back({&p, name, s, nullptr});
    }
    if (evals.count(p.training())) {
      for (const auto& e : evals.at(p.training())) {
        run_summary::PhaseSummary s;
        s.set_kind("eval");
        s.set_ok(e.ok);
        rows.push_back({&p, e.phase, s, &e.numbers});
      }
    }
  }
  for (const auto& c : counters) t.header.push_back(c);
  for (const Row& r : rows) {
    std::vector<std::string> cells{r.point->id(), std::to_string(r.point->repeat()), std::to_string(r.point->seed())};
    for (const auto& a : rec.axes()) {
      const auto it = r.point->axes().find(a.name());
      cells.push_back(it == r.point->axes().end() ? "" : it->second);
    }
    cells.push_back(r.phase);
    cells.push_back(r.summary.kind());
    cells.push_back(r.summary.ok() ? "1" : "0");
    for (const auto* f : metrics) cells.push_back(metric_cell(r.summary, f));
    for (const auto& c : eval_columns) {
      if (std::find(metrics.begin(), metrics.end(), run_summary::PhaseSummary::descriptor()->FindFieldByName(c)) != metrics.end()) continue;
      const auto it = r.numbers ? r.numbers->find(c) : std::map<std::string, std::string>::const_iterator();
      cells.push_back(r.numbers && it != r.numbers->end() ? it->second : "");
    }
    for (const auto& c : counters) {
      const auto dot = c.find('.');
      const auto proc = r.summary.processes().find(c.substr(0, dot));
      std::string cell;
      if (proc != r.summary.processes().end()) {
        const auto it = proc->second.report().counters().find(c.substr(dot + 1));
        if (it != proc->second.report().counters().end()) cell = std::to_string(it->second);
      }
      cells.push_back(cell);
    }
    t.rows.push_back(std::move(cells));
  }
  return t;
}

std::string to_csv(const Table& t) {
  std::string out;
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + csv_cell(cells[i]);
    out += "\n";
  };
  line(t.header);
  for (const auto& r : t.rows) line(r);
  return out;
}

std::string report_markdown(const ExperimentRecord& rec, const Table& t) {
  std::ostringstream md;
  md << "# " << rec.name() << "\n\n";
  if (!rec.description().empty()) md << rec.description() << "\n\n";
  md << "Reproduce with:\n\n```sh\n" << rec.command() << "\n```\n\n";
  md << "Base scenario `" << rec.scenario() << "`" << (rec.quick() ? " (quick variant)" : "") << "; "
     << rec.points_total() << " runs (" << rec.points_total() / std::max(1u, rec.repeats()) << " points x " << rec.repeats()
     << " repeats), " << rec.points_done() << " done, " << rec.points_failed() << " failed; "
     << rec.trainings_size() << " distinct trainings.\n\n";
  md << "| axis | sets | values |\n|---|---|---|\n";
  for (const auto& a : rec.axes()) {
    std::string paths, values;
    for (const auto& p : a.paths()) paths += (paths.empty() ? "" : ", ") + ("`" + p + "`");
    for (const auto& v : a.values()) values += (values.empty() ? "" : ", ") + v;
    md << "| " << a.name() << " | " << (paths.empty() ? "levels" : paths) << (a.factor() ? " (factor)" : "") << " | "
       << values << " |\n";
  }
  md << "\n";
  bool failures = false;
  for (const auto& p : rec.points()) {
    if (p.status() != "failed" && p.status() != "interrupted") continue;
    if (!failures) md << "## Failures\n\n";
    failures = true;
    std::string first = p.error().substr(0, p.error().find('\n'));
    md << "- `" << p.id() << "` " << p.status() << ": " << first << " (log `" << p.log() << "`)\n";
  }
  if (failures) md << "\n";

  // Means over repeats, per point (axes) and phase.
  const auto col = [&](const std::string& name) {
    const auto it = std::find(t.header.begin(), t.header.end(), name);
    return it == t.header.end() ? -1 : static_cast<int>(it - t.header.begin());
  };
  const int phase_col = col("phase"), ok_col = col("ok");
  std::vector<std::string> metrics(rec.metrics().begin(), rec.metrics().end());
  if (metrics.empty()) metrics = {"rms_error_m"};
  md << "## Results\n\nMean ± standard deviation over the repeats (n = runs); SI units (metres, seconds). "
        "Every row of every run is in `results.csv`.\n\n";
  md << "| ";
  for (const auto& a : rec.axes()) md << a.name() << " | ";
  md << "phase | ";
  for (const auto& m : metrics) md << m << " | ";
  md << "n |\n|";
  for (int i = 0; i < rec.axes_size() + 1 + static_cast<int>(metrics.size()) + 1; ++i) md << "---|";
  md << "\n";
  std::vector<std::string> order;
  std::map<std::string, std::map<std::string, std::vector<double>>> values;
  std::map<std::string, std::vector<std::string>> keys;
  std::map<std::string, int> ok_count;
  for (const auto& row : t.rows) {
    std::vector<std::string> key_cells;
    for (const auto& a : rec.axes()) key_cells.push_back(row[col(a.name())]);
    key_cells.push_back(row[phase_col]);
    std::string key;
    for (const auto& k : key_cells) key += k + "\x1f";
    if (!keys.count(key)) {
      order.push_back(key);
      keys[key] = key_cells;
    }
    if (row[ok_col] != "1") continue;
    ok_count[key]++;
    for (const auto& m : metrics) {
      const int c = col(m);
      if (c >= 0 && !row[c].empty()) values[key][m].push_back(std::stod(row[c]));
    }
  }
  for (const auto& key : order) {
    if (keys[key].back().empty()) continue;  // a failed run without phases
    bool any = ok_count[key] == 0;  // a failed phase keeps its row
    for (const auto& m : metrics) any = any || !values[key][m].empty();
    if (!any) continue;  // a phase without these metrics (the training, for tracking errors)
    md << "| ";
    for (const auto& k : keys[key]) md << k << " | ";
    for (const auto& m : metrics) {
      const Stats s = stats(values[key][m]);
      if (s.n == 0) {
        md << "— | ";
      } else {
        md << short_number(s.mean) << (s.n > 1 ? " ± " + short_number(s.sd) : "") << " | ";
      }
    }
    md << ok_count[key] << " |\n";
  }
  md << "\n";
  md << crossings_markdown(rec);
  // plots/tip-*.png: the offline evaluation's time series (deploy/experiment_plot.py); the others: the metrics
  std::vector<std::string> tips, others;
  for (const auto& p : rec.plots()) (fs::path(p).filename().string().rfind("tip-", 0) == 0 ? tips : others).push_back(p);
  if (!others.empty()) {
    md << "## Plots\n\n";
    for (const auto& p : others) md << "![" << fs::path(p).stem().string() << "](" << p << ")\n\n";
  }
  if (!tips.empty()) {
    md << "## Tip position over time\n\nThe offline evaluation's inputs: the ground-truth physics, the learned models' "
          "free run and, where evaluated, the first-order physics (the series: `INPUT.csv`, `INPUT-MODEL.csv`, "
          "`INPUT-physics1.csv` in each training's evaluation folder).\n\n";
    for (const auto& p : tips) md << "![" << fs::path(p).stem().string() << "](" << p << ")\n\n";
  }
  if (rec.has_plot_error()) md << "Plots: " << rec.plot_error() << "\n\n";
  md << "Wall time of the last invocation: " << short_number(rec.wall_seconds()) << " s; trainings run by it: "
     << rec.trainings_run() << ".\n";
  return md.str();
}

std::string record_json(const ExperimentRecord& rec) {
  JsonPrintOptions o;
  o.add_whitespace = true;
  o.always_print_primitive_fields = true;
  o.preserve_proto_field_names = true;
  std::string out;
  (void)pb::util::MessageToJsonString(rec, &out, o);
  return out + "\n";
}

ExperimentRecord read_record(const std::string& results_dir) {
  const std::string path = (fs::path(results_dir) / "experiment.json").string();
  ExperimentRecord rec;
  if (!pb::util::JsonStringToMessage(read_text(path), &rec).ok()) {
    throw std::runtime_error(path + ": not an experiment record (idl/experiment.proto ExperimentRecord)");
  }
  return rec;
}

void write_results(ExperimentRecord& rec, const std::string& results_dir, const ReportOptions& o) {
  const Table table = results_table(rec, results_dir);
  app::write_file_atomically((fs::path(results_dir) / "results.csv").string(), to_csv(table));
  rec.clear_crossing_results();
  for (const auto& c : rec.crossings()) {
    try {
      *rec.add_crossing_results() = compute_crossing(c, rec, table);
    } catch (const std::exception& e) {
      CrossingResult* r = rec.add_crossing_results();
      *r->mutable_crossing() = c;
      r->set_error(e.what());
    }
  }
  const std::string crossings_csv = (fs::path(results_dir) / "crossings.csv").string();
  if (rec.crossings_size() > 0) {
    app::write_file_atomically(crossings_csv, to_csv(crossings_table(rec)));
  } else {
    fs::remove(crossings_csv);
  }
  rec.clear_plots();
  rec.clear_plot_error();
  // The plot script reads experiment.json (axes, metrics) and results.csv.
  app::write_file_atomically((fs::path(results_dir) / "experiment.json").string(), record_json(rec));
  if (!o.plot_script.empty()) {
    const std::string log = (fs::path(results_dir) / "plot.log").string();
    const std::string cmd = orchestrate::command_line({o.python, o.plot_script, results_dir}) + " > " +
                            orchestrate::command_line({log}) + " 2>&1";
    if (std::system(cmd.c_str()) != 0) rec.set_plot_error("plotting failed (" + cmd + "), see " + log);
    const fs::path plots = fs::path(results_dir) / "plots";
    std::vector<std::string> files;
    if (fs::is_directory(plots)) {
      for (const auto& e : fs::directory_iterator(plots)) {
        if (e.path().extension() == ".png") files.push_back("plots/" + e.path().filename().string());
      }
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) rec.add_plots(f);
  }
  app::write_file_atomically((fs::path(results_dir) / "report.md").string(), report_markdown(rec, table));
  app::write_file_atomically((fs::path(results_dir) / "experiment.json").string(), record_json(rec));
}

ExperimentRecord merge_records(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw std::runtime_error("report: no results folders given");
  ExperimentRecord merged;
  std::map<std::string, int> index;  // point id -> position in merged
  std::map<std::string, int> tindex;
  const auto rebase = [&](const std::string& dir, const std::string& path) {
    const std::string abs = fs::absolute(under(dir, path)).lexically_normal().string();
    return fs::relative(abs, fs::absolute(out_dir)).string();
  };
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    ExperimentRecord rec = read_record(dirs[k]);
    refresh_statuses(rec, dirs[k]);
    if (k == 0) {
      merged = rec;
      merged.clear_points();
      merged.clear_trainings();
      merged.clear_plots();
      merged.set_wall_seconds(0);
      merged.set_trainings_run(0);
    } else {
      std::string a, b;
      for (const auto& x : merged.axes()) a += x.SerializeAsString();
      for (const auto& x : rec.axes()) b += x.SerializeAsString();
      if (a != b || rec.repeats() != merged.repeats()) {
        throw std::runtime_error("report: " + dirs[k] + " holds another experiment (its axes or repeats differ from " +
                                 dirs[0] + "'s)");
      }
    }
    merged.set_wall_seconds(merged.wall_seconds() + rec.wall_seconds());
    merged.set_trainings_run(merged.trainings_run() + rec.trainings_run());
    for (TrainingRecord t : rec.trainings()) {
      t.set_dir(rebase(dirs[k], t.dir()));
      t.set_models_dir(rebase(dirs[k], t.models_dir()));
      if (!t.eval_dir().empty()) t.set_eval_dir(rebase(dirs[k], t.eval_dir()));
      const auto it = tindex.find(t.key());
      const bool done = t.status() == "cached" || t.status() == "trained";
      if (it == tindex.end()) {
        tindex[t.key()] = merged.trainings_size();
        *merged.add_trainings() = t;
      } else if (done) {
        *merged.mutable_trainings(it->second) = t;
      }
    }
    for (PointRecord p : rec.points()) {
      p.set_dir(rebase(dirs[k], p.dir()));
      p.set_scenario(rebase(dirs[k], p.scenario()));
      if (!p.log().empty()) p.set_log(rebase(dirs[k], p.log()));
      const auto rank = [](const std::string& s) { return s == "done" || s == "skipped" ? 2 : s == "failed" ? 1 : 0; };
      const auto it = index.find(p.id());
      if (it == index.end()) {
        index[p.id()] = merged.points_size();
        *merged.add_points() = p;
      } else if (rank(p.status()) > rank(merged.points(it->second).status())) {
        *merged.mutable_points(it->second) = p;
      }
    }
  }
  std::sort(merged.mutable_points()->begin(), merged.mutable_points()->end(),
            [](const PointRecord& a, const PointRecord& b) { return a.id() < b.id(); });
  std::string cmd = "softloop-experiment report";
  for (const auto& d : dirs) cmd += " " + orchestrate::command_line({d});
  merged.set_command(cmd + " --out " + orchestrate::command_line({out_dir}));
  refresh_statuses(merged, out_dir);
  merged.set_ok(merged.points_failed() == 0 && merged.points_done() == merged.points_total());
  return merged;
}

}  // namespace softloop::experiment
