#pragma once
// Who a participant is, beyond its name: the host, process id, a random instance id and the wall-clock start
// time it sends in every Status. Two Status of one (robot id, name) with different instance ids come from two
// processes: a duplicate while both live, a restart once the first was lost (cosim/peers.hpp).

#include <cstdint>
#include <string>

#include "cosim/messages.hpp"

namespace softloop::cosim {

struct Identity {
  std::string host;             // [-] gethostname()
  std::uint32_t pid = 0;        // [-] getpid()
  std::uint64_t instance = 0;   // [-] random, from std::random_device
  std::int64_t started_ns = 0;  // [ns] system clock, Unix epoch
};

// The identity of a participant starting now in this process.
Identity new_identity();
// Copies `id` into the identity fields of `status`.
void stamp(Status& status, const Identity& id);
// The Status a participant knows itself by (for the peer tracker): its robot, its name and `id`.
Status self_status(const std::string& robot_id, const std::string& name, const Identity& id);
// "pid 4711 on host lab3, started 20:14:03.120 UTC"
std::string describe(const Status& status);
// Of two processes with one name, the one that stays: the earlier start, ties broken by host, pid, instance.
bool starts_before(const Status& a, const Status& b);

}  // namespace softloop::cosim
