#include "cosim/tension_schedule.hpp"

#include "app/csv.hpp"
#include "app/printable.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace softloop::cosim {

namespace {

double number(const std::string& cell, const std::string& where, const std::string& column) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size() || errno == ERANGE || !std::isfinite(v)) {
    throw std::runtime_error(where + ": " + column + " = \"" + app::printable(cell) + "\" is not a finite number");
  }
  return v;
}

// "T3" (built by append: GCC 12 warns falsely, -Wrestrict, on "T" + std::to_string(i) at -O3)
std::string tendon_column(std::size_t i) {
  std::string s(1, 'T');
  s.append(std::to_string(i));
  return s;
}

}  // namespace

TensionSchedule TensionSchedule::load_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the tension file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_csv(text.str(), path);
}

TensionSchedule TensionSchedule::parse_csv(const std::string& text, const std::string& name) {
  TensionSchedule s;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = name + ":" + std::to_string(line_no);
    if (app::is_blank(line) || line[line.find_first_not_of(" \t")] == '#') continue;
    const auto cells = app::split_csv_line(line);
    if (!header) {
      if (cells.size() < 2 || cells[0] != "t") {
        throw std::runtime_error(where + ": header must be t,T0,T1,… (got \"" + app::printable(line) + "\")");
      }
      for (std::size_t i = 1; i < cells.size(); ++i) {
        if (cells[i] != tendon_column(i - 1)) {
          throw std::runtime_error(where + ": header column " + std::to_string(i + 1) + " = \"" + app::printable(cells[i]) +
                                   "\", expected " + tendon_column(i - 1));
        }
      }
      s.n_tendons_ = cells.size() - 1;
      header = true;
      continue;
    }
    if (cells.size() != s.n_tendons_ + 1) {
      throw std::runtime_error(where + ": " + std::to_string(cells.size()) + " columns, the header has " +
                               std::to_string(s.n_tendons_ + 1));
    }
    TensionRow row;
    row.line = line_no;
    const double t = number(cells[0], where, "t");
    if (t < 0) throw std::runtime_error(where + ": t = " + cells[0] + " s is negative");
    try {
      row.t = from_seconds(t, where + ": t");  // [ns], within the int64 range: |t| < 9.2e9 s
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
    if (!s.rows_.empty() && row.t <= s.rows_.back().t) {
      throw std::runtime_error(where + ": t = " + cells[0] + " s does not increase");
    }
    for (std::size_t i = 0; i < s.n_tendons_; ++i) {
      row.tension.push_back(number(cells[i + 1], where, tendon_column(i)));
    }
    s.rows_.push_back(std::move(row));
  }
  if (!header) throw std::runtime_error(name + ": empty, expected a header t,T0,T1,…");
  if (s.rows_.empty()) throw std::runtime_error(name + ": no rows after the header");
  return s;
}

std::ptrdiff_t TensionSchedule::row_at(SimTime t) const {
  const auto it = std::upper_bound(rows_.begin(), rows_.end(), t, [](SimTime v, const TensionRow& r) { return v < r.t; });
  return (it - rows_.begin()) - 1;
}

}  // namespace softloop::cosim
