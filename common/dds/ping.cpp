#include "dds/ping.hpp"

#include <chrono>
#include <stdexcept>
#include <vector>

#include "app/percentiles.hpp"
#include "cosim/inbox.hpp"

namespace softloop::dds {

namespace {
using std::chrono::steady_clock;
constexpr const char* kRobot = "ping";

// The ping's samples carry their own robot id: where the caller's readers filter on a robot (the services'
// --robot-id), the ping's filter on that id instead; an unfiltered caller pings unfiltered.
DomainOptions own_robot(DomainOptions domain) {
  if (!domain.robot_filter.empty()) domain.robot_filter = kRobot;
  return domain;
}
constexpr int kWarmup = 50;
}  // namespace

int run_echo(const DomainOptions& domain, int count, const std::function<bool()>& stop_requested) {
  auto t = make_transport(own_robot(domain));
  cosim::Inbox inbox(kRobot);
  t->advertise(cosim::Topic::step_ack);
  const cosim::Topic subs[] = {cosim::Topic::clock};
  inbox.attach(*t, subs);
  const auto last = static_cast<std::uint64_t>(count + kWarmup);
  std::uint64_t next = 0;
  int code = 1;
  while (true) {
    const auto end = cosim::wait_on(inbox, [&] { return inbox.clock && inbox.clock->step >= next; },
                                    steady_clock::now() + std::chrono::seconds(30), std::chrono::seconds(1), nullptr,
                                    stop_requested);
    if (end != cosim::WaitEnd::ready) break;
    cosim::StepAck a;
    a.robot_id = kRobot;
    a.participant = "echo";
    {
      std::lock_guard lock(inbox.mutex);
      a.step = inbox.clock->step;
    }
    t->publish(cosim::Message(a));
    if (a.step >= last) {
      code = 0;
      break;
    }
    next = a.step + 1;
  }
  t->flush(std::chrono::milliseconds(500));
  t->close();
  return code;
}

PingResult ping(const DomainOptions& domain, int count) {
  auto t = make_transport(own_robot(domain));
  cosim::Inbox inbox(kRobot);
  t->advertise(cosim::Topic::clock);
  const cosim::Topic subs[] = {cosim::Topic::step_ack};
  inbox.attach(*t, subs);
  std::vector<double> one_way_us;
  for (int k = 0; k <= count + kWarmup; ++k) {
    cosim::Clock c;
    c.robot_id = kRobot;
    c.step = static_cast<std::uint64_t>(k);
    const auto t0 = steady_clock::now();
    t->publish(cosim::Message(c));
    const auto answered = [&] {
      const auto it = inbox.acks.find("echo");
      return it != inbox.acks.end() && it->second.step >= c.step;
    };
    // until the echo has matched, the first ping is repeated every 100 ms
    const auto end = cosim::wait_on(inbox, answered, steady_clock::now() + std::chrono::seconds(k == 0 ? 30 : 5),
                                    std::chrono::milliseconds(100),
                                    k == 0 ? std::function<void()>([&] { t->publish(cosim::Message(c)); }) : nullptr,
                                    nullptr);
    if (end != cosim::WaitEnd::ready) {
      t->close();
      throw std::runtime_error("ping " + std::to_string(k) + " on domain " + std::to_string(domain.domain_id) +
                               ": no answer from the echo within " + (k == 0 ? "30 s" : "5 s"));
    }
    const double rtt_us = std::chrono::duration<double, std::micro>(steady_clock::now() - t0).count();
    if (k > kWarmup) one_way_us.push_back(rtt_us / 2);
  }
  t->flush(std::chrono::milliseconds(500));
  t->close();
  const app::Percentiles p = app::percentiles(std::move(one_way_us));
  return {static_cast<int>(p.count), p.p50, p.p99};
}

}  // namespace softloop::dds
