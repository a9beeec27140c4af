#pragma once
// What a softloop service leaves for softloop-run: its counters (ProcessReport, JSON, idl/scenario.proto) when
// it exits, and its simulated time while it runs (a progress file), both optional (empty path: nothing).
// Both are written with write-then-rename (app/atomic_file.hpp), so softloop-run never reads half a file.

#include <chrono>
#include <cstdint>
#include <map>
#include <string>

namespace softloop::app {

// Writes {"process": ..., "counters": {...}, "sim_time_s": ...}. Throws std::runtime_error naming the path.
void write_report(const std::string& path, const std::string& process,
                  const std::map<std::string, std::int64_t>& counters, double sim_time_s);

// Writes the simulated time [s] to `path` (first line), and an optional one-line detail of what the process
// does besides simulating (second line: the trainer's epochs), at most every `period` of wall time;
// softloop-run reads it for its progress line. A failed write is skipped (the next update tries again).
class ProgressFile {
 public:
  explicit ProgressFile(std::string path, std::chrono::milliseconds period = std::chrono::milliseconds(500))
      : path_(std::move(path)), period_(period) {}
  void update(double sim_time_s, bool force = false, const std::string& detail = "");

 private:
  std::string path_;
  std::chrono::milliseconds period_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace softloop::app
