#include "introspect/observer.hpp"

#include <atomic>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/TypeObjectFactory.h>

#include "dds/qos.hpp"
#include "introspect/raw_type.hpp"
#include "security/security.hpp"
#include "introspect/type_description.hpp"

namespace softloop::introspect {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
namespace t = eprosima::fastrtps::types;
using eprosima::fastrtps::types::ReturnCode_t;

std::int64_t to_ns(std::int32_t seconds, std::uint32_t nanosec) {
  return static_cast<std::int64_t>(seconds) * 1'000'000'000 + static_cast<std::int64_t>(nanosec);
}

namespace {

std::string text(const rtps::GUID_t& g) {
  std::ostringstream s;
  s << g;
  return s.str();
}

Durability durability_of(fdds::DurabilityQosPolicyKind k) {
  switch (k) {
    case fdds::TRANSIENT_LOCAL_DURABILITY_QOS: return Durability::transient_local;
    case fdds::TRANSIENT_DURABILITY_QOS: return Durability::transient;
    case fdds::PERSISTENT_DURABILITY_QOS: return Durability::persistent;
    default: return Durability::volatile_;
  }
}

}  // namespace

struct Observer::Impl : fdds::DomainParticipantListener {
  struct Reader : fdds::DataReaderListener {
    Reader(Impl& owner, std::string topic, OnSample on_sample)
        : owner(owner), topic(std::make_shared<const std::string>(std::move(topic))), on_sample(std::move(on_sample)) {}
    void on_data_available(fdds::DataReader* reader) override {
      RawSample sample;
      fdds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        Received r;
        r.topic = topic;
        r.bytes = std::move(sample.bytes);
        const rtps::GUID_t& g = info.sample_identity.writer_guid();
        if (g != last_guid) {  // formatting a GUID costs more than the rest of a sample; writers rarely alternate
          last_guid = g;
          last_guid_text = std::make_shared<const std::string>(text(g));
        }
        r.writer_guid = last_guid_text;
        r.sequence = static_cast<std::int64_t>(info.sample_identity.sequence_number().to64long());
        r.source_ns = to_ns(info.source_timestamp.seconds(), info.source_timestamp.nanosec());
        r.reception_ns = to_ns(info.reception_timestamp.seconds(), info.reception_timestamp.nanosec());
        on_sample(std::move(r));
        sample.bytes.clear();
      }
    }
    void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus&) override {
      ++owner.incompatible;
    }
    void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
      owner.matched += s.current_count_change;
    }
    Impl& owner;
    rtps::GUID_t last_guid;
    std::shared_ptr<const std::string> last_guid_text;
    std::shared_ptr<const std::string> topic;
    OnSample on_sample;
    fdds::Subscriber* subscriber = nullptr;
    fdds::DataReader* reader = nullptr;
  };

  mutable std::mutex mutex;
  fdds::DomainParticipant* participant = nullptr;
  std::map<std::string, Endpoint> endpoints;                 // by GUID
  std::map<std::string, t::DynamicType_ptr> dynamic_types;   // by type name
  std::map<std::string, TypeDescription> types;
  std::map<std::string, std::string> type_errors;
  std::map<std::string, fdds::Topic*> topics;
  std::vector<std::unique_ptr<Reader>> readers;
  std::atomic<std::uint64_t> incompatible{0};
  std::atomic<std::int64_t> matched{0};

  bool own(const rtps::GUID_t& g) const { return participant && g.guidPrefix == participant->guid().guidPrefix; }

  // Requires mutex.
  void learn_type(const std::string& name, t::DynamicType_ptr type) {
    if (!type || dynamic_types.count(name)) return;
    try {
      types[name] = describe(type);
      dynamic_types[name] = type;
    } catch (const std::exception& e) {
      type_errors[name] = e.what();
    }
  }

  template <class ProxyData>
  void endpoint(bool writer, const ProxyData& d, bool removed) {
    if (own(d.guid())) return;
    std::lock_guard lock(mutex);
    const std::string guid = text(d.guid());
    if (removed) {
      endpoints.erase(guid);
      return;
    }
    Endpoint e;
    e.writer = writer;
    e.guid = guid;
    e.topic = d.topicName().to_string();
    e.type_name = d.typeName().to_string();
    e.keyed = d.topicKind() == rtps::WITH_KEY;
    e.qos.guid = guid;
    e.qos.reliable = d.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
    e.qos.durability = durability_of(d.m_qos.m_durability.kind);
    e.qos.partitions = d.m_qos.m_partition.names();
    e.has_type_object = d.has_type();
    if constexpr (std::is_same_v<ProxyData, rtps::WriterProxyData>) e.max_serialized = d.typeMaxSerialized();
    endpoints[guid] = e;
    // The TypeObject of a type this participant already knows a name for is not handed to on_type_discovery
    // again; build it here (the same call Fast DDS makes).
    if (d.has_type() && !dynamic_types.count(e.type_name) && d.type().m_type_object._d() == t::EK_COMPLETE) {
      learn_type(e.type_name, t::TypeObjectFactory::get_instance()->build_dynamic_type(
                                  e.type_name, d.has_type_id() ? &d.type_id().m_type_identifier : nullptr,
                                  &d.type().m_type_object));
    }
  }

  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    endpoint(true, info.info, info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER);
  }
  void on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    endpoint(false, info.info, info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER);
  }
  void on_type_discovery(fdds::DomainParticipant*, const rtps::SampleIdentity&, const eprosima::fastrtps::string_255&,
                         const t::TypeIdentifier*, const t::TypeObject*, t::DynamicType_ptr type) override {
    if (!type) return;
    std::lock_guard lock(mutex);
    learn_type(type->get_name(), type);
  }
};

