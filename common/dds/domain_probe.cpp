#include "dds/domain_probe.hpp"

#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "dds/qos.hpp"

namespace softloop::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;

namespace {

class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, ParticipantDiscoveryInfo&& info) override {
    if (info.status != ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    std::lock_guard<std::mutex> lock(mutex_);
    seen_ = true;
    cv_.notify_all();
  }
  bool wait(std::chrono::milliseconds listen) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, listen, [this] { return seen_; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool seen_ = false;
};

}  // namespace

bool participants_on_domain(unsigned domain, std::chrono::milliseconds listen) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  DiscoveryListener listener;
  fdds::DomainParticipantQos qos = default_participant_qos();
  qos.name("softloop-domain-probe");
  fdds::DomainParticipant* p = factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos, &listener,
                                                           fdds::StatusMask::none());
  if (p == nullptr) throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain));
  const bool seen = listener.wait(listen);
  p->set_listener(nullptr);
  factory->delete_participant(p);
  return seen;
}

}  // namespace softloop::dds
