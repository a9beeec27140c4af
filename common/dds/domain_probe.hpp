#pragma once
// Is anyone on a DDS domain? A short discovery: a participant (UDPv4, the softloop default) joins domain d
// without creating any topic and listens for `listen` for any other participant's announcement. Every Fast
// DDS / RTPS participant that answers SPDP over UDP is seen, UDP-only ones included (the /dev/shm port files
// show only shared-memory users). softloop-run uses it to skip busy domains.

#include <chrono>

namespace softloop::dds {

// True when some other participant announced itself on `domain` within `listen`. Throws std::runtime_error
// when the probing participant cannot be created (e.g. no usable network interface).
bool participants_on_domain(unsigned domain, std::chrono::milliseconds listen = std::chrono::milliseconds(400));

}  // namespace softloop::dds
