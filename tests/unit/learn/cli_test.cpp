// softloop-learn train | eval | export end to end on a small synthetic dataset: last-line JSON reports
// with the required keys, files written, bad input refused with a non-zero exit and a clear message.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <sys/wait.h>
#include <unistd.h>

#include "learn/babbling.hpp"
#include "learn/model_file.hpp"
#include "learn/recorder.hpp"
#include "synthetic.hpp"

namespace softloop::learn {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int rc;
  std::string out;  // stdout and stderr
  std::string last_line;
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(SOFTLOOP_BIN_DIR) + "/softloop-learn " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  CliRun r{-1, "", ""};
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  r.rc = WEXITSTATUS(pclose(p));
  std::string s = r.out;
  while (!s.empty() && s.back() == '\n') s.pop_back();
  r.last_line = s.substr(s.find_last_of('\n') + 1);
  return r;
}

void expect_keys(const std::string& json, std::initializer_list<const char*> keys) {
  ASSERT_FALSE(json.empty());
  EXPECT_EQ(json.front(), '{') << json;
  EXPECT_EQ(json.back(), '}') << json;
  for (const char* k : keys) {
    std::string quoted = "\"";
    quoted.append(k).append("\":");
    EXPECT_NE(json.find(quoted), std::string::npos) << k << " in " << json;
  }
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("learn_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    test::FirstOrderLinear sim;
    const Eigen::VectorXd lo = Eigen::VectorXd::Zero(3), hi = Eigen::VectorXd::Constant(3, 2.0);
    BabblingSignal s(3, lo, hi, {}, 3);
    save_dataset(record(sim, [&](double t) { return s.at(t); }, 400, 0.01, lo, hi, "cli test"), path("data.pb"));
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }
  fs::path dir_;
};

TEST_F(Cli, TrainEvalExport) {
  const CliRun t = run("train --data " + path("data.pb") + " --kind forward2 --hidden 5 --epochs 15 --divide block --seed 4 --out " +
                    path("f2.pb"));
  ASSERT_EQ(t.rc, 0) << t.out;
  expect_keys(t.last_line, {"epochs", "stop_reason", "train_mse", "validation_mse", "test_mse", "seconds"});
  EXPECT_NE(t.out.find("epoch   1  mu"), std::string::npos) << t.out;  // per-epoch progress
  EXPECT_NE(t.last_line.find("\"divide\":\"block\""), std::string::npos);
  EXPECT_EQ(load_model_file(path("f2.pb")).kind, ModelKind::forward2);

  const CliRun e = run("eval --model " + path("f2.pb") + " --data " + path("data.pb"));
  ASSERT_EQ(e.rc, 0) << e.out;
  expect_keys(e.last_line, {"one_step_rmse_m", "free_run_rmse_m", "free_run_rss_m"});

  const CliRun x = run("export --data " + path("data.pb") + " --model " + path("f2.pb") + " --out " + path("p.csv"));
  ASSERT_EQ(x.rc, 0) << x.out;
  std::ifstream csv(path("p.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t_s,tau_0_N,tau_1_N,tau_2_N,x_m,y_m,z_m,one_step_x_m,one_step_y_m,one_step_z_m,free_run_x_m,"
                    "free_run_y_m,free_run_z_m");

  const CliRun c = run("compare --data " + path("data.pb") + " --reference " + path("data.pb"));
  ASSERT_EQ(c.rc, 0) << c.out;
  expect_keys(c.last_line, {"rss_m", "rmse_m", "max_m"});
  EXPECT_NE(c.last_line.find("\"rss_m\":0,"), std::string::npos) << c.last_line;

  const CliRun i = run("train --data " + path("data.pb") + " --kind inverse --hidden 4 --epochs 5 --quiet --out " + path("inv.pb"));
  ASSERT_EQ(i.rc, 0) << i.out;
  const CliRun ie = run("eval --model " + path("inv.pb") + " --data " + path("data.pb"));
  ASSERT_EQ(ie.rc, 0) << ie.out;
  expect_keys(ie.last_line, {"one_step_rmse_N"});
}

TEST_F(Cli, BadInputIsRefusedClearly) {
  std::ofstream(path("bad.pb")) << "garbage";
  CliRun r = run("eval --model " + path("bad.pb") + " --data " + path("data.pb"));
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find(path("bad.pb") + ": "), std::string::npos) << r.out;
  r = run("train --data " + path("data.pb") + " --kind forward3 --out " + path("x.pb"));
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("forward3"), std::string::npos) << r.out;
  r = run("train --data " + path("data.pb") + " --kind forward1 --divide blocks --out " + path("x.pb"));
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("blocks"), std::string::npos) << r.out;
  r = run("eval --model " + path("data.pb") + " --data " + path("data.pb"));  // a dataset is not a model
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("data.pb: "), std::string::npos) << r.out;
}

