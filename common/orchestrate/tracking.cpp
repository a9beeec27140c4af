#include "orchestrate/tracking.hpp"

#include "app/csv.hpp"
#include "app/printable.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace softloop::orchestrate {

std::size_t Table::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  throw std::runtime_error(origin + ": no column '" + app::printable(name) + "'");
}

Table read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  Table t;
  t.origin = path;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file, expected a header row");
  t.columns = app::split_csv_line(line);
  long n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const auto fields = app::split_csv_line(line);
    if (fields.size() != t.columns.size()) {
      throw std::runtime_error(path + ": line " + std::to_string(n) + " has " + std::to_string(fields.size()) +
                               " fields, the header " + std::to_string(t.columns.size()));
    }
    std::vector<double> row(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const char* b = fields[i].data();
      const char* e = b + fields[i].size();
      const auto r = std::from_chars(b, e, row[i]);
      if (r.ec != std::errc() || r.ptr != e) {
        throw std::runtime_error(path + ": line " + std::to_string(n) + ", column " + t.columns[i] + ": '" +
                                 app::printable(fields[i]) + "' is not a number");
      }
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

TrackingError tracking_error(const Table& t, double from_s) {
  const std::size_t ct = t.column("t_s");
  const std::size_t cd[3] = {t.column("xd_x_m"), t.column("xd_y_m"), t.column("xd_z_m")};
  const std::size_t cx[3] = {t.column("x_x_m"), t.column("x_y_m"), t.column("x_z_m")};
  TrackingError e;
  double sum2 = 0, t0 = 0, t1 = 0;
  for (const auto& r : t.rows) {
    if (r[ct] < from_s) continue;
    double d2 = 0;
    for (int i = 0; i < 3; ++i) d2 += (r[cx[i]] - r[cd[i]]) * (r[cx[i]] - r[cd[i]]);
    const double d = std::sqrt(d2);
    if (e.samples == 0) t0 = r[ct];
    t1 = r[ct];
    sum2 += d2;
    e.max_m = std::max(e.max_m, d);
    e.final_m = d;
    ++e.samples;
  }
  if (e.samples == 0) throw std::runtime_error(t.origin + ": no tracking samples at t >= " + std::to_string(from_s) + " s");
  e.rms_m = std::sqrt(sum2 / static_cast<double>(e.samples));
  e.duration_s = t1 - t0;
  return e;
}

}  // namespace softloop::orchestrate
