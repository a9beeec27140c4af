// Experiment files (Protobuf text, idl/experiment.proto) and command-line axes as softloop-experiment reads them:
// parsed, then every point of the grid resolved and validated (make_design, with and without --quick; the base
// scenario path is resolved against deploy/experiments, so the shipped seeds find their scenarios). Each line
// of the input without a NUL byte is also tried as a --vary argument. A refusal is an AxisError naming its source (the file, or
// the --vary text).
// Grids of more than 64 points are not designed (their cost is the user's choice, not a parser's).

#include <cstdint>
#include <cstdlib>
#include <sstream>

#include "experiment/design.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace softloop;
  const std::string input = fuzz::text(data, size);
  std::istringstream lines(input);
  for (std::string line; std::getline(lines, line);) {
    if (line.find('\0') != std::string::npos) continue;  // a command-line argument holds no NUL
    try {
      const auto axis = experiment::parse_vary(line);
      if (experiment::axis_labels(axis).empty()) std::abort();
    } catch (const experiment::AxisError& e) {
      fuzz::expect_names(e.what(), line);
    }
  }
  try {
    const auto e = experiment::parse_experiment(input, "experiment.pbtxt", SOFTLOOP_SOURCE_DIR "/deploy/experiments");
    std::size_t points = e.has_repeats() ? e.repeats() : 1;
    for (const auto& a : e.axes()) points *= std::max<std::size_t>(1, experiment::axis_labels(a).size());
    if (points > 64) return 0;
    for (const bool quick : {false, true}) {
      const auto d = experiment::make_design(e, "experiment.pbtxt", SOFTLOOP_SOURCE_DIR "/deploy/experiments", quick);
      for (const auto& p : d.points) {
        if (p.id.empty() || p.scenario.phases_size() == 0) std::abort();
      }
    }
  } catch (const experiment::AxisError& e) {
    fuzz::expect_names(e.what(), "experiment.pbtxt");
  }
  return 0;
}
