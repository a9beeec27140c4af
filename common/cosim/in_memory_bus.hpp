#pragma once
// An in-process message bus with the delivery guarantees the lockstep protocol relies on from DDS
// (reliable, in order per writer, late joiners receive what was published before they subscribed, like
// TRANSIENT_LOCAL durability), for unit and integration tests without DDS.
//
// With a shuffle seed, every sample is delivered by a bus thread after a pseudo-random delay (in order per
// publisher, interleaved at random across publishers), so that tests can show that the outcome does not
// depend on arrival order; without one, publish() delivers synchronously.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "cosim/transport.hpp"

namespace softloop::cosim {

class InMemoryBus {
 public:
  explicit InMemoryBus(std::optional<std::uint64_t> shuffle_seed = std::nullopt);
  ~InMemoryBus();
  InMemoryBus(const InMemoryBus&) = delete;
  InMemoryBus& operator=(const InMemoryBus&) = delete;

  // A new endpoint; `name` labels it in errors and names it for lose(). The bus must outlive it.
  std::unique_ptr<Transport> connect(const std::string& name);
  // As if the process behind the endpoint `name` were killed: it is cut off (nothing it publishes is delivered
  // any more, publish() throws) and every other endpoint's Transport::on_peer_lost handler learns of each
  // participant it had published a Status for (left = false: a lease expired).
  void lose(const std::string& name);

  struct Impl;
 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace softloop::cosim
