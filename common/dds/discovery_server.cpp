#include "dds/discovery_server.hpp"

#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <dds/softloopTypeObject.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>

#include "dds/qos.hpp"

namespace softloop::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// One log line per client that comes or goes (the server's only output while it runs).
class ClientLog : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    const char* what = nullptr;
    switch (info.status) {
      case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT: what = "joined"; break;
      case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT: what = "left"; break;
      case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT: what = "dropped (lease expired)"; break;
      default: return;
    }
    std::ostringstream prefix;
    prefix << info.info.m_guid.guidPrefix;
    spdlog::info("client {} ({}) {}", info.info.m_participantName.to_string(), prefix.str(), what);
  }
};

// IPv4 address or host name => the locator's address; throws when it resolves to no IPv4 address.
std::string ipv4_of(const std::string& address) {
  if (rtps::IPLocator::isIPv4(address)) return address;
  const auto resolved = rtps::IPLocator::resolveNameDNS(address);
  if (resolved.first.empty()) throw std::runtime_error("--address " + address + ": no IPv4 address for this name");
  return *resolved.first.begin();
}

}  // namespace

DiscoveryServer::DiscoveryServer(const DiscoveryServerOptions& options) : listener_(std::make_unique<ClientLog>()) {
  if (options.server_id < 0 || options.server_id > 255) {
    throw std::runtime_error("--server-id " + std::to_string(options.server_id) + ": must be in 0..255");
  }
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw std::runtime_error("--domain " + std::to_string(options.domain_id) + ": must be in 0..232");
  }
  // The nested types of softloop's TypeObjects must be in this process's registry before the first writer is
  // discovered (discovery_server.hpp): without them Fast DDS 2.9.1 crashes building the announced DynamicType.
  static std::once_flag types_once;
  std::call_once(types_once, [] { registersoftloopTypes(); });

  rtps::GuidPrefix_t prefix;
  if (!rtps::get_server_client_default_guidPrefix(options.server_id, prefix)) {
    throw std::runtime_error("--server-id " + std::to_string(options.server_id) + ": no default GUID prefix");
  }
  rtps::Locator_t locator;  // UDPv4 by default
  const std::string ip = ipv4_of(options.address);
  if (!rtps::IPLocator::setIPv4(locator, ip)) throw std::runtime_error("--address " + options.address + ": not IPv4");
  locator.port = options.port;

  // softloop's participant QoS (UDPv4 only, 0.5 s announcements), as a SERVER listening on `locator`.
  fdds::DomainParticipantQos qos = default_participant_qos();
  qos.name("softloop-discovery");
  qos.wire_protocol().prefix = prefix;
  auto& builtin = qos.wire_protocol().builtin;
  builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::SERVER;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(locator);
  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      options.domain_id, qos, listener_.get(), fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create the discovery server on " + rtps::IPLocator::to_string(locator) +
                             " (is the port taken?)");
  }
  std::ostringstream p;
  p << prefix;
  guid_prefix_ = p.str();
  locator_ = "UDPv4:[" + ip + "]:" + std::to_string(options.port);
}

DiscoveryServer::~DiscoveryServer() {
  if (participant_ == nullptr) return;
  participant_->set_listener(nullptr);
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace softloop::dds
