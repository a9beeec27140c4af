#pragma once
// The QoS of every softloop topic, in code; an XML profile of the documented name replaces it (dds_transport.hpp).
// Participant: UDPv4 only, no shared-memory transport and no data-sharing, announced every kParticipantAnnouncement. On this kind of machine UDP loopback
// is as fast as shared memory for softloop's small samples (measured: ~30-50 us best-effort round trips either way), works between containers on
// a bridge network, and leaves nothing in /dev/shm (Fast DDS 2.9 sometimes leaves sem.fastrtps_port*_mutex
// files behind after a clean shutdown with SHM). An XML participant profile may turn SHM back on.
// Its sockets ask for kSocketBuffer of send and receive buffer (the kernel caps it at net.core.rmem_max and
// wmem_max): a lockstep step publishes a burst (50 states, measurements and commands per 0.5 s babbling step),
// and a reader starved of CPU for a moment lost datagrams from the 208 KiB default (UDP RcvbufErrors), which a
// KEEP_LAST writer may no longer hold when the reader asks for them again.
// Partitions: a robot's publisher and subscriber are in its own partition (dds/robot_filter.hpp), set by the
// transport, not here.
// All topics: RELIABLE, TRANSIENT_LOCAL (a late joiner gets what it missed: start order is free), KEEP_LAST:
//   data topics (RobotState … ModelUpdate)  depth 256 per robot   (lockstep needs far fewer per step)
//   Clock                                   depth 4 per robot     (the physics waits for acks between clocks)
//   StepAck, Status                         depth 4 / 1 per (robot, participant)
// Writers: synchronous, heartbeat period 100 ms (repairs a lost sample within 0.1 s, not Fast DDS's 3 s).
// Liveliness: the Status writer has lease kLivelinessLease, MANUAL_BY_TOPIC, asserted by the transport's own thread every
// kLivelinessAnnouncement (and by every Status written). The Status reader requests MANUAL_BY_TOPIC with the same
// lease, so the death of a process (kill -9, a crash, a hang of the process) is reported within kLivelinessLease
// of its last assertion (Transport::on_peer_lost). Why not AUTOMATIC there: in Fast DDS 2.9.1 a reader's
// AUTOMATIC assertion from any participant renews every AUTOMATIC writer it tracks, so a dead process stays alive
// as long as another lives (eProsima/Fast-DDS#4373, fixed after 2.9 by #4501). The data writers and readers keep
// DDS's default, AUTOMATIC with an infinite lease: nothing reads a data writer's liveliness, and the 1 s lease they
// had made every participant assert its liveliness to every other participant every kLivelinessAnnouncement
// (N² messages per period for N participants: in traffic_bench with 30 robots, a third of the publishing CPU and
// most deadline misses). A reader with the infinite lease matches any writer, e.g. softloop-replay's.
// Deadline: none by default; in real time the transport sets it per topic (Transport::set_deadline).

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include "cosim/messages.hpp"

#include <chrono>
#include <cstdint>
#include <memory>

namespace softloop::dds {

inline constexpr std::chrono::milliseconds kLivelinessLease{1000};
inline constexpr std::chrono::milliseconds kLivelinessAnnouncement{250};
// Participant (SPDP) announcements every 0.5 s instead of Fast DDS's 3 s: a process restarted after a kill -9 (on
// the ports of the dead one) was at times found by some peers only at their next announcement, 3 s later.
inline constexpr std::chrono::milliseconds kParticipantAnnouncement{500};
inline constexpr std::uint32_t kSocketBuffer = 4u << 20;  // [B]

// A std::chrono duration (>= 0) as a DDS Duration_t.
eprosima::fastrtps::Duration_t duration(std::chrono::nanoseconds d);
int history_depth(cosim::Topic topic);
// The UDPv4 transport of every softloop participant (services, softloop-topic, softloop-record, softloop-replay).
std::shared_ptr<eprosima::fastdds::rtps::UDPv4TransportDescriptor> udp_transport();
eprosima::fastdds::dds::DomainParticipantQos default_participant_qos();
eprosima::fastdds::dds::DataWriterQos default_writer_qos(cosim::Topic topic);
eprosima::fastdds::dds::DataReaderQos default_reader_qos(cosim::Topic topic);
std::string writer_profile(cosim::Topic topic);  // "softloop.RobotState.writer"
std::string reader_profile(cosim::Topic topic);  // "softloop.RobotState.reader"

}  // namespace softloop::dds
