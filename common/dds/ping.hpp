#pragma once
// The transport floor: the one-way latency of a lockstep hop, measured by ping-pong between two processes over
// the Transport as the lockstep uses it (same QoS; each side waits on its Inbox in its own thread and answers
// from there). The pinger publishes Clock(k); the echo answers StepAck(k); one way = round trip / 2.
// Both sides use the robot id "ping", which no softloop process serves, so a run on the same domain ignores them;
// with DomainOptions::robot_filter set (to any robot) their readers filter on "ping", as a service's readers
// filter on its robot, and without it they do not filter.

#include <functional>

#include "dds/dds_transport.hpp"

namespace softloop::dds {

struct PingResult {
  int round_trips = 0;          // [-] measured (after the warm-up)
  double one_way_p50_us = 0;    // [us]
  double one_way_p99_us = 0;    // [us]
};

// The echo side: answers every Clock(k) until it answered k = count, stop_requested() is true, or no ping
// came for 30 s. Returns 0 when it answered them all.
int run_echo(const DomainOptions& domain, int count, const std::function<bool()>& stop_requested);

// `count` round trips (plus 50 not counted while discovery settles) with an echo on the domain.
// Throws std::runtime_error when the echo does not answer within 30 s (the first) or 5 s.
PingResult ping(const DomainOptions& domain, int count);

}  // namespace softloop::dds