Observer::Observer(int domain_id, const std::string& name, const std::string& security_dir)
    : impl_(std::make_unique<Impl>()) {
  if (domain_id < 0 || domain_id > 232) throw std::runtime_error("--domain = " + std::to_string(domain_id) + ": must be in 0..232");
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos q = factory->get_default_participant_qos();
  q.name(name);
  q.transport().use_builtin_transports = false;
  q.transport().user_transports.push_back(dds::udp_transport());
  if (!security_dir.empty()) security::enable(security_dir, q);
  fdds::StatusMask mask = fdds::StatusMask::none();  // data and matching go to the readers' own listeners
  impl_->participant = factory->create_participant(domain_id, q, impl_.get(), mask);
  if (!impl_->participant) {
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain_id) +
                             (security_dir.empty() ? std::string()
                                                   : " (DDS Security refused the identity in " + security_dir + ")"));
  }
}

Observer::~Observer() { close(); }

void Observer::close() {
  if (!impl_->participant) return;
  std::vector<fdds::DataReader*> readers;
  {
    std::lock_guard lock(impl_->mutex);
    for (auto& r : impl_->readers) readers.push_back(r->reader);
  }
  for (auto* r : readers) r->set_listener(nullptr);
  impl_->participant->set_listener(nullptr);
  impl_->participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
  impl_->participant = nullptr;
}

std::vector<Endpoint> Observer::endpoints() const {
  std::lock_guard lock(impl_->mutex);
  std::vector<Endpoint> out;
  for (const auto& [g, e] : impl_->endpoints) out.push_back(e);
  return out;
}

std::optional<TypeDescription> Observer::type(const std::string& type_name) const {
  std::lock_guard lock(impl_->mutex);
  const auto it = impl_->types.find(type_name);
  if (it == impl_->types.end()) {
    const auto e = impl_->type_errors.find(type_name);
    if (e != impl_->type_errors.end()) throw std::runtime_error("type " + type_name + ": " + e->second);
    return std::nullopt;
  }
  return it->second;
}

t::DynamicType_ptr Observer::dynamic_type(const std::string& type_name) const {
  std::lock_guard lock(impl_->mutex);
  const auto it = impl_->dynamic_types.find(type_name);
  return it == impl_->dynamic_types.end() ? t::DynamicType_ptr(nullptr) : it->second;
}

