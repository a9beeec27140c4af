#include "introspect/raw_type.hpp"

#include <algorithm>
#include <cstring>
#include <mutex>

#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicDataPtr.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <openssl/evp.h>

#include "introspect/cdr_check.hpp"
#include "introspect/type_description.hpp"

namespace softloop::introspect {

namespace t = eprosima::fastrtps::types;
using eprosima::fastrtps::rtps::SerializedPayload_t;

// The RTPS key hash of a sample, as the generated code computes it: the key members serialized in big-endian CDR
// (a string as its uint32 length, characters and NUL; each primitive aligned to its size), then the 16 bytes
// zero-padded when the key's largest serialized size fits in 16 bytes, else their MD5. Read straight from the
// sample's CDR when the key members lie in the leading run of primitive and string members (softloop's messages
// and probe.idl); otherwise through the DynamicType.
struct RawType::Keyer {
  explicit Keyer(t::DynamicType_ptr type)
      : description(describe(type)), pubsub(type), data(t::DynamicDataFactory::get_instance()->create_data(type)) {
    std::size_t max = 0;
    for (const auto& m : description.members()) {
      if (!m.key()) continue;
      const auto& k = m.type().kind();
      if (k == "string" && m.type().bounds_size() && m.type().bounds(0) > 0) {
        max = (max + 3) / 4 * 4 + 4 + m.type().bounds(0) + 1;
      } else if (const std::size_t size = primitive_size(k)) {
        max = (max + size - 1) / size * size + size;
      } else {
        direct = false;
      }
    }
    md5 = max > 16;
  }

  // Key hash from the CDR bytes; false when the key cannot be read that way.
  bool from_bytes(const std::vector<std::uint8_t>& bytes, eprosima::fastrtps::rtps::InstanceHandle_t& handle,
                  bool force_md5) const {
    if (!direct || bytes.size() < 4 || bytes[0] != 0 || (bytes[1] != 0 && bytes[1] != 1)) return false;
    const bool little = bytes[1] == 1;
    const std::uint8_t* body = bytes.data() + 4;
    const std::size_t n = bytes.size() - 4;
    std::vector<std::uint8_t> key;
    std::size_t off = 0;
    int keys_left = 0;
    for (const auto& m : description.members()) keys_left += m.key() ? 1 : 0;
    for (const auto& m : description.members()) {
      if (keys_left == 0) break;
      const auto& k = m.type().kind();
      std::size_t size = 0;
      if (k == "string") {
        off = (off + 3) / 4 * 4;
        if (off + 4 > n) return false;
        std::uint32_t len = 0;
        for (int i = 0; i < 4; ++i) len |= static_cast<std::uint32_t>(body[off + (little ? i : 3 - i)]) << (8 * i);
        if (off + 4 + len > n) return false;
        if (m.key()) {
          key.resize((key.size() + 3) / 4 * 4, 0);
          for (int i = 3; i >= 0; --i) key.push_back(static_cast<std::uint8_t>(len >> (8 * i)));
          key.insert(key.end(), body + off + 4, body + off + 4 + len);
          --keys_left;
        }
        off += 4 + len;
        continue;
      }
      size = primitive_size(k);
      if (size == 0) return false;
      off = (off + size - 1) / size * size;
      if (off + size > n) return false;
      if (m.key()) {
        key.resize((key.size() + size - 1) / size * size, 0);
        for (std::size_t i = 0; i < size; ++i) key.push_back(body[off + (little ? size - 1 - i : i)]);  // big endian
        --keys_left;
      }
      off += size;
    }
    if (keys_left != 0) return false;
    std::uint8_t hash[16] = {};
    if (md5 || force_md5) {
      unsigned char digest[EVP_MAX_MD_SIZE];
      unsigned int len = 0;
      if (EVP_Digest(key.data(), key.size(), digest, &len, EVP_md5(), nullptr) != 1 || len != 16) return false;
      std::memcpy(hash, digest, 16);
    } else if (!key.empty()) {  // (an empty vector's data() may be null: no memcpy from it)
      std::memcpy(hash, key.data(), std::min<std::size_t>(key.size(), 16));
    }
    for (int i = 0; i < 16; ++i) handle.value[i] = hash[i];
    return true;
  }

  TypeDescription description;
  bool direct = true;
  bool md5 = false;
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
  if (keyer_->from_bytes(bytes, *handle, force_md5)) return true;
  // only bytes Fast DDS reads to the end: it leaks the element it was reading when they run out
  if (cdr_fault(keyer_->description, bytes.data(), bytes.size())) return false;
  SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  std::lock_guard lock(keyer_->mutex);
  keyer_->data->clear_all_values();  // a reused DynamicData keeps the elements of a longer sequence
  if (!keyer_->pubsub.deserialize(&payload, keyer_->data.get())) return false;
  return keyer_->pubsub.getKey(keyer_->data.get(), handle, force_md5);
}

}  // namespace softloop::introspect
