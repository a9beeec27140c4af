#pragma once
// A Fast DDS discovery server that knows softloop's types: where softloop's participants find each other when
// multicast discovery cannot reach (the compose bridge network, hosts on different subnets).
//
// Clients: every softloop process started with ROS_DISCOVERY_SERVER=HOST:PORT. Fast DDS 2.9 turns a participant
// whose discovery protocol is the default SIMPLE into a CLIENT of the servers listed there, the i-th server of
// the list being expected with GUID prefix 44.53.<i>.5f.45.50.52.4f.53.49.4d.41 (ServerAttributes.h); hence
// server id 0 for a list of one. The clients then send their participant and endpoint announcements to the
// server only, and the server relays them: no multicast at all.
//
// Why not Fast DDS's own fast-discovery-server: a Fast DDS 2.9.1 participant builds a DynamicType from every
// complete TypeObject announced to it (PDP::check_and_notify_type_discovery). softloop's writers announce their
// topic type's TypeObject, and its nested types (RosterEntry, the enums) are resolved from the receiving
// process's own type registry; fast-discovery-server has none of softloop's types there, and dies of SIGSEGV
// (TypeObjectFactory::get_sequence_identifier) at the first softloop writer it learns of, leaving its clients
// without discovery. This server registers softloop's types before it starts.

#include <cstdint>
#include <memory>
#include <string>

namespace eprosima::fastdds::dds { class DomainParticipant; class DomainParticipantListener; }

namespace softloop::dds {

struct DiscoveryServerOptions {
  int server_id = 0;                 // [-] 0..255: the GUID prefix 44.53.<id>.5f.45.50.52.4f.53.49.4d.41
  std::string address = "0.0.0.0";   // IPv4 address (or host name) to listen on; 0.0.0.0 = every interface
  std::uint16_t port = 11811;        // [-] UDP port of the server's metatraffic
  int domain_id = 0;                 // [-] the clients' DDS domain
};

// The running server; entities deleted on destruction. Throws std::runtime_error on a bad id or address, or when
// Fast DDS cannot create the server (e.g. the port is taken).
class DiscoveryServer {
 public:
  explicit DiscoveryServer(const DiscoveryServerOptions& options);
  ~DiscoveryServer();
  DiscoveryServer(const DiscoveryServer&) = delete;
  DiscoveryServer& operator=(const DiscoveryServer&) = delete;

  // "44.53.00.5f.45.50.52.4f.53.49.4d.41"
  const std::string& guid_prefix() const { return guid_prefix_; }
  // "UDPv4:[0.0.0.0]:11811"
  const std::string& locator() const { return locator_; }

 private:
  std::unique_ptr<eprosima::fastdds::dds::DomainParticipantListener> listener_;  // logs the clients
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::string guid_prefix_;
  std::string locator_;
};

}  // namespace softloop::dds
