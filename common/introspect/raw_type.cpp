#include "introspect/raw_type.hpp"

#include <cstring>
#include <mutex>

#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicDataPtr.h>
#include <fastrtps/types/DynamicPubSubType.h>

namespace softloop::introspect {

namespace t = eprosima::fastrtps::types;
using eprosima::fastrtps::rtps::SerializedPayload_t;

struct RawType::Keyer {
  explicit Keyer(t::DynamicType_ptr type) : pubsub(type), data(t::DynamicDataFactory::get_instance()->create_data(type)) {}
  std::mutex mutex;
  t::DynamicPubSubType pubsub;
  t::DynamicData_ptr data;
};

RawType::RawType(const std::string& type_name, bool keyed, std::uint32_t max_size, t::DynamicType_ptr type,
                 bool announce_type_object) {
  setName(type_name.c_str());
  m_typeSize = max_size > 0 ? max_size : 65536;
  m_isGetKeyDefined = keyed;
  auto_fill_type_object(announce_type_object);
  auto_fill_type_information(false);
  if (keyed && type) keyer_ = std::make_unique<Keyer>(type);
}

RawType::~RawType() = default;

bool RawType::serialize(void* data, SerializedPayload_t* payload) {
  const auto& bytes = static_cast<RawSample*>(data)->bytes;
  if (bytes.size() < 4 || bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, bytes.data(), bytes.size());
  payload->length = static_cast<std::uint32_t>(bytes.size());
  payload->encapsulation = bytes[1] == 0 ? CDR_BE : CDR_LE;
  return true;
}

bool RawType::deserialize(SerializedPayload_t* payload, void* data) {
  auto& bytes = static_cast<RawSample*>(data)->bytes;
  bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<std::uint32_t()> RawType::getSerializedSizeProvider(void* data) {
  return [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
}

void* RawType::createData() { return new RawSample(); }
void RawType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawType::getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) {
  if (!m_isGetKeyDefined || !keyer_) return false;
  auto& bytes = static_cast<RawSample*>(data)->bytes;
  SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  std::lock_guard lock(keyer_->mutex);
  if (!keyer_->pubsub.deserialize(&payload, keyer_->data.get())) return false;
  return keyer_->pubsub.getKey(keyer_->data.get(), handle, force_md5);
}

}  // namespace softloop::introspect
