#include "orchestrate/domain.hpp"

#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

#include "orchestrate/shm.hpp"

namespace softloop::orchestrate {

std::set<unsigned> domains_with_shm_ports(const std::set<std::string>& shm_names) {
  std::set<unsigned> busy;
  const std::string prefix = "fastrtps_port";
  for (const auto& name : shm_names) {
    if (name.rfind(prefix, 0) != 0) continue;
    unsigned port = 0;
    std::size_t i = prefix.size();
    while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i]))) port = port * 10 + (name[i++] - '0');
    // d = (p - 7400) / 250
    if (port >= 7400) busy.insert((port - 7400) / 250);
  }
  return busy;
}

unsigned pick_domain(pid_t pid, const std::function<bool(unsigned)>& busy) {
  const unsigned start = static_cast<unsigned>(pid) % kMaxDomain;
  for (unsigned k = 0; k < kMaxDomain; ++k) {
    const unsigned d = 1 + (start + k) % kMaxDomain;
    if (!busy(d)) return d;
  }
  throw std::runtime_error("no free DDS domain: every domain 1-" + std::to_string(kMaxDomain) +
                           " is in use or reserved; pass --domain N");
}

std::string reservation_path(unsigned d, const std::string& dir) {
  return dir + "/softloop-domain-" + std::to_string(d) + ".pid";
}

namespace {

pid_t holder(const std::string& path) {
  std::ifstream in(path);
  long pid = 0;
  if (!(in >> pid) || pid <= 0) return 0;
  return static_cast<pid_t>(pid);
}

bool alive(pid_t pid) { return pid > 0 && (kill(pid, 0) == 0 || errno == EPERM); }

}  // namespace

pid_t reserved_by_another(unsigned d, pid_t self, const std::string& dir) {
  const pid_t p = holder(reservation_path(d, dir));
  return p != self && alive(p) ? p : 0;
}

bool reserve_domain(unsigned d, pid_t owner, const std::string& dir) {
  const std::string path = reservation_path(d, dir);
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      const std::string text = std::to_string(owner) + "\n";
      const bool ok = write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
      close(fd);
      return ok;
    }
    if (errno != EEXIST) return false;
    const pid_t p = holder(path);
    if (p == owner) return true;
    if (alive(p)) return false;
    std::remove(path.c_str());  // stale: its run is gone
  }
  return false;
}

void release_domain(unsigned d, pid_t owner, const std::string& dir) {
  const std::string path = reservation_path(d, dir);
  if (holder(path) == owner) std::remove(path.c_str());
}

unsigned choose_and_reserve_domain(pid_t owner, const std::function<bool(unsigned)>& probe,
                                   const std::string& reservation_dir, const std::string& shm_dir) {
  const std::set<unsigned> shm_busy = domains_with_shm_ports(shm_snapshot(shm_dir));
  std::set<unsigned> lost;  // reservations another run took between our check and our write
  for (;;) {
    const unsigned d = pick_domain(owner, [&](unsigned c) {
      return lost.count(c) || shm_busy.count(c) || reserved_by_another(c, owner, reservation_dir) ||
             (probe && probe(c));
    });
    if (reserve_domain(d, owner, reservation_dir)) return d;
    lost.insert(d);
  }
}

}  // namespace softloop::orchestrate
