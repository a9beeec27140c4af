#include "sim/initial_state.hpp"

#include "app/csv.hpp"

#include <cmath>
#include <fstream>
#include <vector>

namespace softloop::sim {

namespace {

InitialState from_file(const std::string& path, const rod::RodModel& model) {
  std::ifstream in(path);
  if (!in) throw InputError("--initial " + path + ": cannot open the file");
  const int n = model.n_q();
  std::string line, header, last;
  long line_no = 0, last_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (app::is_blank(line) || app::trim(line).front() == '#') continue;
    if (header.empty()) {
      header = line;
    } else {
      last = line;
      last_no = line_no;
    }
  }
  if (header.empty()) throw InputError(path + ": empty file (expected a header with q0..q" + std::to_string(n - 1) + ")");
  if (last.empty()) throw InputError(path + ": no data row after the header");
  const std::vector<std::string> names = app::split_csv_line(header);
  const std::vector<std::string> cells = app::split_csv_line(last);
  if (cells.size() != names.size())
    throw InputError(path + ":" + std::to_string(last_no) + ": " + std::to_string(cells.size()) + " cells, the header has " +
                     std::to_string(names.size()));
  auto column = [&](const std::string& name) -> int {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    return -1;
  };
  InitialState s{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  if (column("q" + std::to_string(n)) >= 0)
    throw InputError(path + ": column q" + std::to_string(n) + ": the model '" + model.name + "' has only " +
                     std::to_string(n) + " coordinates");
  const bool rates = column("qd0") >= 0;
  for (int i = 0; i < n; ++i) {
    const std::string qn = "q" + std::to_string(i), qdn = "qd" + std::to_string(i);
    const int c = column(qn);
    if (c < 0) throw InputError(path + ": no column " + qn + " (the model '" + model.name + "' has " + std::to_string(n) + " coordinates)");
    s.q(i) = parse_number(cells[static_cast<std::size_t>(c)], path + ":" + std::to_string(last_no) + ": " + qn);
    if (rates) {
      const int d = column(qdn);
      if (d < 0) throw InputError(path + ": column qd0 present but no column " + qdn);
      s.q_dot(i) = parse_number(cells[static_cast<std::size_t>(d)], path + ":" + std::to_string(last_no) + ": " + qdn);
    }
  }
  return s;
}

}  // namespace

InitialState initial_state(const std::string& spec, const rod::RodModel& model, const Eigen::VectorXd& rest) {
  const int n = model.n_q();
  if (spec == "rest") return {rest, Eigen::VectorXd::Zero(n)};
  if (spec == "straight") return {Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  if (spec.empty()) throw InputError("--initial: empty (expected rest, straight or a CSV file)");
  return from_file(spec, model);
}

}  // namespace softloop::sim
