#pragma once
// What the fuzz targets share: a file holding the input (for parsers that take a path) and the rule that a
// refusal names its source.

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace softloop::fuzz {

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// An anonymous in-memory file holding `bytes`, opened by its name /proc/self/fd/N: no file on disk, nothing to
// clean up, each open starts at offset 0.
class MemoryFile {
 public:
  explicit MemoryFile(std::string_view bytes) : fd_(memfd_create("softloop-fuzz", 0)) {
    if (fd_ < 0) std::abort();
    for (std::size_t done = 0; done < bytes.size();) {
      const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  ~MemoryFile() { ::close(fd_); }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  int fd_;
  std::string path_;
};

// A refusal must name what was refused: aborts (a crash for libFuzzer, a failure for the smoke test) when
// `message` does not contain `source`, or is empty after it.
inline void expect_names(const std::string& message, const std::string& source) {
  const auto at = message.find(source);
  if (at == std::string::npos || message.size() <= at + source.size()) {
    std::fprintf(stderr, "a refusal that does not name \"%s\" or says nothing more: \"%s\"\n", source.c_str(),
                 message.c_str());
    std::abort();
  }
}

}  // namespace softloop::fuzz
