#include "experiment/crossing.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <numeric>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include "app/number.hpp"
#include "experiment/design.hpp"

namespace softloop::experiment {

namespace {

const char* const kDefaultMetric = "rms_error_m";

std::string metric_of(const Crossing& c) { return c.metric().empty() ? kDefaultMetric : c.metric(); }

// A finite number, the whole text.
bool parse_number(const std::string& s, double* v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, *v);
  return !s.empty() && r.ec == std::errc() && r.ptr == e && std::isfinite(*v);
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

const AxisRecord* find_axis(const ExperimentRecord& rec, const std::string& name) {
  for (const auto& a : rec.axes()) {
    if (a.name() == name) return &a;
  }
  return nullptr;
}

std::vector<std::string> axis_names(const ExperimentRecord& rec) {
  std::vector<std::string> out;
  for (const auto& a : rec.axes()) out.push_back(a.name());
  return out;
}

// Means over the runs that count: successful (ok = 1) with the metric set to a finite number.
struct Sum {
  double sum = 0;
  unsigned n = 0;
  void add(double x) {
    sum += x;
    ++n;
  }
};

// The crossing of one combination from d = m_phase - m_versus at ascending axis values (every mean present).
void classify(CrossingRow& row) {
  const auto& g = row.grid();
  for (int j = 0; j < g.size(); ++j) {
    const double d_j = g[j].phase_mean() - g[j].versus_mean();
    if (d_j < 0) continue;
    if (j == 0) {
      row.set_status("below_grid");
      row.set_value(g[0].value());
      return;
    }
    const double d_i = g[j - 1].phase_mean() - g[j - 1].versus_mean();
    const double v_i = g[j - 1].value(), v_j = g[j].value();
    row.set_status("crossed");
    row.set_value(v_i + (v_j - v_i) * (-d_i) / (d_j - d_i));  // v* (linear in d between v_i and v_(i+1))
    return;
  }
  row.set_status("above_grid");
  row.set_value(g[g.size() - 1].value());
}

std::string crossing_cell(const CrossingRow& row, const Crossing& c) {
  const std::string v = row.has_value() ? short_number(row.value()) : "";
  if (row.status() == "crossed") return v;
  if (row.status() == "below_grid") return "≤ " + v + " (" + c.phase() + " ≥ " + c.versus_phase() + " already at the smallest value)";
  if (row.status() == "above_grid") return "> " + v + " (" + c.phase() + " < " + c.versus_phase() + " over the whole grid)";
  return "— (" + row.note() + ")";
}

}  // namespace

Crossing parse_crossing(const std::string& text) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, ':')) parts.push_back(part);
  if (!text.empty() && text.back() == ':') parts.push_back("");
  if (parts.size() < 3 || parts.size() > 4 || std::any_of(parts.begin(), parts.end(), [](const auto& p) { return p.empty(); })) {
    throw AxisError("--crossing " + text + ": must be AXIS:PHASE:VERSUS_PHASE[:METRIC], e.g. "
                    "defaults.controller.latency_s:closed_loop:open_loop");
  }
  Crossing c;
  c.set_axis(parts[0]);
  c.set_phase(parts[1]);
  c.set_versus_phase(parts[2]);
  if (parts.size() == 4) c.set_metric(parts[3]);
  return c;
}

std::vector<double> axis_numbers(const AxisRecord& a, const std::string& where) {
  std::vector<double> out;
  for (const auto& label : a.values()) {
    const std::string text = a.factor() && !label.empty() && label[0] == 'x' ? label.substr(1) : label;
    double v = 0;
    if (!parse_number(text, &v)) {
      throw AxisError(where + " = " + a.name() + ": value \"" + label + "\" is not a number; a crossing needs a numeric axis");
    }
    out.push_back(v);
  }
  return out;
}

