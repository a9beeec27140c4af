// Received DDS samples, from the raw bytes on the wire to the checks the services apply. The input is a sequence
// of samples, each [topic: 1 byte, mod 8, cosim::Topic order][length: 2 bytes, little endian][serialized payload:
// CDR encapsulation header, then the CDR of the IDL type], so that a Clock, its StepAcks and the data of one
// step meet. Each payload goes through the generated type's deserialize (as the DataReader calls it: wrong sizes,
// truncated sequences, unknown encapsulations), dds::from_idl, the participant's inbox, and then:
//   TendonCommand   cosim::check_tensions against the single-section arm's range (clamp and reject policies),
//                   as the physics applies it: an accepted or clamped command is finite and inside the range;
//   ModelUpdate     learn::parse_model of the payload, as the controller does (a FileError naming the update);
//   RobotState      the pose sensor (sensing), for states stamped in [0, 1 s] in time order, as the lockstep
//                   participant hands them on;
//   Clock, StepAck  the lockstep rules (cosim/lockstep.hpp) over the newest Clock and the acks received.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <dds/softloop.h>
#include <dds/softloopPubSubTypes.h>

#include "cosim/inbox.hpp"
#include "cosim/lockstep.hpp"
#include "cosim/tendon_validation.hpp"
#include "dds/checked_type.hpp"
#include "dds/convert.hpp"
#include "fuzz_support.hpp"
#include "learn/file_error.hpp"
#include "learn/model_file.hpp"
#include "sensing/pose_sensor.hpp"

namespace {

using namespace softloop;

// What the DataReader does with a payload: the generated type's deserialize (as the transport registers it),
// then the conversion.
template <std::size_t I, class PubSub, class Wire>
bool decode_as(const std::uint8_t* data, std::size_t size, cosim::Message& out) {
  static dds::Checked<PubSub> type;  // stateless: one per type, as a DataReader holds one
  Wire sample;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  if (!type.deserialize(&payload, &sample)) return false;
  out = cosim::Message(std::in_place_index<I>, dds::from_idl(sample));
  return true;
}

bool decode_topic(std::uint8_t topic, const std::uint8_t* data, std::size_t size, cosim::Message& out) {
  switch (topic % cosim::kTopicCount) {
    case 0: return decode_as<0, msg::RobotStatePubSubType, msg::RobotState>(data, size, out);
    case 1: return decode_as<1, msg::PoseMeasurementPubSubType, msg::PoseMeasurement>(data, size, out);
    case 2: return decode_as<2, msg::TendonCommandPubSubType, msg::TendonCommand>(data, size, out);
    case 3: return decode_as<3, msg::SetpointPubSubType, msg::Setpoint>(data, size, out);
    case 4: return decode_as<4, msg::ModelUpdatePubSubType, msg::ModelUpdate>(data, size, out);
    case 5: return decode_as<5, msg::ClockPubSubType, msg::Clock>(data, size, out);
    case 6: return decode_as<6, msg::StepAckPubSubType, msg::StepAck>(data, size, out);
    default: return decode_as<7, msg::StatusPubSubType, msg::Status>(data, size, out);
  }
}

void check_command(const cosim::TendonCommand& c) {
  const cosim::TensionRange range{{0.0, 0.0, 0.0}, {3.0, 3.0, 3.0}};
  for (const auto policy : {cosim::OutOfRangePolicy::clamp, cosim::OutOfRangePolicy::reject}) {
    std::vector<double> applied;
    const auto check = cosim::check_tensions(c.tension, range, policy, applied);
    if (check.verdict == cosim::Verdict::rejected) {
      if (check.reason.empty()) std::abort();
      continue;
    }
    if (applied.size() != 3) std::abort();
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(applied[i] >= range.min[i] && applied[i] <= range.max[i])) std::abort();
    }
  }
}

void check_model_update(const cosim::ModelUpdate& u) {
  try {
    (void)learn::parse_model(std::string(u.model.begin(), u.model.end()), "ModelUpdate version 1");
  } catch (const learn::FileError& e) {
    fuzz::expect_names(e.what(), "ModelUpdate version 1");
  }
}

void check_lockstep(cosim::Inbox& inbox) {
  std::lock_guard lock(inbox.mutex);
  if (!inbox.clock) return;
  const cosim::Clock& clock = *inbox.clock;
  const cosim::TopicMask inputs = cosim::mask_of(cosim::DataTopic::pose_measurement);
  const cosim::TopicMask outputs = cosim::mask_of(cosim::DataTopic::tendon_command);
  (void)cosim::required_counts(clock, inbox.acks, 2, inputs, outputs);
  (void)cosim::missing_acks(clock, inbox.acks, 2, inputs, outputs);
  const auto all = cosim::missing_acks(clock, inbox.acks);
  if (all.size() > clock.roster.size()) std::abort();
  (void)cosim::step_totals(clock, inbox.acks);
  const int hops = cosim::critical_path_hops(clock.roster);
  if (hops < 0 || (clock.roster.empty() && hops != 0)) std::abort();
  (void)cosim::describe_roster(clock.roster);
  for (const auto& e : clock.roster) {
    if (cosim::find_in_roster(clock, e.name) == nullptr) std::abort();
    // rules 6 and 7 on whatever a Clock from outside says
    const cosim::StepSource source = cosim::step_source(clock, e.name);
    if (source.kind == cosim::StepSource::Kind::upstream_acks && !cosim::find_in_roster(clock, source.upstream)) std::abort();
    (void)cosim::ack_in_setpoints(clock, e.name);
  }
  for (std::size_t i = 0; i < clock.roster.size(); ++i) (void)cosim::acks_needed(clock, i);
  (void)cosim::master_needs_no_more_acks(clock);
  (void)cosim::step_counts(clock, inbox.acks);
  const cosim::Clock made = cosim::clock_at(clock, clock.step, clock.state_count);
  if (made.roster.size() != clock.roster.size()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cosim::Inbox inbox("arm0");
  sensing::SensorOptions so;
  so.noise_sigma = 0.001;
  so.latency_ns = 20'000'000;
  sensing::PoseSensor sensor(so);
  cosim::SimTime last_state = 0;
  std::vector<cosim::PoseMeasurement> delivered;
  std::size_t at = 0;
  while (at + 3 <= size) {
    const std::uint8_t topic = data[at];
    const std::size_t length = std::min<std::size_t>(data[at + 1] | (data[at + 2] << 8), size - at - 3);
    const std::uint8_t* payload = data + at + 3;
    at += 3 + length;
    cosim::Message m;
    if (!decode_topic(topic, payload, length, m)) continue;
    if (const auto* c = std::get_if<cosim::TendonCommand>(&m)) check_command(*c);
    if (const auto* u = std::get_if<cosim::ModelUpdate>(&m)) check_model_update(*u);
    if (const auto* s = std::get_if<cosim::RobotState>(&m)) {
      if (s->sim_time_ns >= last_state && s->sim_time_ns <= 1'000'000'000) {
        sensor.on_state(*s);
        sensor.advance_to(s->sim_time_ns, delivered);
        last_state = s->sim_time_ns;
      }
    }
    inbox.receive(std::move(m));
    check_lockstep(inbox);
  }
  return 0;
}
