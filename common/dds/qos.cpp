#include "dds/qos.hpp"

namespace softloop::dds {

using namespace eprosima::fastdds::dds;

eprosima::fastrtps::Duration_t duration(std::chrono::nanoseconds d) {
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(d.count() / 1'000'000'000),
                                        static_cast<std::uint32_t>(d.count() % 1'000'000'000));
}

int history_depth(cosim::Topic topic) {
  switch (topic) {
    case cosim::Topic::clock: return 4;
    case cosim::Topic::step_ack: return 4;
    case cosim::Topic::status: return 1;
    default: return 256;
  }
}

std::shared_ptr<eprosima::fastdds::rtps::UDPv4TransportDescriptor> udp_transport() {
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->sendBufferSize = kSocketBuffer;
  udp->receiveBufferSize = kSocketBuffer;
  return udp;
}

DomainParticipantQos default_participant_qos() {
  DomainParticipantQos q = PARTICIPANT_QOS_DEFAULT;
  q.transport().use_builtin_transports = false;
  q.transport().user_transports.push_back(udp_transport());
  q.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = duration(kParticipantAnnouncement);
  return q;
}

DataWriterQos default_writer_qos(cosim::Topic topic) {
  DataWriterQos q = DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = RELIABLE_RELIABILITY_QOS;
  q.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = history_depth(topic);
  q.publish_mode().kind = SYNCHRONOUS_PUBLISH_MODE;
  q.data_sharing().off();
  // A lost datagram is repaired at the next heartbeat: 100 ms instead of Fast DDS's 3 s, so that a lockstep run
  // never stalls for seconds on one loss.
  q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
  if (topic == cosim::Topic::status) {  // the data writers keep DDS's default: AUTOMATIC, infinite lease (qos.hpp)
    q.liveliness().kind = MANUAL_BY_TOPIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = duration(kLivelinessLease);
    q.liveliness().announcement_period = duration(kLivelinessAnnouncement);
  }
  return q;
}

DataReaderQos default_reader_qos(cosim::Topic topic) {
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  q.reliability().kind = RELIABLE_RELIABILITY_QOS;
  q.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = history_depth(topic);
  q.data_sharing().off();
  if (topic == cosim::Topic::status) {
    q.liveliness().kind = MANUAL_BY_TOPIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = duration(kLivelinessLease);
  }
  return q;
}

std::string writer_profile(cosim::Topic topic) { return "softloop." + std::string(cosim::topic_name(topic)) + ".writer"; }
std::string reader_profile(cosim::Topic topic) { return "softloop." + std::string(cosim::topic_name(topic)) + ".reader"; }

}  // namespace softloop::dds
