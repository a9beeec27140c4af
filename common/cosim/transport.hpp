#pragma once
// The message transport the co-simulation runs over: Fast DDS in the services (common/dds), an in-memory bus
// in tests (cosim/in_memory_bus.hpp). One Transport belongs to one participant (one process or one thread).
//
// Call order: advertise()/subscribe() for every topic first, then publish() from one thread at a time;
// handlers run on transport threads until close() returns, and never after. close() is idempotent and the
// destructor calls it.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "cosim/messages.hpp"

namespace softloop::cosim {

class Transport {
 public:
  // Receives one sample, on a transport thread. Must not throw and must not call publish().
  using Handler = std::function<void(Message&&)>;

  virtual ~Transport() = default;

  // Creates the writer of `topic`. Throws std::runtime_error if the transport cannot.
  virtual void advertise(Topic topic) = 0;
  // Delivers every sample of `topic` (every robot's) to `handler`. One handler per topic.
  virtual void subscribe(Topic topic, Handler handler) = 0;
  // Stops the deliveries of `topic` (its reader is deleted: its writers stop sending to it); once it returns, the
  // handler does not run again. Nothing if not subscribed.
  virtual void unsubscribe(Topic topic) = 0;
  // Sends one sample on the topic of its type (advertised before). Throws std::runtime_error on failure.
  virtual void publish(const Message& message) = 0;
  // Waits up to `timeout` until every matched reader has acknowledged what was published; false on timeout.
  virtual bool flush(std::chrono::milliseconds timeout) = 0;
  // Stops every delivery and releases the transport's resources.
  virtual void close() = 0;

  // Liveliness. The process behind Status samples this transport delivered is gone: its liveliness lease
  // expired (killed, or hung in the DDS layer) or it left the domain. `instance` is Status.instance of its
  // last sample. Call before subscribe(Topic::status); runs on a transport thread; must not throw or publish.
  struct PeerLost {
    std::string robot_id;
    std::string participant;
    std::uint64_t instance = 0;
    bool left = false;  // true: it left (its endpoints were removed); false: its lease expired
  };
  using LostHandler = std::function<void(const PeerLost&)>;
  // Default: the transport cannot tell (no events).
  virtual void on_peer_lost(LostHandler handler) { (void)handler; }

  // Wall time after its creation by which this transport has received what the processes already running
  // publish (their TRANSIENT_LOCAL Status): a participant looks that long for a duplicate of itself before it
  // takes part in a run. 0: everything is there at once (in-memory bus).
  virtual std::chrono::milliseconds discovery_time() const { return std::chrono::milliseconds(0); }

  // Real time: a sample of `topic` is due every `period` of wall time (DDS deadline QoS: offered by this
  // transport's writer of the topic, requested by its reader, whichever it has). Default: no deadline.
  virtual void set_deadline(Topic topic, std::chrono::nanoseconds period) { (void)topic; (void)period; }
  // [-] deadlines missed so far, offered (writers) plus requested (readers); 0 without deadlines.
  virtual std::uint64_t deadline_misses() const { return 0; }
  // The run is over and its periodic streams stop: deadlines missed from now on are neither counted nor logged.
  virtual void end_deadlines() {}
};

}  // namespace softloop::cosim
