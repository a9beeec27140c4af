// app::printable: file content quoted in an error message never reaches the terminal as raw bytes.
#include "app/printable.hpp"

#include <gtest/gtest.h>

#include <string>

namespace softloop::app {
namespace {

TEST(Printable, KeepsPrintableAsciiAndEscapesEveryOtherByte) {
  EXPECT_EQ(printable("t,T0,T1 = 0.5"), "t,T0,T1 = 0.5");
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
  // an ANSI escape sequence (colour red), a bell, a carriage return, DEL, and bytes of binary data
  EXPECT_EQ(printable("\x1b[31mred\a\r\x7f\xff\x80"), "\\x1b[31mred\\x07\\x0d\\x7f\\xff\\x80");
  EXPECT_EQ(printable("back\\slash"), "back\\\\slash");  // a literal backslash cannot pose as an escape
}

TEST(Printable, NoControlByteSurvivesAnyInput) {
  std::string all;
  for (int c = 0; c < 256; ++c) all += static_cast<char>(c);
  const std::string out = printable(all, all.size());
  for (const char ch : out) {
    const auto c = static_cast<unsigned char>(ch);
    EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "byte " << static_cast<int>(c) << " in " << out;
  }
}

TEST(Printable, CutsLongContentAndSaysSo) {
  const std::string long_text(1000, 'x');
  EXPECT_EQ(printable(long_text, 10), "xxxxxxxxxx...");
  EXPECT_EQ(printable(long_text).size(), 80u + 3u);  // the default: 80 bytes of input
  EXPECT_EQ(printable("short", 10), "short");
}

}  // namespace
}  // namespace softloop::app
