#pragma once
// An output path that names one of the inputs would destroy that input when it is written: every tool with
// input and output files refuses it before it reads or writes anything. Two paths name the same file when they
// resolve to the same inode (std::filesystem::equivalent: symbolic links, "./a" against "a", hard links).
// Header-only (inline), so that libraries which do not link softloop::app can use it too.

#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace softloop::app {

// One file named on a command line: the flag and its value, e.g. {"--data", "babble.pb"}.
struct NamedPath {
  std::string flag;
  std::string path;
};

// True when both paths exist and are the same file.
inline bool same_file(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ec;
  const bool same = std::filesystem::equivalent(a, b, ec);
  return !ec && same;
}

// Throws std::invalid_argument "OUT_FLAG = OUT: is the same file as IN_FLAG = IN; refusing to overwrite an
// input" when `out` is one of `inputs` (empty paths are skipped).
inline void refuse_output_over_input(const NamedPath& out, std::initializer_list<NamedPath> inputs) {
  for (const NamedPath& in : inputs) {
    if (same_file(out.path, in.path))
      throw std::invalid_argument(out.flag + " = " + out.path + ": is the same file as " + in.flag + " = " + in.path +
                                  "; refusing to overwrite an input");
  }
}

}  // namespace softloop::app
