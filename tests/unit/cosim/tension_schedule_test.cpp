// CSV tension schedules: parsed exactly, bad files named with line and value.
#include "cosim/tension_schedule.hpp"

#include <gtest/gtest.h>

namespace softloop::cosim {
namespace {

void expect_error(const std::string& text, const std::string& fragment) {
  try {
    TensionSchedule::parse_csv(text, "in.csv");
    FAIL() << "accepted: " << text;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(TensionSchedule, ParsesRowsAndHoldsThem) {
  const auto s = TensionSchedule::parse_csv("t,T0,T1,T2\n# comment\n0,0,0,0\n0.5, 1.5,0,0\n\n2,0,2.25,0\n", "in.csv");
  ASSERT_EQ(s.rows().size(), 3u);
  EXPECT_EQ(s.n_tendons(), 3u);
  EXPECT_EQ(s.rows()[1].t, 500'000'000);
  EXPECT_EQ(s.rows()[1].tension, (std::vector<double>{1.5, 0, 0}));
  EXPECT_EQ(s.row_at(-1), -1);
  EXPECT_EQ(s.row_at(0), 0);
  EXPECT_EQ(s.row_at(499'999'999), 0);
  EXPECT_EQ(s.row_at(500'000'000), 1);
  EXPECT_EQ(s.row_at(10'000'000'000), 2);
}

TEST(TensionSchedule, NamesTheFileLineAndValue) {
  expect_error("", "in.csv: empty");
  expect_error("time,T0\n0,1\n", "in.csv:1: header must be t,T0");
  expect_error("t,T0,T2\n0,1,1\n", "in.csv:1: header column 3 = \"T2\", expected T1");
  expect_error("t,T0\n0,1\n1,abc\n", "in.csv:3: T0 = \"abc\" is not a finite number");
  expect_error("t,T0\n0,nan\n", "in.csv:2: T0 = \"nan\" is not a finite number");
  expect_error("t,T0\n0,1,2\n", "in.csv:2: 3 columns, the header has 2");
  expect_error("t,T0\n1,1\n1,2\n", "in.csv:3: t = 1 s does not increase");
  expect_error("t,T0\n-1,1\n", "in.csv:2: t = -1 s is negative");
  expect_error("t,T0\n", "in.csv: no rows");
  // beyond the int64 nanoseconds of SimTime (found with the fuzz target: it escaped as std::invalid_argument)
  expect_error("t,T0\n1e10,1\n", "in.csv:2: t = 1e+10: not a finite time in seconds");
}

TEST(TensionSchedule, MissingFileIsAClearError) {
  try {
    TensionSchedule::load_csv("/nonexistent/tensions.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tensions.csv: cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace softloop::cosim
