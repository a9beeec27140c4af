#include "replay/replay.hpp"

#include <cstring>
#include <stdexcept>

#include <dds/softloop.h>
#include <dds/softloopPubSubTypes.h>

#include "dds/convert.hpp"

namespace softloop::replay {

namespace {

template <class PubSub, class Msg>
Msg deserialize(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  PubSub ps;
  Msg m;
  eprosima::fastrtps::rtps::SerializedPayload_t p(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<std::uint32_t>(bytes.size());
  bool ok = false;
  try {
    ok = ps.deserialize(&p, &m);
  } catch (...) {
    ok = false;
  }
  if (!ok) throw std::runtime_error(what + ": a sample does not decode as " + ps.getName());
  return m;
}

std::int64_t topic_id(const record::Store& store, const std::string& name) {
  const auto t = store.topic(name);
  if (!t) throw std::runtime_error(store.path() + ": no topic " + name + " in this recording");
  return t->id;
}

}  // namespace

std::vector<cosim::TendonCommand> recorded_commands(const record::Store& store, const std::string& robot_id) {
  std::vector<cosim::TendonCommand> out;
  store.for_each(topic_id(store, "softloop/TendonCommand"), [&](const record::MessageRow& m) {
    auto c = dds::from_idl(deserialize<msg::TendonCommandPubSubType, msg::TendonCommand>(m.data, store.path()));
    if (c.robot_id == robot_id) out.push_back(std::move(c));
  });
  return out;
}

std::vector<std::uint8_t> serialize(const cosim::RobotState& state) {
  msg::RobotState m = dds::to_idl(state);
  msg::RobotStatePubSubType ps;
  eprosima::fastrtps::rtps::SerializedPayload_t p(ps.getSerializedSizeProvider(&m)());
  if (!ps.serialize(&m, &p)) throw std::runtime_error("cannot serialize a RobotState");
  return std::vector<std::uint8_t>(p.data, p.data + p.length);
}

StateCheck::StateCheck(const record::Store& store, const std::string& robot_id) {
  store.for_each(topic_id(store, "softloop/RobotState"), [&](const record::MessageRow& m) {
    const auto s = deserialize<msg::RobotStatePubSubType, msg::RobotState>(m.data, store.path());
    if (s.robot_id() == robot_id) reference_[s.seq()] = m.data;
  });
}

void StateCheck::check(const cosim::RobotState& state) {
  const auto it = reference_.find(state.seq);
  if (it == reference_.end()) {
    ++missing_;
    return;
  }
  auto bytes = serialize(state);
  // A DataWriter pads the serialized sample with zeros to a multiple of 4 bytes (what the recording holds)
  bytes.resize((bytes.size() + 3) / 4 * 4, 0);
  if (bytes == it->second) {
    ++identical_;
    return;
  }
  ++different_;
  if (first_difference_.empty()) {
    std::size_t i = 0;
    while (i < bytes.size() && i < it->second.size() && bytes[i] == it->second[i]) ++i;
    first_difference_ = "RobotState seq " + std::to_string(state.seq) + " (t = " + std::to_string(state.sim_time_ns) +
                        " ns) differs from the recording at byte " + std::to_string(i) + " (sizes " +
                        std::to_string(bytes.size()) + " and " + std::to_string(it->second.size()) + ")";
  }
}

}  // namespace softloop::replay
