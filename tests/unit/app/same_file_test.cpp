// app::refuse_output_over_input: an output path that names an input (the same path, another spelling, a
// symbolic or a hard link) is refused; distinct files, an output that does not exist yet and empty paths are not.
#include "app/same_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace softloop::app {
namespace {

namespace fs = std::filesystem;

struct SameFile : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("softloop-same-file-" + std::to_string(getpid()));
  void SetUp() override {
    fs::remove_all(dir);
    fs::create_directories(dir / "sub");
    std::ofstream(dir / "data.pb") << "data";
    std::ofstream(dir / "other.pb") << "other";
    fs::create_symlink(dir / "data.pb", dir / "link.pb");
    fs::create_hard_link(dir / "data.pb", dir / "hard.pb");
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string p(const std::string& name) const { return (dir / name).string(); }
  std::string refusal(const std::string& out, const std::string& in) const {
    try {
      refuse_output_over_input({"--out", out}, {{"--model", p("other.pb")}, {"--data", in}});
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(SameFile, AnOutputNamingAnInputIsRefusedWithBothFlags) {
  EXPECT_EQ(refusal(p("data.pb"), p("data.pb")),
            "--out = " + p("data.pb") + ": is the same file as --data = " + p("data.pb") + "; refusing to overwrite an input");
  EXPECT_NE(refusal(p("sub/../data.pb"), p("data.pb")), "");  // another spelling
  EXPECT_NE(refusal(p("link.pb"), p("data.pb")), "");         // a symbolic link to it
  EXPECT_NE(refusal(p("hard.pb"), p("data.pb")), "");         // a hard link: the same inode
  EXPECT_NE(refusal(p("other.pb"), p("data.pb")).find("--model"), std::string::npos);
}

TEST_F(SameFile, DistinctMissingAndEmptyPathsPass) {
  EXPECT_EQ(refusal(p("new.pb"), p("data.pb")), "");    // not written yet: cannot be an input
  EXPECT_EQ(refusal(p("sub/x.pb"), p("data.pb")), "");
  EXPECT_EQ(refusal("", p("data.pb")), "");             // no output
  EXPECT_EQ(refusal(p("new.pb"), ""), "");              // an optional input not given
  EXPECT_FALSE(same_file(p("data.pb"), p("other.pb")));
  EXPECT_TRUE(same_file(p("data.pb"), p("link.pb")));
}

}  // namespace
}  // namespace softloop::app
