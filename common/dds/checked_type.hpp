#pragma once
// A generated PubSubType (idl/softloop.idl, fastddsgen 2.3) whose deserialize never throws. The generated code
// catches only Fast CDR's NotEnoughMemoryException; a payload with an unknown encapsulation kind makes Fast CDR
// throw BadParamException, which would leave Fast DDS's reader thread through DataReader::take and terminate
// the process. Here any Fast CDR exception means "does not decode": deserialize returns false and Fast DDS drops
// the sample.

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace softloop::dds {

template <class PubSub>
class Checked : public PubSub {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSub::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace softloop::dds
