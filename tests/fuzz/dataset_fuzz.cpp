// Dataset files (binary Protobuf, idl/learn.proto Dataset) as softloop-learn and the trainer read them:
// learn::parse_dataset either returns a dataset that passes its own validation (sizes agree, finite values) and
// exports to CSV, or refuses with a FileError naming the file.

#include <cstdint>
#include <cstdlib>
#include <sstream>

#include "fuzz_support.hpp"
#include "learn/dataset.hpp"
#include "learn/file_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace softloop;
  try {
    const learn::Dataset d = learn::parse_dataset(fuzz::text(data, size), "dataset.pb");
    learn::validate(d, "dataset.pb (parsed)");
    if (d.n_samples() < 2 || d.n_tendons() < 1) std::abort();
    std::ostringstream csv;
    learn::write_dataset_csv(d, csv);
  } catch (const learn::FileError& e) {
    fuzz::expect_names(e.what(), "dataset.pb");
  }
  return 0;
}
