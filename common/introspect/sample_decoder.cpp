#include "introspect/sample_decoder.hpp"

#include <cstring>
#include <stdexcept>

#include <fastrtps/types/DynamicData.h>
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicDataPtr.h>
#include <fastrtps/types/DynamicPubSubType.h>

#include "introspect/cdr_check.hpp"
#include "introspect/type_description.hpp"

namespace softloop::introspect {

namespace t = eprosima::fastrtps::types;

struct SampleDecoder::Impl {
  explicit Impl(t::DynamicType_ptr type) : pubsub(type), data(t::DynamicDataFactory::get_instance()->create_data(type)) {}
  t::DynamicPubSubType pubsub;
  t::DynamicData_ptr data;
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
  std::optional<t::MemberId> robot_id, sim_time;
};

SampleDecoder::SampleDecoder(const TypeDescription& type) : type_(type) {
  if (type.kind() != "struct") throw std::invalid_argument("type " + type.name() + ": only structs can be decoded");
  impl_ = std::make_unique<Impl>(build(type));
  if (!impl_->data) throw std::invalid_argument("type " + type.name() + ": Fast DDS cannot make a sample of it");
  for (const auto& m : type.members()) {
    if (m.name() == "robot_id" && m.type().kind() == "string") impl_->robot_id = m.id();
    if ((m.name() == "sim_time_ns" || (m.name() == "sample_time_ns" && !impl_->sim_time)) && m.type().kind() == "int64") {
      impl_->sim_time = m.id();
    }
  }
}

SampleDecoder::~SampleDecoder() = default;

std::optional<std::string> SampleDecoder::deserialize(const std::vector<std::uint8_t>& bytes) {
  // Fast DDS leaks an element it was reading when the bytes run out: it only gets bytes it reads to the end.
  if (auto fault = cdr_fault(type_, bytes.data(), bytes.size())) return fault;
  auto& p = impl_->payload;
  if (p.max_size < bytes.size()) p.reserve(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<std::uint32_t>(bytes.size());
  p.pos = 0;
  // A reused DynamicData keeps the elements of a longer sequence from the previous sample: clear it first.
  impl_->data->clear_all_values();
  try {
    if (impl_->pubsub.deserialize(&p, impl_->data.get())) return std::nullopt;
  } catch (...) {  // Fast CDR throws on truncated data and on a boolean other than 0 or 1
  }
  return "Fast DDS cannot deserialize it";
}

DecodedSample SampleDecoder::decode(const std::vector<std::uint8_t>& bytes) {
  if (const auto fault = deserialize(bytes)) {
    throw std::invalid_argument(std::to_string(bytes.size()) + " bytes are not a sample of " + type_.name() + ": " + *fault);
  }
  return introspect::decode(type_, *impl_->data);
}

namespace {

// Reads robot_id and the simulation time straight from the CDR bytes when they lie in the struct's leading run
// of primitive and string members (softloop's messages all start so): plain CDR, each primitive aligned to its
// size from the start of the body (after the 4-byte encapsulation header), a string as a uint32 length (NUL
// included) and its characters. Returns false when it cannot (the caller then deserializes the whole sample).
bool read_prefix(const TypeDescription& type, const std::vector<std::uint8_t>& bytes, std::string& robot_id,
                 std::optional<std::int64_t>& sim_time_ns, std::optional<std::uint32_t> robot_member,
                 std::optional<std::uint32_t> time_member) {
  bool want_robot = robot_member.has_value(), want_time = time_member.has_value();
  if (bytes.size() < 4 || bytes[0] != 0 || (bytes[1] != 0 && bytes[1] != 1)) return false;
  const bool little = bytes[1] == 1;
  const std::uint8_t* body = bytes.data() + 4;
  const std::size_t n = bytes.size() - 4;
  auto read = [&](std::size_t off, std::size_t size) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < size; ++i) {
      const std::uint64_t b = body[off + (little ? i : size - 1 - i)];
      v |= b << (8 * i);
    }
    return v;
  };
  std::size_t off = 0;
  for (const auto& m : type.members()) {
    if (!want_robot && !want_time) return true;
    const std::string& k = m.type().kind();
    if (k == "string") {
      off = (off + 3) / 4 * 4;
      if (off + 4 > n) return false;
      const auto len = static_cast<std::size_t>(read(off, 4));
      off += 4;
      if (len == 0 || off + len > n) return false;
      if (want_robot && m.id() == *robot_member) {
        // as Fast CDR reads a string: the last byte is dropped only when it is the NUL terminator
        robot_id.assign(reinterpret_cast<const char*>(body + off), len - (body[off + len - 1] == 0 ? 1 : 0));
        want_robot = false;
      }
      off += len;
      continue;
    }
    const std::size_t size = primitive_size(k);
    if (size == 0) return false;
    off = (off + size - 1) / size * size;
    if (off + size > n) return false;
    if (want_time && m.id() == *time_member) {
      sim_time_ns = static_cast<std::int64_t>(read(off, 8));
      want_time = false;
    }
    off += size;
  }
  return !want_robot && !want_time;
}

}  // namespace

bool SampleDecoder::index(const std::vector<std::uint8_t>& bytes, std::string& robot_id,
                          std::optional<std::int64_t>& sim_time_ns) {
  robot_id.clear();
  sim_time_ns.reset();
  if (read_prefix(type_, bytes, robot_id, sim_time_ns, impl_->robot_id, impl_->sim_time)) {
    return true;
  }
  robot_id.clear();
  sim_time_ns.reset();
  if (deserialize(bytes).has_value()) return false;
  if (impl_->robot_id) impl_->data->get_string_value(robot_id, *impl_->robot_id);
  if (impl_->sim_time) {
    std::int64_t v = 0;
    if (impl_->data->get_int64_value(v, *impl_->sim_time) == t::ReturnCode_t::RETCODE_OK) sim_time_ns = v;
  }
  return true;
}

}  // namespace softloop::introspect
