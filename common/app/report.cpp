#include "app/report.hpp"

#include "app/atomic_file.hpp"

#include <cstdio>
#include <stdexcept>

#include <google/protobuf/util/json_util.h>

#include <proto/scenario.pb.h>

namespace softloop::app {

void write_report(const std::string& path, const std::string& process,
                  const std::map<std::string, std::int64_t>& counters, double sim_time_s) {
  if (path.empty()) return;
  scenario::ProcessReport r;
  r.set_process(process);
  for (const auto& [k, v] : counters) (*r.mutable_counters())[k] = v;
  r.set_sim_time_s(sim_time_s);
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  o.add_whitespace = true;
  std::string json;
  if (!google::protobuf::util::MessageToJsonString(r, &json, o).ok()) {
    throw std::runtime_error("cannot format the report for " + path);
  }
  write_file_atomically(path, json);
}

void ProgressFile::update(double sim_time_s, bool force, const std::string& detail) {
  if (path_.empty()) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_ < period_) return;
  last_ = now;
  char time[64];
  std::snprintf(time, sizeof time, "%.6f\n", sim_time_s);
  std::string text = time;
  if (!detail.empty()) text += detail.substr(0, detail.find('\n')) + "\n";
  try {
    write_file_atomically(path_, text);
  } catch (const std::runtime_error&) {
    // skipped: progress is advisory, the next update writes it again
  }
}

}  // namespace softloop::app
