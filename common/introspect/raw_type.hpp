#pragma once
// A Fast DDS TopicDataType that carries a sample's serialized bytes unchanged (the CDR encapsulation header
// included), under the name of a discovered type: the recorder stores exactly what was on the wire and replay
// sends it back. It announces no TypeInformation, and a reader no TypeObject (a reader that does never matches the
// writers of a discovered type in Fast DDS 2.9); a replaying writer may announce the TypeObject registered for its
// type name (announce_type_object), so that introspecting readers can decode it. Keyed types compute the key hash
// through the discovered DynamicType.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastrtps/types/DynamicTypePtr.h>

namespace softloop::introspect {

struct RawSample {
  std::vector<std::uint8_t> bytes;  // the SerializedPayload: 4-byte encapsulation header, then CDR
};

class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  // `type` is needed for keyed topics only (getKey); max_size [B] as the writers announce it.
  RawType(const std::string& type_name, bool keyed, std::uint32_t max_size,
          eprosima::fastrtps::types::DynamicType_ptr type, bool announce_type_object = false);
  ~RawType() override;

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override;

 private:
  struct Keyer;
  std::unique_ptr<Keyer> keyer_;
};

}  // namespace softloop::introspect
