#pragma once
// The receiving side of a participant: transport handlers push samples of one robot into it; the stepping
// thread waits on it. Shared by LockstepParticipant and ClockMaster.
// Never publish while holding `mutex`: a synchronous transport may deliver into this very inbox.

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <string>

#include "cosim/lockstep.hpp"
#include "cosim/peers.hpp"
#include "cosim/transport.hpp"

namespace softloop::cosim {

// A data sample as received: `n` is its place in the arrival order of its topic (0, 1, ...).
struct Received {
  std::uint64_t n = 0;
  Message message;
};

class Inbox {
 public:
  explicit Inbox(std::string robot_id) : robot_id_(std::move(robot_id)) {}

  // Routes `topics` of `transport` into this inbox, and the transport's liveliness events into `peers`. The
  // inbox must outlive the transport's close().
  void attach(Transport& transport, std::span<const Topic> topics);
  // Handler body: keeps samples of this robot, ignores the others.
  void receive(Message&& m);

  std::mutex mutex;
  std::condition_variable arrived;
  // everything below is guarded by `mutex`
  std::array<std::deque<Received>, kDataTopicCount> data;  // received, not yet taken, in arrival order
  TopicCounts received{};                                  // [-] cumulative, per data topic
  std::optional<Clock> clock;                              // the newest Clock
  AckTable acks;                                           // the newest StepAck per participant
  std::map<std::string, Status> statuses;                  // the newest Status per participant (its current process)
  Peers peers;                                             // who is alive, lost, back, duplicated
  // What the waiting thread waits for (set by wait_on while it waits): receive() wakes it only once this is
  // true, so a wait costs one wake-up however many samples arrive before it is over.
  std::function<bool()> awaited;

 private:
  std::string robot_id_;
};

enum class WaitEnd { ready, timeout, stop };

// Waits until `ready()` (called with inbox.mutex held, on this thread or a transport thread) is true, the wall-clock `deadline` passes, or
// `stop_requested()` (polled every 50 ms) is true; calls `heartbeat()` (without the lock) every `period`.
template <class Ready>
WaitEnd wait_on(Inbox& inbox, Ready&& ready, std::chrono::steady_clock::time_point deadline,
                std::chrono::milliseconds period, const std::function<void()>& heartbeat,
                const std::function<bool()>& stop_requested) {
  using std::chrono::steady_clock;
  auto next_beat = steady_clock::now() + period;
  while (true) {
    {
      std::unique_lock lock(inbox.mutex);
      const auto wake = std::min({deadline, next_beat, steady_clock::now() + std::chrono::milliseconds(50)});
      inbox.awaited = [&ready] { return ready(); };
      const bool is_ready = inbox.arrived.wait_until(lock, wake, ready);
      inbox.awaited = nullptr;
      if (is_ready) return WaitEnd::ready;
    }
    if (stop_requested && stop_requested()) return WaitEnd::stop;
    const auto now = steady_clock::now();
    if (now >= deadline) return WaitEnd::timeout;
    if (now >= next_beat) {
      if (heartbeat) heartbeat();
      next_beat = now + period;
    }
  }
}

}  // namespace softloop::cosim
