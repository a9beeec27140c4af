// Recording files (SQLite, record/store.hpp) as softloop-record info/export and softloop-replay read them: the
// input is the file. Opening, the summary, the CSV export of every topic (decoded with the stored type
// description) and the replay's recorded commands and reference states either work or are refused with an
// error naming the file. The export goes to a folder of this process, removed at exit.

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>

#include "fuzz_support.hpp"
#include "record/export.hpp"
#include "record/recorder.hpp"
#include "record/store.hpp"
#include "replay/replay.hpp"

namespace {

// The export folder of this process, removed when it exits.
struct ExportDir {
  std::string path = (std::filesystem::temp_directory_path() / ("softloop-fuzz-recording-" + std::to_string(getpid()))).string();
  ~ExportDir() { std::filesystem::remove_all(path); }
};

const std::string& export_dir() {
  static const ExportDir dir;
  return dir.path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace softloop;
  const fuzz::MemoryFile file(fuzz::text(data, size));
  try {
    const record::Store store(file.path(), record::Store::Mode::read);
    (void)store.metadata("format_version");
    (void)record::summarize(file.path());
    for (const auto& e : record::export_csv(store, export_dir(), {})) {
      if (e.rows < 0 || e.undecodable < 0) std::abort();
    }
    if (store.topic("softloop/TendonCommand")) (void)replay::recorded_commands(store, "arm0");
    if (store.topic("softloop/RobotState")) (void)replay::StateCheck(store, "arm0");
  } catch (const std::runtime_error& e) {
    fuzz::expect_names(e.what(), file.path());
  } catch (const std::invalid_argument& e) {
    fuzz::expect_names(e.what(), file.path());
  }
  return 0;
}