void check_crossings(const Experiment& e, const scenario::Scenario& base, const std::string& origin) {
  std::vector<std::string> axes, phases;
  for (const auto& a : e.axes()) axes.push_back(axis_name(a));
  for (const auto& p : base.phases()) phases.push_back(p.name());
  const std::vector<std::string> metrics = phase_metric_names();
  static const std::regex name_re("[A-Za-z0-9_.]+");
  for (int k = 0; k < e.crossings_size(); ++k) {
    const Crossing& c = e.crossings(k);
    const std::string at = origin + ": crossings[" + std::to_string(k) + "].";
    const auto axis = std::find(axes.begin(), axes.end(), c.axis());
    if (axis == axes.end()) {
      throw AxisError(at + "axis = \"" + c.axis() + "\": not an axis of the experiment (axes: " + join(axes) + ")");
    }
    const AxisRecord record = axis_record(e.axes(static_cast<int>(axis - axes.begin())));
    const std::vector<double> values = axis_numbers(record, at + "axis");
    if (values.size() < 2) {
      throw AxisError(at + "axis = \"" + c.axis() + "\": has " + std::to_string(values.size()) +
                      " value; a crossing needs at least two");
    }
    std::map<double, std::string> seen;
    for (int i = 0; i < record.values_size(); ++i) {
      const auto [it, fresh] = seen.emplace(values[static_cast<std::size_t>(i)], record.values(i));
      if (!fresh) {
        throw AxisError(at + "axis = \"" + c.axis() + "\": value \"" + record.values(i) + "\" is the same number as \"" +
                        it->second + "\"");
      }
    }
    for (const auto& [field, phase] : {std::pair<const char*, const std::string*>{"phase", &c.phase()},
                                       {"versus_phase", &c.versus_phase()}}) {
      if (std::find(phases.begin(), phases.end(), *phase) == phases.end()) {
        throw AxisError(at + field + " = \"" + *phase + "\": not a phase of the scenario " + e.scenario() +
                        " (phases: " + join(phases) + ")");
      }
    }
    if (c.phase() == c.versus_phase()) {
      throw AxisError(at + "versus_phase = \"" + c.versus_phase() + "\": the same phase as crossings[" + std::to_string(k) +
                      "].phase; compare two phases");
    }
    const std::string metric = metric_of(c);
    if (std::find(metrics.begin(), metrics.end(), metric) == metrics.end()) {
      throw AxisError(at + "metric = \"" + metric + "\": not a numeric field of a phase summary (" + join(metrics) + ")");
    }
    if (!c.scaled_name().empty() && !std::regex_match(c.scaled_name(), name_re)) {
      throw AxisError(at + "scaled_name = \"" + c.scaled_name() + "\": must match [A-Za-z0-9_.]+");
    }
    if (!c.scaled_name().empty() && !(c.scale() > 0 && std::isfinite(c.scale()))) {
      throw AxisError(at + "scale = " + app::number(c.scale()) + ": must be a positive number with scaled_name \"" +
                      c.scaled_name() + "\"");
    }
    if (c.scaled_name().empty() && c.scale() != 0) {
      throw AxisError(at + "scale = " + app::number(c.scale()) + ": given without a scaled_name");
    }
  }
}

