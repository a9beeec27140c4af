#include "introspect/sample_decoder.hpp"

#include <cstring>
#include <stdexcept>

#include <fastrtps/types/DynamicData.h>
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicDataPtr.h>
#include <fastrtps/types/DynamicPubSubType.h>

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
  for (const auto& m : type.members()) {
    if (m.name() == "robot_id" && m.type().kind() == "string") impl_->robot_id = m.id();
    if ((m.name() == "sim_time_ns" || (m.name() == "sample_time_ns" && !impl_->sim_time)) && m.type().kind() == "int64") {
      impl_->sim_time = m.id();
    }
  }
}

SampleDecoder::~SampleDecoder() = default;

bool SampleDecoder::deserialize(const std::vector<std::uint8_t>& bytes) {
  auto& p = impl_->payload;
  if (p.max_size < bytes.size()) p.reserve(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<std::uint32_t>(bytes.size());
  p.pos = 0;
  // A reused DynamicData keeps the elements of a longer sequence from the previous sample: clear it first.
  impl_->data->clear_all_values();
  try {
    return bytes.size() >= 4 && impl_->pubsub.deserialize(&p, impl_->data.get());
  } catch (...) {  // Fast CDR throws NotEnoughMemoryException on truncated data
    return false;
  }
}

DecodedSample SampleDecoder::decode(const std::vector<std::uint8_t>& bytes) {
  if (!deserialize(bytes)) {
    throw std::invalid_argument(std::to_string(bytes.size()) + " bytes are not a sample of " + type_.name());
  }
  return introspect::decode(type_, *impl_->data);
}

bool SampleDecoder::index(const std::vector<std::uint8_t>& bytes, std::string& robot_id,
                          std::optional<std::int64_t>& sim_time_ns) {
  robot_id.clear();
  sim_time_ns.reset();
  if (!deserialize(bytes)) return false;
  if (impl_->robot_id) impl_->data->get_string_value(robot_id, *impl_->robot_id);
  if (impl_->sim_time) {
    std::int64_t v = 0;
    if (impl_->data->get_int64_value(v, *impl_->sim_time) == t::ReturnCode_t::RETCODE_OK) sim_time_ns = v;
  }
  return true;
}

}  // namespace softloop::introspect
