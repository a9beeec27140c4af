// Rod model files (Protobuf text, idl/rod_model.proto): rod::parse_model either builds a model whose sizes agree
// or refuses with a ConfigError naming the file.

#include <cstdint>
#include <cstdlib>

#include "fuzz_support.hpp"
#include "rod/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace softloop;
  try {
    const auto model = rod::parse_model(fuzz::text(data, size), "model.pbtxt");
    if (model->n_q() < 1 || model->n_tendons() < 0) std::abort();
  } catch (const rod::ConfigError& e) {
    fuzz::expect_names(e.what(), "model.pbtxt");
  }
  return 0;
}
