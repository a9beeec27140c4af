#pragma once
// Peers: what one participant knows of the processes behind the other names of its robot, from their Status
// and the transport's liveliness (Transport::on_peer_lost). Guarded by the owner's Inbox::mutex.
//
// Per name there is one current process (the first Status seen; Inbox::statuses holds its newest one).
//   - a Status of another instance while the current one lives: a duplicate (two processes with one name);
//   - a Status of another instance after the current one was lost or ended: a restart (event `back`), the new
//     instance becomes current;
//   - the current instance's liveliness lost: event `lost`; its Status stopped / failed: event `ended`.
// For the owner's own name, another live instance is a rival: the one that started later refuses itself
// (refusal()), the older one stays (cosim/identity.hpp starts_before).

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cosim/identity.hpp"
#include "cosim/messages.hpp"
#include "cosim/transport.hpp"

namespace softloop::cosim {

struct PeerEvent {
  enum class Kind { lost, left, ended, back, duplicate };
  Kind kind = Kind::lost;
  std::string name;
  Status status;                          // the Status it concerns (lost/left/ended: the last one of the process)
  std::optional<Status> previous;         // back: the lost process; duplicate: the current one
  std::chrono::steady_clock::time_point when{};
};

// "controller (pid 4711 on host lab3, started ...) lost: no liveliness within the lease"
std::string describe(const PeerEvent& e);

class Peers {
 public:
  // `self`: this participant's own Status identity fields (name, instance, start) for rival detection.
  void set_self(const Status& self) { self_ = self; }

  // A Status of this robot arrived. Returns true if it comes from the current process of its name (the
  // caller then keeps it as that name's newest Status).
  bool on_status(const Status& s, std::chrono::steady_clock::time_point now);
  void on_lost(const Transport::PeerLost& p, std::chrono::steady_clock::time_point now);

  // Events since the last call, oldest first.
  std::vector<PeerEvent> take_events();
  // Why the current process of `name` is gone (lost or ended, not back), or nothing.
  std::optional<std::string> down_reason(const std::string& name) const {
    const auto it = down_.find(name);
    return it == down_.end() ? std::nullopt : std::optional<std::string>(it->second);
  }
  // Set when another live process carries this participant's own name and started before it: why it must go.
  std::optional<std::string> refusal() const;
  // Other live processes with this participant's own name that started after it (they refuse themselves).
  std::vector<Status> younger_rivals() const;

 private:
  void push(PeerEvent::Kind kind, const Status& s, std::optional<Status> previous,
            std::chrono::steady_clock::time_point now);

  std::optional<Status> self_;
  std::map<std::string, Status> current_;                         // name -> its current process' newest Status
  std::map<std::string, std::string> down_;                        // names whose current process is gone => why
  std::map<std::string, std::map<std::uint64_t, Status>> others_;  // name -> live duplicates (and rivals)
  std::vector<PeerEvent> events_;
};

}  // namespace softloop::cosim
