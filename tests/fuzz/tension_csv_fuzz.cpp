// Tension CSV files (softloop-cmd, softloop-sim --inputs; cosim/tension_schedule.hpp) and the tension flags of
// softloop-sim: the schedule either has strictly increasing times >= 0 and one finite tension per column on
// every row, or is refused naming the file (and line); softloop-sim's reader also checks every tension against
// the single-section arm's ranges. The first line of the input is also tried as --step and --tensions.

#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "cosim/tension_schedule.hpp"
#include "fuzz_support.hpp"
#include "rod/config.hpp"
#include "sim/offline.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace softloop;
  static const auto arm = rod::load_model(SOFTLOOP_SOURCE_DIR "/deploy/configs/octopus-1section.pbtxt");
  const std::string input = fuzz::text(data, size);
  try {
    const auto s = cosim::TensionSchedule::parse_csv(input, "tensions.csv");
    cosim::SimTime previous = -1;
    for (const auto& row : s.rows()) {
      if (row.t <= previous || row.tension.size() != s.n_tendons()) std::abort();
      for (const double T : row.tension) {
        if (!std::isfinite(T)) std::abort();
      }
      previous = row.t;
      if (s.row_at(row.t) < 0 || s.rows()[static_cast<std::size_t>(s.row_at(row.t))].t != row.t) std::abort();
    }
    if (s.row_at(-1) != -1) std::abort();
  } catch (const std::runtime_error& e) {
    fuzz::expect_names(e.what(), "tensions.csv");
  }
  const fuzz::MemoryFile file(input);
  try {
    const auto s = sim::read_tension_csv(file.path(), *arm);
    for (const auto& T : s.tension) {
      if (T.size() != arm->n_tendons()) std::abort();
    }
  } catch (const sim::InputError& e) {
    fuzz::expect_names(e.what(), file.path());
  }
  const std::string first = input.substr(0, input.find('\n'));
  try {
    sim::parse_step(first, *arm);
  } catch (const sim::InputError& e) {
    fuzz::expect_names(e.what(), "--step");
  }
  try {
    sim::parse_tensions(first, *arm, "--tensions");
  } catch (const sim::InputError& e) {
    fuzz::expect_names(e.what(), "--tensions");
  }
  return 0;
}
