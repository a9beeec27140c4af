#include "cosim/in_memory_bus.hpp"

#include <algorithm>
#include <array>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

namespace softloop::cosim {

struct InMemoryBus::Impl {
  struct Endpoint {
    std::string name;
    bool closed = false;
    std::array<bool, kTopicCount> advertised{};
    std::array<Transport::Handler, kTopicCount> handlers;
    std::deque<Message> outgoing;  // shuffle mode: published, not yet delivered
    Transport::LostHandler lost_handler;
    std::vector<Transport::PeerLost> announced;  // the participants it published a Status for
  };

  std::mutex mutex;  // guards everything below; handlers run with it held (they must not publish)
  std::condition_variable changed;
  std::vector<std::shared_ptr<Endpoint>> endpoints;
  // every sample ever published, with its publisher, for late joiners (a lost publisher's are forgotten)
  std::array<std::vector<std::pair<const Endpoint*, Message>>, kTopicCount> history;
  std::optional<std::mt19937_64> shuffle;
  bool stopping = false;
  std::thread deliverer;

  // Requires `mutex`.
  void deliver(const Message& m, const Endpoint* from) {
    const auto topic = static_cast<std::size_t>(topic_of(m));
    history[topic].emplace_back(from, m);
    for (const auto& ep : endpoints) {
      if (!ep->closed && ep->handlers[topic]) ep->handlers[topic](Message(m));
    }
  }

  // Shuffle mode: deliver the head of a randomly chosen publisher's queue, after a random pause.
  void run_deliverer() {
    std::unique_lock lock(mutex);
    while (true) {
      std::vector<Endpoint*> ready;
      for (const auto& ep : endpoints) {
        if (!ep->outgoing.empty()) ready.push_back(ep.get());
      }
      if (ready.empty()) {
        if (stopping) return;
        changed.wait(lock);
        continue;
      }
      Endpoint* from = ready[(*shuffle)() % ready.size()];
      const auto pause = std::chrono::microseconds((*shuffle)() % 40);
      Message m = std::move(from->outgoing.front());
      from->outgoing.pop_front();
      deliver(m, from);
      changed.notify_all();
      lock.unlock();
      std::this_thread::sleep_for(pause);
      lock.lock();
    }
  }
};

namespace {

class InMemoryTransport final : public Transport {
 public:
  InMemoryTransport(std::shared_ptr<InMemoryBus::Impl> bus, std::shared_ptr<InMemoryBus::Impl::Endpoint> ep)
      : bus_(std::move(bus)), ep_(std::move(ep)) {}
  ~InMemoryTransport() override { close(); }

  void advertise(Topic topic) override {
    std::lock_guard lock(bus_->mutex);
    ep_->advertised[static_cast<std::size_t>(topic)] = true;
  }

  void subscribe(Topic topic, Handler handler) override {
    std::lock_guard lock(bus_->mutex);
    const auto i = static_cast<std::size_t>(topic);
    if (ep_->handlers[i]) throw std::logic_error(ep_->name + ": subscribed twice to " + std::string(topic_name(topic)));
    ep_->handlers[i] = std::move(handler);
    for (const auto& [from, m] : bus_->history[i]) ep_->handlers[i](Message(m));
  }

  void unsubscribe(Topic topic) override {
    std::lock_guard lock(bus_->mutex);
    ep_->handlers[static_cast<std::size_t>(topic)] = nullptr;
  }

  void publish(const Message& message) override {
    std::lock_guard lock(bus_->mutex);
    if (ep_->closed) throw std::runtime_error(ep_->name + ": publish after close");
    if (!ep_->advertised[message.index()]) {
      throw std::logic_error(ep_->name + ": publish on " + std::string(topic_name(topic_of(message))) +
                             " without advertise()");
    }
    if (const auto* st = std::get_if<Status>(&message)) {
      auto& a = ep_->announced;
      const auto same = [&](const PeerLost& p) { return p.robot_id == st->robot_id && p.participant == st->participant; };
      if (auto it = std::find_if(a.begin(), a.end(), same); it != a.end()) {
        it->instance = st->instance;
      } else {
        a.push_back({st->robot_id, st->participant, st->instance, false});
      }
    }
    if (bus_->shuffle) {
      ep_->outgoing.push_back(message);
      bus_->changed.notify_all();
    } else {
      bus_->deliver(message, ep_.get());
    }
  }

  bool flush(std::chrono::milliseconds timeout) override {
    std::unique_lock lock(bus_->mutex);
    return bus_->changed.wait_for(lock, timeout, [&] { return ep_->outgoing.empty(); });
  }

  void on_peer_lost(LostHandler handler) override {
    std::lock_guard lock(bus_->mutex);
    ep_->lost_handler = std::move(handler);
  }

  void close() override {
    std::unique_lock lock(bus_->mutex);
    if (ep_->closed) return;
    bus_->changed.wait_for(lock, std::chrono::seconds(5), [&] { return ep_->outgoing.empty(); });
    ep_->closed = true;
    for (auto& h : ep_->handlers) h = nullptr;
    ep_->lost_handler = nullptr;
    std::erase(bus_->endpoints, ep_);
  }

 private:
  std::shared_ptr<InMemoryBus::Impl> bus_;
  std::shared_ptr<InMemoryBus::Impl::Endpoint> ep_;
};

}  // namespace

InMemoryBus::InMemoryBus(std::optional<std::uint64_t> shuffle_seed) : impl_(std::make_shared<Impl>()) {
  if (shuffle_seed) {
    impl_->shuffle.emplace(*shuffle_seed);
    impl_->deliverer = std::thread([impl = impl_.get()] { impl->run_deliverer(); });
  }
}

InMemoryBus::~InMemoryBus() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
    impl_->changed.notify_all();
  }
  if (impl_->deliverer.joinable()) impl_->deliverer.join();
}

void InMemoryBus::lose(const std::string& name) {
  std::lock_guard lock(impl_->mutex);
  const auto it = std::find_if(impl_->endpoints.begin(), impl_->endpoints.end(),
                               [&](const auto& ep) { return ep->name == name; });
  if (it == impl_->endpoints.end()) throw std::logic_error("InMemoryBus::lose: no endpoint " + name);
  const std::shared_ptr<Impl::Endpoint> gone = *it;
  gone->closed = true;
  gone->outgoing.clear();
  for (auto& h : gone->handlers) h = nullptr;
  gone->lost_handler = nullptr;
  impl_->endpoints.erase(it);
  for (auto& h : impl_->history) std::erase_if(h, [&](const auto& e) { return e.first == gone.get(); });
  for (const auto& ep : impl_->endpoints) {
    if (!ep->lost_handler) continue;
    for (const auto& p : gone->announced) ep->lost_handler(p);
  }
  impl_->changed.notify_all();
}

std::unique_ptr<Transport> InMemoryBus::connect(const std::string& name) {
  auto ep = std::make_shared<Impl::Endpoint>();
  ep->name = name;
  std::lock_guard lock(impl_->mutex);
  impl_->endpoints.push_back(ep);
  return std::make_unique<InMemoryTransport>(impl_, std::move(ep));
}

}  // namespace softloop::cosim
