#pragma once
// The DDS side of softloop-topic and softloop-record: one DomainParticipant that learns the domain from
// discovery alone (every writer and reader, its topic, type name and QoS; the DynamicType built from the
// TypeObject a writer announces), and generic readers that take each sample's serialized bytes (RawType) with
// their writer GUID, sequence number and timestamps. Nothing here is compiled for a particular topic type.
// Participant: UDPv4 only (as every softloop service, common/dds/qos.hpp). Callbacks run on Fast DDS threads;
// a sample callback must not block for long. close() (and the destructor) deletes every entity.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fastrtps/types/DynamicTypePtr.h>
#include <proto/introspect.pb.h>

#include "introspect/reader_qos.hpp"

namespace softloop::introspect {

struct Endpoint {
  bool writer = true;
  std::string guid;
  std::string topic;
  std::string type_name;
  bool keyed = false;
  WriterQos qos;                       // reliability, durability, partitions (readers: what they request)
  std::uint32_t max_serialized = 0;    // [B] writers: the type's announced maximum
  bool has_type_object = false;        // the endpoint announced a TypeObject
};

struct Received {
  // topic and writer GUID are shared between the samples of a reader (no copy of the text per sample)
  std::shared_ptr<const std::string> topic;
  std::vector<std::uint8_t> bytes;     // serialized payload, encapsulation header included
  std::shared_ptr<const std::string> writer_guid;
  std::int64_t sequence = 0;           // [-] the writer's RTPS sequence number, from 1
  std::int64_t source_ns = 0;          // [ns] source timestamp (writer's clock, Unix epoch)
  std::int64_t reception_ns = 0;       // [ns] reception timestamp (this host)
};

struct Subscription {
  std::string topic;
  std::string type_name;
  TypeDescription type;
  ReaderChoice qos;
};

class Observer {
 public:
  using OnSample = std::function<void(Received&&)>;

  // `security_dir`: a DDS Security identity folder (security/security.hpp), empty: unsecured. Throws
  // std::runtime_error naming the domain (or the security folder) when no participant can be created.
  Observer(int domain_id, const std::string& participant_name, const std::string& security_dir = {});
  ~Observer();
  Observer(const Observer&) = delete;
  Observer& operator=(const Observer&) = delete;

  // Every endpoint alive on the domain except this participant's own.
  std::vector<Endpoint> endpoints() const;
  // The discovered type of `type_name`, if a writer or reader announced its TypeObject.
  std::optional<TypeDescription> type(const std::string& type_name) const;
  eprosima::fastrtps::types::DynamicType_ptr dynamic_type(const std::string& type_name) const;

  // Creates a reader of `topic` once a writer (or, before any writer, a reader) and the type are known (QoS from
  // choose_reader_qos, or choose_reader_qos_from_readers; `live`: then live_only, for a rate measurement). Returns
  // nothing when they are not known yet; throws std::runtime_error when Fast DDS refuses the reader. on_sample
  // runs on Fast DDS threads until close(): what it uses must live until then.
  std::optional<Subscription> subscribe(const std::string& topic, OnSample on_sample, bool live = false);

  std::uint64_t incompatible_qos() const;  // requested-incompatible-QoS events of our readers
  std::uint64_t matched_writers() const;   // writers our readers are matched with now
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Nanoseconds of a Fast DDS Time_t.
std::int64_t to_ns(std::int32_t seconds, std::uint32_t nanosec);

}  // namespace softloop::introspect
