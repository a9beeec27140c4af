#pragma once
// cosim::Transport over Fast DDS 2.9: one DomainParticipant on a domain, one Topic per softloop topic
// ("softloop/" + name), one DataWriter or DataReader per advertised or subscribed topic.
//
// QoS: built in code (qos.hpp) and overridden by XML profiles of the same names when loaded:
// FASTRTPS_DEFAULT_PROFILES_FILE (read by load_profiles()) or `profiles_file` (deploy/dds/softloop-profiles.xml).
// Robots: with DomainOptions::robot_filter, the endpoints are in that robot's partition and readers see only its
// samples (DDS content filter on the key); without, they are in every robot's (the wildcard partition).
// Profiles: participant "softloop.participant"; data_writer "softloop.<Topic>.writer"; data_reader
// "softloop.<Topic>.reader" (e.g. "softloop.RobotState.writer").
// Received samples that cannot be converted are counted (bad_samples()) and dropped; nothing throws out of a
// DDS callback. close() deletes every entity and the participant, which releases the shared-memory segments.

#include <chrono>
#include <memory>
#include <string>

#include "cosim/transport.hpp"

namespace softloop::dds {

struct DomainOptions {
  int domain_id = 0;            // [-] DDS domain, 0..232
  std::string profiles_file;    // optional XML profiles file, loaded in addition to FASTRTPS_DEFAULT_PROFILES_FILE
  std::string participant_name = "softloop";  // shown by DDS tools
  std::string security_dir;     // DDS Security identity folder (security/security.hpp); empty: unsecured
  // Only this robot's samples are delivered: every reader reads a ContentFilteredTopic "robot_id = 'ID'", so that
  // DDS itself (the writer, where it can) drops the other robots' samples; and the publisher and subscriber are in
  // the robot's partition (dds/robot_filter.hpp), so other robots' endpoints do not match. Empty: every robot's.
  std::string robot_filter;
  // Time on the domain before acting on the first Clock, to see an earlier process of the same name and robot (the
  // later one is refused): the Status of the processes already running arrives within it (discovery over UDP
  // loopback and the TRANSIENT_LOCAL history: tens of ms here, measured by ctest -R Duplicate). softloop-run,
  // which reserves a domain no participant is on, passes 0 to the processes it starts there.
  std::chrono::milliseconds discovery_wait{500};
  // Real time: SCHED_FIFO priority (1..99) of the thread that makes the transport, set before the DDS participant
  // exists so that every Fast DDS thread inherits it (the stepping thread and the delivery path then preempt
  // everything at the default policy); 0: the policy is left as it is. Needs root or CAP_SYS_NICE.
  int fifo_priority = 0;
};

// Throws std::runtime_error naming the domain, file or topic when Fast DDS refuses (bad domain id, unreadable
// or invalid XML file, entity creation failure), or the priority when the kernel refuses SCHED_FIFO.
std::unique_ptr<cosim::Transport> make_transport(const DomainOptions& options);

// Loads the XML profiles once per process: FASTRTPS_DEFAULT_PROFILES_FILE (if set) and `file` (if not empty).
// Throws std::runtime_error naming the file if Fast DDS rejects it.
void load_profiles(const std::string& file);

}  // namespace softloop::dds
