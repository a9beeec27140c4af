// The discovered-type path without a network: the TypeObject fastddsgen generates for softloop's own types (the
// one a writer announces) -> DynamicType -> TypeDescription -> JSON -> rebuilt DynamicType, which must decode
// the bytes the generated code serializes, to the exact values.
#include "introspect/type_description.hpp"

#include <cstring>
#include <sstream>

#include <dds/softloop.h>
#include <dds/softloopPubSubTypes.h>
#include <gtest/gtest.h>

#include "../serialized.hpp"
#include "discovered.hpp"

#include "introspect/raw_type.hpp"
#include "introspect/sample_decoder.hpp"

namespace softloop::introspect {
namespace {

using softloop::test_support::discovered;
using softloop::test_support::serialized;

// What build() says when it refuses the description ("" when it builds it).
std::string build_error(const TypeDescription& d) {
  try {
    build(d);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string field(const DecodedSample& s, const std::string& name) {
  for (const auto& f : s.fields) {
    if (f.name == name) return f.text;
  }
  ADD_FAILURE() << "no field " << name;
  return "";
}

TEST(TypeDescription, PoseMeasurementAsDiscovered) {
  const auto d = discovered("softloop::msg::PoseMeasurement");
  EXPECT_EQ(to_idl(d),
            "struct softloop::msg::PoseMeasurement {\n"
            "  @key string<32> robot_id;\n"
            "  uint64 seq;\n"
            "  int64 sample_time_ns;\n"
            "  int64 delivery_time_ns;\n"
            "  float64 position[3];\n"
            "};\n");
  EXPECT_EQ(column_names(d), (std::vector<std::string>{"robot_id", "seq", "sample_time_ns", "delivery_time_ns",
                                                       "position[0]", "position[1]", "position[2]"}));
}

TEST(TypeDescription, RebuiltFromJsonDecodesTheGeneratedBytesExactly) {
  const auto d = from_json(to_json(discovered("softloop::msg::RobotState")), "test");
  msg::RobotState s;
  s.robot_id("arm7");
  s.seq(42);
  s.sim_time_ns(-1234567890123LL);
  s.q({0.1, 1.0 / 3.0, -2e-308});
  s.q_dot({});
  s.tip_position({1.0 / 7.0, 0.0, -0.0});
  s.tip_orientation({1, 0, 0, 0});
  s.tension({3.0, 0.5});
  s.solver_status(msg::SOLVER_NON_FINITE);
  s.solver_message("NaN, at step 3");
  SampleDecoder decoder(d);
  const auto out = decoder.decode(serialized<msg::RobotStatePubSubType>(s));
  EXPECT_EQ(field(out, "robot_id"), "arm7");
  EXPECT_EQ(field(out, "seq"), "42");
  EXPECT_EQ(field(out, "sim_time_ns"), "-1234567890123");
  EXPECT_EQ(std::stod(field(out, "tip_position[0]")), 1.0 / 7.0);  // 17 digits round-trip
  // a sequence in one field, its elements space separated, each printed so that it parses back to itself
  std::istringstream q(field(out, "q"));
  double q0 = 0, q1 = 0, q2 = 0;
  q >> q0 >> q1 >> q2;
  EXPECT_EQ(q0, 0.1);
  EXPECT_EQ(q1, 1.0 / 3.0);
  EXPECT_EQ(q2, -2e-308);  // subnormal
  EXPECT_EQ(field(out, "q").substr(0, 20), "0.10000000000000001 ");
  EXPECT_EQ(field(out, "q_dot"), "");
  EXPECT_EQ(field(out, "tension"), "3 0.5");
  EXPECT_EQ(field(out, "solver_status"), "SOLVER_NON_FINITE");
  EXPECT_EQ(field(out, "solver_message"), "NaN, at step 3");
  EXPECT_EQ(out.json.substr(0, 35), "{\"robot_id\":\"arm7\",\"seq\":42,\"sim_ti");

  std::string robot;
  std::optional<std::int64_t> sim;
  EXPECT_TRUE(decoder.index(serialized<msg::RobotStatePubSubType>(s), robot, sim));
  EXPECT_EQ(robot, "arm7");
  EXPECT_EQ(sim, -1234567890123LL);
}

TEST(TypeDescription, ASampleAfterALongerOneKeepsNothingOfIt) {
  SampleDecoder decoder(discovered("softloop::msg::TendonCommand"));
  msg::TendonCommand c;
  c.tension({1.0, 2.0, 3.0, 4.0});
  c.source("controller");
  EXPECT_EQ(field(decoder.decode(serialized<msg::TendonCommandPubSubType>(c)), "tension"), "1 2 3 4");
  c.tension({5.0});
  c.source("cmd");
  const auto out = decoder.decode(serialized<msg::TendonCommandPubSubType>(c));
  EXPECT_EQ(field(out, "tension"), "5");
  EXPECT_EQ(field(out, "source"), "cmd");
  c.tension({});
  EXPECT_EQ(field(decoder.decode(serialized<msg::TendonCommandPubSubType>(c)), "tension"), "");
}

TEST(TypeDescription, IndexFieldsReadFromTheBytesAsTheFullDecodeReadsThem) {
  SampleDecoder decoder(discovered("softloop::msg::TendonCommand"));
  msg::TendonCommand c;
  c.robot_id("arm12");
  c.seq(7);
  c.source("a source of 17 ch");  // a string before the time: its length moves the int64's offset
  c.sim_time_ns(1234567890123456789LL);
  c.tension({1.0});
  std::string robot;
  std::optional<std::int64_t> sim;
  ASSERT_TRUE(decoder.index(serialized<msg::TendonCommandPubSubType>(c), robot, sim));
  EXPECT_EQ(robot, "arm12");
  EXPECT_EQ(sim, 1234567890123456789LL);
  SampleDecoder poses(discovered("softloop::msg::PoseMeasurement"));
  msg::PoseMeasurement p;
  p.robot_id("r");
  p.sample_time_ns(-5);
  ASSERT_TRUE(poses.index(serialized<msg::PoseMeasurementPubSubType>(p), robot, sim));
  EXPECT_EQ(robot, "r");
  EXPECT_EQ(sim, -5);
  EXPECT_FALSE(poses.index({0, 1, 0, 0, 9}, robot, sim));  // truncated: neither way reads it
  // A string whose last byte is not NUL keeps every byte, as Fast CDR reads it (found with the fuzz target: the
  // index dropped the last character, "arm0X" was recorded as robot "arm0").
  auto bytes = serialized<msg::PoseMeasurementPubSubType>(p);
  ASSERT_EQ(bytes[4], 2u);  // robot_id "r": length 2, 'r', NUL
  bytes[9] = 'X';
  ASSERT_TRUE(poses.index(bytes, robot, sim));
  EXPECT_EQ(robot, "rX");
  const auto fields = poses.decode(bytes).fields;
  ASSERT_EQ(fields[0].name, "robot_id");
  EXPECT_EQ(fields[0].text, "rX");
}

TEST(TypeDescription, NestedStructsAndSequencesOfStructs) {
  const auto d = discovered("softloop::msg::Clock");
  // Fast DDS names a nested type by its unqualified name in the DynamicType it builds from a TypeObject
  EXPECT_NE(to_idl(d).find("sequence<RosterEntry, 16> roster;"), std::string::npos) << to_idl(d);
  EXPECT_NE(to_idl(d).find("struct RosterEntry {\n  string<32> name;\n  int16 stage;\n  uint16 inputs;\n  "
                           "uint16 outputs;\n  uint64 counts[5];\n  octet cadence_kind;\n  int64 cadence_rate_numerator;\n  "
                           "int64 cadence_rate_denominator;\n  int64 cadence_latency_ns;\n};"),
            std::string::npos)
      << to_idl(d);
  msg::Clock c;
  c.robot_id("a");
  msg::RosterEntry e;
  e.name("sensing");
  e.stage(1);
  e.inputs(1);
  e.outputs(2);
  e.counts({1, 2, 3, 4, 5});
  c.roster({e});
  SampleDecoder decoder(d);
  const auto out = decoder.decode(serialized<msg::ClockPubSubType>(c));
  EXPECT_EQ(field(out, "roster"), "[{\"name\":\"sensing\",\"stage\":1,\"inputs\":1,\"outputs\":2,\"counts\":[1,2,3,4,5],"
                                  "\"cadence_kind\":0,\"cadence_rate_numerator\":0,\"cadence_rate_denominator\":0,"
                                  "\"cadence_latency_ns\":0}]");
}

TEST(TypeDescription, TruncatedBytesAreRefusedNotCrashed) {
  SampleDecoder decoder(discovered("softloop::msg::PoseMeasurement"));
  msg::PoseMeasurement p;
  auto bytes = serialized<msg::PoseMeasurementPubSubType>(p);
  bytes.resize(10);
  EXPECT_THROW(decoder.decode(bytes), std::invalid_argument);
  // an empty payload (found by libFuzzer, corpus regression-empty-payload.bin: memcpy from its null data)
  EXPECT_THROW(decoder.decode({}), std::invalid_argument);
  EXPECT_THROW(from_json("{\"kind\": 3", "file.db"), std::invalid_argument);
  TypeDescription bad;
  bad.set_kind("union");
  EXPECT_THROW(build(bad), std::invalid_argument);
}

}  // namespace
}  // namespace softloop::introspect

namespace softloop::introspect {
namespace {

// A replaying writer's samples carry the key hash RawType computes through the rebuilt type: it must equal the
// generated code's (a keyed sample without a valid key hash aborts a Fast DDS 2.9 reader).
// Found with the fuzz target: a stored or discovered type with an array of 3e8 elements made DynamicData allocate every one
// (softloop-record export hung). Such a type is refused by name before Fast DDS builds anything.
TEST(TypeDescription, ATypeWithTooManyArrayElementsIsRefused) {
  TypeDescription d = discovered("softloop::msg::Setpoint");
  EXPECT_EQ(array_elements(d), 3u);
  Member* big = d.add_members();
  big->set_id(9);
  big->set_name("image");
  big->mutable_type()->set_kind("array");
  big->mutable_type()->add_bounds(1u << 15);
  big->mutable_type()->add_bounds(1u << 15);
  big->mutable_type()->mutable_element()->set_kind("octet");
  EXPECT_EQ(array_elements(d), 3u + (1u << 30));
  const std::string refused = build_error(d);
  EXPECT_NE(refused.find("type softloop::msg::Setpoint: 1073741827 elements in fixed-size arrays, at most 1048576"),
            std::string::npos) << "built, or: " << refused;
  EXPECT_THROW(SampleDecoder{d}, std::invalid_argument);
}

// Found by libFuzzer (corpus: regression-array-dimension-0.bin): Fast DDS 2.9 makes an array dimension of 0 into
// 100 elements, so four of them were 1e8 elements to array_elements' 0, and the sample check read none.
TEST(TypeDescription, AnArrayWithoutAPositiveDimensionIsRefused) {
  for (const std::vector<std::uint32_t>& dims : {std::vector<std::uint32_t>{0, 7}, std::vector<std::uint32_t>{}}) {
    TypeDescription d = discovered("softloop::msg::Setpoint");
    Member* m = d.add_members();
    m->set_id(9);
    m->set_name("grid");
    m->mutable_type()->set_kind("array");
    for (const auto b : dims) m->mutable_type()->add_bounds(b);
    m->mutable_type()->mutable_element()->set_kind("float64");
    const std::string refused = build_error(d);
    EXPECT_NE(refused.find("type softloop::msg::Setpoint: grid: an array needs dimensions, each at least 1"),
              std::string::npos) << "built, or: " << refused;
  }
}

// Found by libFuzzer (corpus: regression-type-name-not-an-identifier.bin): Fast DDS's builder returns a null
// type, with only a log line, for a struct whose name is not an IDL identifier; the decoder then dereferenced it.
TEST(TypeDescription, ATypeFastDdsCannotBuildIsRefusedByName) {
  TypeDescription d = discovered("softloop::msg::StepAck");
  d.set_name("so$tloop::msg::StepAck");
  const std::string refused = build_error(d);
  EXPECT_NE(refused.find("type so$tloop::msg::StepAck (struct): Fast DDS cannot build it"), std::string::npos)
      << "built, or: " << refused;
  EXPECT_THROW(SampleDecoder{d}, std::invalid_argument);
}

// Found by libFuzzer (corpus: regression-sequence-of-empty-structs.bin): a sequence<RosterEntry, 32> whose element
// holds only an array of empty structs; one sample's length field (~2e9) made Fast DDS 2.9 create that many
// elements, none of which reads a byte (7 min 47 s, then out of memory).
TEST(TypeDescription, ASequenceOfElementsThatSerializeToNoBytesIsRefused) {
  const TypeDescription d = from_json(
      R"({"kind":"struct","name":"Clock","members":[{"name":"ror","type":{"kind":"sequence","bounds":[32],)"
      R"("element":{"kind":"struct","name":"RosterEntry","members":[{"name":"counts","type":{"kind":"array",)"
      R"("bounds":[7],"element":{"kind":"struct"}}}]}}}]})",
      "test");
  EXPECT_EQ(min_serialized_size(d.members(0).type().element()), 0u);
  const std::string refused = build_error(d);
  EXPECT_NE(refused.find("type Clock: ror: a sequence of elements that serialize to no bytes"), std::string::npos)
      << "built, or: " << refused;
  EXPECT_THROW(SampleDecoder{d}, std::invalid_argument);
  // every softloop type can be decoded: each sequence element takes at least one byte
  for (const char* name : {"softloop::msg::Status", "softloop::msg::RobotState", "softloop::msg::PoseMeasurement"}) {
    EXPECT_NO_THROW(check_sequence_elements(discovered(name))) << name;
  }
}

TEST(RawType, KeyHashOfARebuiltTypeEqualsTheGeneratedOne) {
  const auto d = from_json(to_json(discovered("softloop::msg::PoseMeasurement")), "test");
  RawType raw("softloop::msg::PoseMeasurement", true, 0, build(d));
  msg::PoseMeasurement p;
  p.robot_id("arm3");
  p.seq(9);
  RawSample s{serialized<msg::PoseMeasurementPubSubType>(p)};
  eprosima::fastrtps::rtps::InstanceHandle_t mine, generated;
  ASSERT_TRUE(raw.getKey(&s, &mine));
  msg::PoseMeasurementPubSubType ps;
  ASSERT_TRUE(ps.getKey(&p, &generated));
  EXPECT_EQ(mine, generated);
}

}  // namespace
}  // namespace softloop::introspect