std::optional<Subscription> Observer::subscribe(const std::string& topic, OnSample on_sample, bool live) {
  // What discovery knows, under the lock; the entities are created without it: Fast DDS calls the discovery
  // listener (which takes the lock) with its own discovery mutex held, and creating a reader takes that mutex.
  std::optional<Subscription> found;
  Endpoint first;
  t::DynamicType_ptr dynamic;
  {
    std::lock_guard lock(impl_->mutex);
    std::vector<WriterQos> writers, readers;
    const Endpoint* first_reader = nullptr;
    for (const auto& [g, e] : impl_->endpoints) {
      if (e.topic != topic) continue;
      if (e.writer && writers.empty()) first = e;
      if (!e.writer && !first_reader) first_reader = &e;
      (e.writer ? writers : readers).push_back(e.qos);
    }
    if (writers.empty() && !first_reader) return std::nullopt;
    if (writers.empty()) first = *first_reader;
    const auto type = impl_->types.find(first.type_name);
    if (type == impl_->types.end()) {
      const auto err = impl_->type_errors.find(first.type_name);
      if (err != impl_->type_errors.end()) throw std::runtime_error("topic " + topic + ": " + err->second);
      return std::nullopt;
    }
    ReaderChoice qos = writers.empty() ? choose_reader_qos_from_readers(readers) : choose_reader_qos(writers);
    found = Subscription{topic, first.type_name, type->second, live ? live_only(std::move(qos)) : std::move(qos)};
    dynamic = impl_->dynamic_types[first.type_name];
  }
  const Subscription& s = *found;
  // a discovered type too large to decode is refused here, before a reader or a DynamicData is made of it
  check_array_elements(s.type);
  check_sequence_elements(s.type);

  fdds::DomainParticipant* p = impl_->participant;
  fdds::Topic*& dds_topic = impl_->topics[topic];  // only this thread touches topics
  if (!dds_topic) {
    fdds::TypeSupport ts(new RawType(first.type_name, first.keyed, first.max_serialized, dynamic));
    if (ts.register_type(p) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("topic " + topic + ": cannot register type " + first.type_name);
    }
    dds_topic = p->create_topic(topic, first.type_name, fdds::TOPIC_QOS_DEFAULT);
    if (!dds_topic) throw std::runtime_error("cannot create the DDS topic " + topic);
  }
  fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
  for (const auto& part : s.qos.partitions) sq.partition().push_back(part.c_str());
  auto reader = std::make_unique<Impl::Reader>(*impl_, topic, std::move(on_sample));
  reader->subscriber = p->create_subscriber(sq);
  if (!reader->subscriber) throw std::runtime_error("topic " + topic + ": cannot create a subscriber");
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = s.qos.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  rq.durability().kind = s.qos.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  rq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  // keep-all: a writer blocks (reliable) rather than lose a sample this reader has not taken yet; room for
  // 64 instances (robots, participants) of 4096 untaken samples each
  rq.resource_limits().max_instances = 64;
  rq.resource_limits().max_samples_per_instance = 4096;
  rq.resource_limits().max_samples = 64 * 4096;
  rq.resource_limits().allocated_samples = 256;
  rq.data_sharing().off();
  // each payload sized to its sample as it arrives: the default preallocates allocated_samples payloads of the
  // type's announced maximum, ~30 ms of memset per reader here, and a recorder subscribing 7 topics missed the
  // first steps of a fast lockstep run
  rq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  reader->reader = reader->subscriber->create_datareader(dds_topic, rq, reader.get(), fdds::StatusMask::all());
  if (!reader->reader) throw std::runtime_error("topic " + topic + ": cannot create a DataReader (" + s.qos.text() + ")");
  std::lock_guard lock(impl_->mutex);
  impl_->readers.push_back(std::move(reader));
  return found;
}

std::uint64_t Observer::incompatible_qos() const { return impl_->incompatible.load(); }
std::uint64_t Observer::matched_writers() const {
  const auto m = impl_->matched.load();
  return m > 0 ? static_cast<std::uint64_t>(m) : 0;
}

}  // namespace softloop::introspect