std::string read_all(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Issue 14, finding 6: an --out that names an input is refused and the input kept.
TEST_F(Cli, AnOutputThatNamesAnInputIsRefused) {
  const std::string data = read_all(path("data.pb"));
  CliRun r = run("train --data " + path("data.pb") + " --kind forward1 --hidden 3 --epochs 2 --out " + path("data.pb"));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("--out = " + path("data.pb") + ": is the same file as --data"), std::string::npos) << r.out;
  EXPECT_EQ(read_all(path("data.pb")), data);
  fs::create_symlink(path("data.pb"), path("link.pb"));  // another name of the same file
  r = run("export --data " + path("data.pb") + " --out " + path("link.pb"));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("is the same file as --data"), std::string::npos) << r.out;
  EXPECT_EQ(read_all(path("data.pb")), data);
  r = run("train --data " + path("data.pb") + " --kind forward1 --hidden 3 --epochs 2 --out " + path("m.pb") +
          " --history-csv " + path("data.pb"));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("--history-csv = " + path("data.pb") + ": is the same file as --data"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("m.pb")));
  EXPECT_EQ(read_all(path("data.pb")), data);
  const std::string rod = std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/configs/octopus-1section.pbtxt";
  fs::copy_file(rod, path("arm.pbtxt"));
  r = run("babble --model " + path("arm.pbtxt") + " --duration 0.1 --out " + path("arm.pbtxt"));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("is the same file as --model"), std::string::npos) << r.out;
  EXPECT_EQ(read_all(path("arm.pbtxt")), read_all(rod));
}

// Issue 14, finding 6: a failed command leaves no output behind: export with a bad model writes no CSV; train
// with an unwritable --history-csv refuses before training and writes no model.
TEST_F(Cli, AFailureLeavesNoOutputBehind) {
  std::ofstream(path("bad.pb")) << "garbage";
  CliRun r = run("export --data " + path("data.pb") + " --model " + path("bad.pb") + " --out " + path("x.csv"));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_FALSE(fs::exists(path("x.csv")));
  EXPECT_FALSE(fs::exists(path("x.csv.partial")));
  r = run("train --data " + path("data.pb") + " --kind forward1 --hidden 3 --epochs 2 --out " + path("m.pb") +
          " --history-csv " + path("no/such/folder/h.csv"));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find(path("no/such/folder/h.csv") + ": cannot write"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("epoch   1"), std::string::npos) << "refused before training: " << r.out;
  EXPECT_FALSE(fs::exists(path("m.pb")));
  // an existing model is kept as it was when the new one cannot be written
  std::ofstream(path("old.pb")) << "the old model";
  r = run("train --data " + path("data.pb") + " --kind forward1 --hidden 3 --epochs 2 --out " + path("old.pb") +
          " --history-csv " + path("no/such/folder/h.csv"));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_EQ(read_all(path("old.pb")), "the old model");
}

// Issue 14, finding 7: an absurd --hidden is refused naming the flag and the limit, not with std::bad_alloc.
TEST_F(Cli, AnOversizedNetworkIsRefusedNamingTheFlag) {
  const CliRun r = run("train --data " + path("data.pb") + " --kind forward1 --hidden 100000 --out " + path("m.pb"));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("--hidden = 100000: a forward1 network with 100000 hidden units has 1000003 weights"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("at most 818 hidden units for 3 tendons"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("bad_alloc"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("m.pb")));
}

}  // namespace
}  // namespace softloop::learn
