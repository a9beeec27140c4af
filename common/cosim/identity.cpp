#include "cosim/identity.hpp"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <random>
#include <tuple>

namespace softloop::cosim {

Identity new_identity() {
  Identity id;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) == 0) id.host = host;
  id.pid = static_cast<std::uint32_t>(getpid());
  std::random_device rd;
  id.instance = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  if (id.instance == 0) id.instance = 1;  // 0 marks "no identity" (a Status of an older build)
  id.started_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch()).count();
  return id;
}

void stamp(Status& status, const Identity& id) {
  status.host = id.host.substr(0, 63);
  status.pid = id.pid;
  status.instance = id.instance;
  status.started_ns = id.started_ns;
}

Status self_status(const std::string& robot_id, const std::string& name, const Identity& id) {
  Status s;
  s.robot_id = robot_id;
  s.participant = name;
  stamp(s, id);
  return s;
}

std::string describe(const Status& s) {
  const std::time_t secs = static_cast<std::time_t>(s.started_ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char when[32];
  std::snprintf(when, sizeof when, "%02d:%02d:%02d.%03d UTC", tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>((s.started_ns / 1'000'000) % 1000));
  return "pid " + std::to_string(s.pid) + " on host " + (s.host.empty() ? "?" : s.host) + ", started " + when;
}

bool starts_before(const Status& a, const Status& b) {
  return std::tie(a.started_ns, a.host, a.pid, a.instance) < std::tie(b.started_ns, b.host, b.pid, b.instance);
}

}  // namespace softloop::cosim
