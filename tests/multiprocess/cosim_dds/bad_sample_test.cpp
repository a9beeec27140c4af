// A service survives a sample that does not decode: a raw writer (the bytes unchanged, as softloop-replay sends
// them) publishes a TendonCommand whose CDR encapsulation kind is unknown, then a good one, to a softloop
// transport on a private domain (reserved). Fast CDR throws on the bad one inside DataReader::take; the
// transport's type drops it (dds/checked_type.hpp) and the good one arrives. The bad payload is the fuzz
// regression input tests/fuzz/corpus/dds_sample/regression-bad-encapsulation.bin.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include <dds/softloop.h>
#include <dds/softloopPubSubTypes.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/types/TypeObjectFactory.h>
#include <gtest/gtest.h>

#include "dds/convert.hpp"
#include "dds/dds_transport.hpp"
#include "dds/robot_filter.hpp"
#include "introspect/raw_type.hpp"
#include "introspect/type_description.hpp"
#include "orchestrate/domain.hpp"

namespace softloop::dds {
namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
namespace t = eprosima::fastrtps::types;

std::vector<std::uint8_t> serialized(const cosim::TendonCommand& c) {
  msg::TendonCommand m = to_idl(c);
  msg::TendonCommandPubSubType ps;
  eprosima::fastrtps::rtps::SerializedPayload_t p(ps.getSerializedSizeProvider(&m)());
  EXPECT_TRUE(ps.serialize(&m, &p));
  return {p.data, p.data + p.length};
}

TEST(DdsTransport, DropsASampleThatDoesNotDecodeAndKeepsReceiving) {
  DomainOptions d;
  d.domain_id = static_cast<int>(orchestrate::choose_and_reserve_domain(getpid(), {}));  // free, reserved
  auto transport = make_transport(d);  // also registers softloop's TypeObjects
  std::mutex mutex;
  std::vector<cosim::TendonCommand> received;
  transport->subscribe(cosim::Topic::tendon_command, [&](cosim::Message&& m) {
    std::lock_guard lock(mutex);
    received.push_back(std::get<cosim::TendonCommand>(std::move(m)));
  });

  // the raw writer, as softloop-replay makes it
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pq = factory->get_default_participant_qos();
  pq.transport().use_builtin_transports = false;
  pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  fdds::DomainParticipant* p = factory->create_participant(static_cast<fdds::DomainId_t>(d.domain_id), pq);
  ASSERT_NE(p, nullptr);
  const std::string type_name = "softloop::msg::TendonCommand";
  auto* f = t::TypeObjectFactory::get_instance();
  const t::TypeIdentifier* id = f->get_type_identifier_trying_complete(type_name);
  const auto dynamic = f->build_dynamic_type(type_name, id, f->get_type_object(id));
  fdds::TypeSupport ts(new introspect::RawType(type_name, true, 0, dynamic));
  ASSERT_EQ(ts.register_type(p), t::ReturnCode_t::RETCODE_OK);
  fdds::Topic* topic = p->create_topic("softloop/TendonCommand", type_name, fdds::TOPIC_QOS_DEFAULT);
  fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
  pub_qos.partition().push_back(kEveryRobot);  // a writer in the default partition reaches no softloop reader
  fdds::Publisher* pub = p->create_publisher(pub_qos);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  wq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  wq.data_sharing().off();
  fdds::DataWriter* w = pub->create_datawriter(topic, wq);
  ASSERT_NE(w, nullptr);

  cosim::TendonCommand c;
  c.robot_id = "arm0";
  c.source = "fuzz";
  c.tension = {1.0, 0.5, 0.0};
  introspect::RawSample bad{serialized(c)};
  bad.bytes[1] = 0x07;  // encapsulation kind 0x0007: not a CDR encapsulation
  c.seq = 1;
  introspect::RawSample good{serialized(c)};
  for (int i = 0; i < 500; ++i) {
    fdds::PublicationMatchedStatus st;
    w->get_publication_matched_status(st);
    if (st.current_count > 0) break;
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(w->write(&bad));
  ASSERT_TRUE(w->write(&good));
  bool arrived = false;
  for (int i = 0; i < 1000 && !arrived; ++i) {
    std::this_thread::sleep_for(10ms);
    std::lock_guard lock(mutex);
    arrived = !received.empty();
  }
  ASSERT_TRUE(arrived) << "the good command did not arrive after the bad one";
  {
    std::lock_guard lock(mutex);
    ASSERT_EQ(received.size(), 1u);
    EXPECT_EQ(received[0].seq, 1u);
    EXPECT_EQ(received[0].tension, (std::vector<double>{1.0, 0.5, 0.0}));
  }
  transport->close();
  p->delete_contained_entities();
  factory->delete_participant(p);
}

}  // namespace
}  // namespace softloop::dds
