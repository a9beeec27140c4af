#pragma once
// File content quoted in an error message, made safe for a terminal: the one way every message that quotes
// bytes of an input file shows them. Printable ASCII stays as it is; every other byte (control characters,
// escape sequences, binary data, bytes >= 0x80) is written as \xHH, and the text is cut after `max_bytes`
// bytes of input with "..." appended. Header-only (inline), so that libraries which do not link softloop::app
// can use it too.

#include <cstddef>
#include <string>
#include <string_view>

namespace softloop::app {

inline std::string printable(std::string_view bytes, std::size_t max_bytes = 80) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  const std::size_t n = bytes.size() < max_bytes ? bytes.size() : max_bytes;
  out.reserve(n + 8);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else if (c == '\\') {
      out += "\\\\";
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    }
  }
  if (bytes.size() > n) out += "...";
  return out;
}

}  // namespace softloop::app
