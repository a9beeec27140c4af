// Initial-state CSV files (softloop-sim and softloop-physics --initial FILE; sim/initial_state.hpp): the state
// either has the arm's n_q finite coordinates and rates, or the file is refused naming it.

#include <cmath>
#include <cstdint>
#include <cstdlib>

#include <Eigen/Core>

#include "fuzz_support.hpp"
#include "rod/config.hpp"
#include "sim/initial_state.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace softloop;
  static const auto arm = rod::load_model(SOFTLOOP_SOURCE_DIR "/deploy/configs/octopus-1section.pbtxt");
  static const Eigen::VectorXd rest = Eigen::VectorXd::Zero(arm->n_q());
  const fuzz::MemoryFile file(fuzz::text(data, size));
  try {
    const auto s = sim::initial_state(file.path(), *arm, rest);
    if (s.q.size() != arm->n_q() || s.q_dot.size() != arm->n_q() || !s.q.allFinite() || !s.q_dot.allFinite()) {
      std::abort();
    }
  } catch (const sim::InputError& e) {
    fuzz::expect_names(e.what(), file.path());
  }
  return 0;
}
