#include "process.hpp"

#include "orchestrate/domain.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace softloop::testing {

namespace fs = std::filesystem;

// A free domain (never 0), reserved for this test process while it runs (orchestrate/domain.hpp), so parallel
// tests and runs never share one.
int private_domain() {
  static const int d = static_cast<int>(orchestrate::choose_and_reserve_domain(getpid(), {}));
  return d;
}

Process::Process(std::vector<std::string> argv, std::string log_path) : log_path_(std::move(log_path)) {
  name_ = fs::path(argv.at(0)).filename().string();
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    const int fd = open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execv(args[0], args.data());
    _exit(127);
  }
}

Process::~Process() {
  if (!reaped_ && pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, &status_, 0);
  }
}

int Process::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!reaped_) {
    const pid_t r = waitpid(pid_, &status_, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      break;
    }
    if (std::chrono::steady_clock::now() >= deadline) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
  return -2;
}

void Process::signal(int sig) {
  if (!reaped_) kill(pid_, sig);
}

bool Process::running() { return wait(std::chrono::milliseconds(0)) == -1; }

std::string Process::log() const { return read_file(log_path_); }

std::set<std::string> shm_entries() {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator("/dev/shm")) s.insert(e.path().filename().string());
  return s;
}

namespace {
// Every /dev/shm path some live process has mapped or open.
std::set<std::string> shm_in_use() {
  std::set<std::string> used;
  std::error_code ec;
  for (const auto& p : fs::directory_iterator("/proc", ec)) {
    const std::string pid = p.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(p.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find("/dev/shm/");
      if (at != std::string::npos) used.insert(fs::path(line.substr(at)).filename().string());
    }
    for (const auto& fd : fs::directory_iterator(p.path() / "fd", ec)) {
      const auto target = fs::read_symlink(fd.path(), ec);
      if (!ec && target.string().rfind("/dev/shm/", 0) == 0) used.insert(target.filename().string());
    }
  }
  return used;
}
}  // namespace

std::vector<std::string> shm_leftovers(const std::set<std::string>& before) {
  // a segment being removed by an exiting process may linger for a moment
  std::vector<std::string> left;
  for (int attempt = 0; attempt < 20; ++attempt) {
    left.clear();
    const auto used = shm_in_use();
    for (const auto& e : shm_entries()) {
      if (!before.contains(e) && !used.contains(e)) left.push_back(e);
    }
    if (left.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return left;
}

void remove_shm_leftovers(const std::set<std::string>& before) {
  for (const auto& e : shm_leftovers(before)) {
    std::error_code ec;
    fs::remove(fs::path("/dev/shm") / e, ec);
  }
}

std::string scratch_dir(const std::string& test_name) {
  const fs::path dir = fs::path(SOFTLOOP_BIN_DIR) / ".." / "multiprocess-scratch" / (test_name + "-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace softloop::testing
