// Scenario files (Protobuf text, idl/scenario.proto) as softloop-run reads them: parsed and validated (robot model
// paths resolved against deploy/scenarios, so the shipped seeds find their arms), then, for a valid one, every
// phase's resolved options, duration and command lines. A refusal is a ScenarioError naming the file.

#include <cstdint>
#include <cstdlib>

#include "fuzz_support.hpp"
#include "orchestrate/commands.hpp"
#include "orchestrate/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace softloop;
  try {
    const auto s = orchestrate::parse_scenario(fuzz::text(data, size), "scenario.pbtxt",
                                               SOFTLOOP_SOURCE_DIR "/deploy/scenarios");
    orchestrate::PhaseContext ctx{"/bin-dir", "/phase-dir", 7, "/models", "/models/dataset.pb", ""};
    for (const auto& phase : s.phases()) {
      const auto p = orchestrate::effective_processes(s, phase);
      const double d = orchestrate::phase_duration_s(s, phase);
      if (!(d >= 0.0)) std::abort();
      for (const auto& spec : orchestrate::phase_commands(s, phase, ctx)) {
        if (spec.argv.empty()) std::abort();
        orchestrate::command_line(spec.argv);
      }
      (void)orchestrate::law_options(p.controller());
    }
  } catch (const orchestrate::ScenarioError& e) {
    fuzz::expect_names(e.what(), "scenario.pbtxt");
  }
  return 0;
}
