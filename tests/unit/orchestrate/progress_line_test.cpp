// softloop-run's progress line: rewritten in place on a terminal, one line per update in a log.
#include "orchestrate/progress_line.hpp"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "app/report.hpp"
#include "temp_dir.hpp"

namespace softloop::orchestrate {
namespace {

TEST(ProgressLine, OnATerminalRewritesOneLineAndEndsItBeforeALineThatStays) {
  std::ostringstream out;
  ProgressLine p(&out, true);
  p.status("t = 1");
  p.status("t = 2");
  p.print("done");
  p.print("next");
  EXPECT_EQ(out.str(), "\rt = 1\033[K\rt = 2\033[K\ndone\nnext\n");
}

TEST(ProgressLine, InALogWritesOneLinePerUpdate) {
  std::ostringstream out;
  ProgressLine p(&out, false);
  p.status("t = 1");
  p.status("t = 2");
  p.print("done");
  EXPECT_EQ(out.str(), "t = 1\nt = 2\ndone\n");
}

TEST(ProgressFile, KeepsTheTimeAndOneLineOfDetail) {
  const test::TempDir dir("progress_file");
  const std::string path = dir / "progress";
  app::ProgressFile f(path);
  f.update(12.5, true, "forward1 3/100 mse 0.001 val 0/6\nignored");
  std::ifstream in(path);
  std::string t, detail, rest;
  std::getline(in, t);
  std::getline(in, detail);
  EXPECT_EQ(std::stod(t), 12.5);
  EXPECT_EQ(detail, "forward1 3/100 mse 0.001 val 0/6");
  EXPECT_FALSE(std::getline(in, rest));
}

}  // namespace
}  // namespace softloop::orchestrate