CrossingResult compute_crossing(const Crossing& c, const ExperimentRecord& rec, const Table& t) {
  CrossingResult out;
  *out.mutable_crossing() = c;
  out.mutable_crossing()->set_metric(metric_of(c));
  const std::string metric = metric_of(c);
  const AxisRecord* axis = find_axis(rec, c.axis());
  if (!axis) {
    throw std::runtime_error("crossing.axis = \"" + c.axis() + "\": not an axis of the results (axes: " + join(axis_names(rec)) + ")");
  }
  const std::vector<double> numbers = axis_numbers(*axis, "crossing.axis");
  const auto col = [&](const std::string& name) {
    const auto it = std::find(t.header.begin(), t.header.end(), name);
    return it == t.header.end() ? -1 : static_cast<int>(it - t.header.begin());
  };
  const int axis_col = col(c.axis()), phase_col = col("phase"), ok_col = col("ok"), metric_col = col(metric);
  if (axis_col < 0 || phase_col < 0 || ok_col < 0) {
    throw std::runtime_error("crossing.axis = \"" + c.axis() + "\": results.csv has no column of it, or no phase and ok columns");
  }
  if (metric_col < 0) throw std::runtime_error("crossing.metric = \"" + metric + "\": not a column of results.csv");
  std::vector<const AxisRecord*> others;
  std::vector<int> other_cols;
  for (const auto& a : rec.axes()) {
    if (a.name() == c.axis()) continue;
    others.push_back(&a);
    other_cols.push_back(col(a.name()));
    if (other_cols.back() < 0) throw std::runtime_error("axis " + a.name() + ": not a column of results.csv");
  }

  // (other axes' labels, axis value index) -> sums of the two phases
  std::map<std::pair<std::vector<std::string>, int>, std::pair<Sum, Sum>> sums;
  std::set<std::string> seen_phases;
  bool phase_has_metric = false, versus_has_metric = false;
  for (const auto& row : t.rows) {
    const std::string& phase = row[static_cast<std::size_t>(phase_col)];
    if (!phase.empty()) seen_phases.insert(phase);
    const bool is_phase = phase == c.phase(), is_versus = phase == c.versus_phase();
    if (!is_phase && !is_versus) continue;
    if (row[static_cast<std::size_t>(ok_col)] != "1") continue;
    double x = 0;
    if (!parse_number(row[static_cast<std::size_t>(metric_col)], &x)) continue;
    const auto level = std::find(axis->values().begin(), axis->values().end(), row[static_cast<std::size_t>(axis_col)]);
    if (level == axis->values().end()) continue;
    std::vector<std::string> key;
    for (int oc : other_cols) key.push_back(row[static_cast<std::size_t>(oc)]);
    auto& s = sums[{key, static_cast<int>(level - axis->values().begin())}];
    (is_phase ? s.first : s.second).add(x);
    (is_phase ? phase_has_metric : versus_has_metric) = true;
  }
  std::vector<std::string> phases(seen_phases.begin(), seen_phases.end());
  for (const auto& [field, phase, has] : {std::tuple<const char*, const std::string*, bool>{"phase", &c.phase(), phase_has_metric},
                                          {"versus_phase", &c.versus_phase(), versus_has_metric}}) {
    if (!seen_phases.count(*phase)) {
      throw std::runtime_error(std::string("crossing.") + field + " = \"" + *phase +
                               "\": no run in results.csv has this phase (phases: " + join(phases) + ")");
    }
    if (!has) {
      throw std::runtime_error("crossing.metric = \"" + metric + "\": no successful run of phase " + *phase + " has it");
    }
  }

  std::vector<int> order(static_cast<std::size_t>(axis->values_size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return numbers[static_cast<std::size_t>(a)] < numbers[static_cast<std::size_t>(b)]; });
  // Every combination of the other axes, first axis slowest.
  std::size_t combos = 1;
  for (const auto* a : others) combos *= static_cast<std::size_t>(a->values_size());
  for (std::size_t index = 0; index < combos; ++index) {
    std::vector<std::string> key(others.size());
    std::size_t rest = index;
    for (std::size_t k = others.size(); k-- > 0;) {
      const auto size = static_cast<std::size_t>(others[k]->values_size());
      key[k] = others[k]->values(static_cast<int>(rest % size));
      rest /= size;
    }
    CrossingRow* row = out.add_rows();
    for (std::size_t k = 0; k < others.size(); ++k) (*row->mutable_axes())[others[k]->name()] = key[k];
    std::vector<std::string> missing;
    for (int i : order) {
      CrossingValue* v = row->add_grid();
      v->set_label(axis->values(i));
      v->set_value(numbers[static_cast<std::size_t>(i)]);
      const auto it = sums.find({key, i});
      const Sum none;
      const Sum& p = it == sums.end() ? none : it->second.first;
      const Sum& q = it == sums.end() ? none : it->second.second;
      v->set_phase_n(p.n);
      v->set_versus_n(q.n);
      if (p.n) v->set_phase_mean(p.sum / p.n);
      if (q.n) v->set_versus_mean(q.sum / q.n);
      if (!p.n) missing.push_back(c.phase() + " at " + c.axis() + " = " + axis->values(i));
      if (!q.n) missing.push_back(c.versus_phase() + " at " + c.axis() + " = " + axis->values(i));
    }
    if (!missing.empty()) {
      row->set_status("incomplete");
      row->set_note("no successful run of " + join(missing));
      continue;
    }
    classify(*row);
    if (!c.scaled_name().empty()) row->set_scaled_value(c.scale() * row->value());
  }
  return out;
}

