#pragma once
// Choosing a run's private DDS domain so that parallel runs, parallel tests and a user's running system never
// share one.
//
// Candidates are 1 ... 232, starting at 1 + pid % 232 and going up (wrapping): never 0, the services' default
// domain (a system started by hand with the default robot id), unless a scenario or --domain asks for it.
// A candidate is skipped when it is busy:
//   - reserved: a file DIR/softloop-domain-D.pid names a live process other than the caller (a run that chose
//     D and has not started its participants yet; removed when the run ends, ignored once its pid is dead);
//   - Fast DDS shared-memory port files of D are in /dev/shm (a live run's, or a crashed process's: reopening a
//     stale port segment can crash Fast DDS 2.9);
//   - the caller's probe says so (softloop-run: a short DDS discovery on D that sees any participant,
//     UDP-only ones included, `dds::participants_on_domain`).

#include <functional>
#include <set>
#include <string>

#include <sys/types.h>

namespace softloop::orchestrate {

inline constexpr unsigned kMaxDomain = 232;  // Fast DDS: 7400 + 250 d + 249 must stay a valid UDP port

// Domains that own a Fast DDS shared-memory port file among `shm_names` (entries of /dev/shm):
// port p = 7400 + 250 d + offset, file "fastrtps_port<p>" (and its _el / _mutex companions).
std::set<unsigned> domains_with_shm_ports(const std::set<std::string>& shm_names);

// The first candidate for `pid` that `busy` does not refuse. Throws std::runtime_error when every domain is busy.
unsigned pick_domain(pid_t pid, const std::function<bool(unsigned)>& busy);

// The reservation file of domain d in `dir`.
std::string reservation_path(unsigned d, const std::string& dir = "/tmp");

// The live process other than `self` that holds domain d's reservation, or 0 (none, or its holder is dead).
pid_t reserved_by_another(unsigned d, pid_t self, const std::string& dir = "/tmp");

// Writes d's reservation for `owner` (created exclusively; a stale one is replaced). False when another live
// process holds it (it won a race).
bool reserve_domain(unsigned d, pid_t owner, const std::string& dir = "/tmp");

// Removes d's reservation if `owner` holds it.
void release_domain(unsigned d, pid_t owner, const std::string& dir = "/tmp");

// pick_domain over every check above, and the reservation taken for `owner` (retried on a lost race).
// `probe` may be empty (no DDS check).
unsigned choose_and_reserve_domain(pid_t owner, const std::function<bool(unsigned)>& probe,
                                   const std::string& reservation_dir = "/tmp", const std::string& shm_dir = "/dev/shm");

}  // namespace softloop::orchestrate
