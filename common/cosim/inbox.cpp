#include "cosim/inbox.hpp"

namespace softloop::cosim {

void Inbox::attach(Transport& transport, std::span<const Topic> topics) {
  transport.on_peer_lost([this](const Transport::PeerLost& p) {
    if (p.robot_id != robot_id_) return;
    bool wake = true;
    {
      std::lock_guard lock(mutex);
      peers.on_lost(p, std::chrono::steady_clock::now());
      wake = !awaited || awaited();
    }
    if (wake) arrived.notify_all();
  });
  for (const Topic t : topics) {
    transport.subscribe(t, [this](Message&& m) { receive(std::move(m)); });
  }
}

void Inbox::receive(Message&& m) {
  if (robot_id_of(m) != robot_id_) return;
  bool wake = true;
  {
    std::lock_guard lock(mutex);
    const auto topic = topic_of(m);
    switch (topic) {
      case Topic::clock: {
        auto& c = std::get<Clock>(m);
        if (!clock || c.step >= clock->step) clock = std::move(c);
        break;
      }
      case Topic::step_ack: {
        auto& a = std::get<StepAck>(m);
        auto it = acks.find(a.participant);
        if (it == acks.end() || a.step >= it->second.step) acks[a.participant] = std::move(a);
        break;
      }
      case Topic::status: {
        auto& s = std::get<Status>(m);
        if (peers.on_status(s, std::chrono::steady_clock::now())) statuses[s.participant] = std::move(s);
        break;
      }
      default: {
        const auto x = static_cast<std::size_t>(topic);
        data[x].push_back({received[x]++, std::move(m)});
      }
    }
    wake = !awaited || awaited();
  }
  if (wake) arrived.notify_all();
}

}  // namespace softloop::cosim