std::string crossings_markdown(const ExperimentRecord& rec) {
  if (rec.crossing_results().empty()) return "";
  std::ostringstream md;
  md << "## Crossings\n\n";
  for (const auto& r : rec.crossing_results()) {
    const Crossing& c = r.crossing();
    md << "Where `" << c.phase() << "` stops beating `" << c.versus_phase() << "`: the smallest " << c.axis()
       << " at which the mean " << c.metric() << " over the repeats of " << c.phase() << " ≥ that of "
       << c.versus_phase() << ", linearly interpolated between the grid values on either side";
    if (!c.scaled_name().empty()) md << "; " << c.scaled_name() << " = " << short_number(c.scale()) << " × " << c.axis();
    md << ". Cells: mean " << c.phase() << " / mean " << c.versus_phase() << " (SI units).\n\n";
    if (r.has_error()) {
      md << "Not computed: " << r.error() << "\n\n";
      continue;
    }
    std::vector<std::string> others;
    for (const auto& a : rec.axes()) {
      if (a.name() != c.axis()) others.push_back(a.name());
    }
    const auto line = [&md](const std::vector<std::string>& cells) {
      md << "|";
      for (const auto& cell : cells) md << " " << cell << " |";
      md << "\n";
    };
    std::vector<std::string> head = others;
    head.push_back(c.axis() + " at the crossing");
    if (!c.scaled_name().empty()) head.push_back(c.scaled_name());
    if (!r.rows().empty()) {
      for (const auto& v : r.rows(0).grid()) head.push_back(c.axis() + " = " + v.label());
    }
    line(head);
    line(std::vector<std::string>(head.size(), "---"));
    for (const auto& row : r.rows()) {
      std::vector<std::string> cells;
      for (const auto& o : others) cells.push_back(row.axes().at(o));
      cells.push_back(crossing_cell(row, c));
      if (!c.scaled_name().empty()) {
        const std::string v = row.has_scaled_value() ? short_number(row.scaled_value()) : "—";
        cells.push_back((row.status() == "below_grid" ? "≤ " : row.status() == "above_grid" ? "> " : "") + v);
      }
      for (const auto& v : row.grid()) {
        cells.push_back((v.has_phase_mean() ? short_number(v.phase_mean()) : "—") + " / " +
                        (v.has_versus_mean() ? short_number(v.versus_mean()) : "—"));
      }
      line(cells);
    }
    md << "\n";
  }
  return md.str();
}

Table crossings_table(const ExperimentRecord& rec) {
  Table t;
  t.header = {"crossing_axis", "phase", "versus_phase", "metric"};
  for (const auto& a : rec.axes()) t.header.push_back(a.name());
  for (const char* h : {"phase_mean", "versus_mean", "phase_n", "versus_n", "status", "crossing", "scaled_name", "scaled_crossing"}) {
    t.header.push_back(h);
  }
  const auto optional = [](bool has, double v) { return has ? app::number(v) : std::string(); };
  for (const auto& r : rec.crossing_results()) {
    const Crossing& c = r.crossing();
    for (const auto& row : r.rows()) {
      for (const auto& v : row.grid()) {
        std::vector<std::string> cells{c.axis(), c.phase(), c.versus_phase(), c.metric()};
        for (const auto& a : rec.axes()) {
          const auto it = row.axes().find(a.name());
          cells.push_back(a.name() == c.axis() ? v.label() : it == row.axes().end() ? "" : it->second);
        }
        cells.push_back(optional(v.has_phase_mean(), v.phase_mean()));
        cells.push_back(optional(v.has_versus_mean(), v.versus_mean()));
        cells.push_back(std::to_string(v.phase_n()));
        cells.push_back(std::to_string(v.versus_n()));
        cells.push_back(row.status());
        cells.push_back(optional(row.has_value(), row.value()));
        cells.push_back(c.scaled_name());
        cells.push_back(optional(row.has_scaled_value(), row.scaled_value()));
        t.rows.push_back(std::move(cells));
      }
    }
  }
  return t;
}

}  // namespace softloop::experiment
