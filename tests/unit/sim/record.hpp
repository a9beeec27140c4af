#pragma once
// A measured number into the test's GoogleTest report (--gtest_output=json): the README's validation table is
// compared against tests/results/expected.json from these properties (tests/results/results.py, group physics).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace softloop::test {

inline void record(const std::string& key, double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  ::testing::Test::RecordProperty(key, text);
}

}  // namespace softloop::test
