#pragma once
// The bytes a DataWriter puts on the wire for a sample of a generated softloop type (encapsulation header + CDR),
// as the unit tests of the decoders, the recorder and the robot filter need them.
#include <cstdint>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

namespace softloop::test_support {

template <class PubSub, class Msg>
std::vector<std::uint8_t> serialized(Msg& m) {
  PubSub ps;
  eprosima::fastrtps::rtps::SerializedPayload_t p(ps.getSerializedSizeProvider(&m)());
  EXPECT_TRUE(ps.serialize(&m, &p));
  return std::vector<std::uint8_t>(p.data, p.data + p.length);
}

}  // namespace softloop::test_support
