// The discovered-type path without a network: the TypeObject fastddsgen generates for softloop's own types (the
// one a writer announces) -> DynamicType -> TypeDescription -> JSON -> rebuilt DynamicType, which must decode
// the bytes the generated code serializes, to the exact values.
#include "introspect/type_description.hpp"

#include <cstring>

#include <dds/softloop.h>
#include <dds/softloopPubSubTypes.h>
#include <dds/softloopTypeObject.h>
#include <fastrtps/types/TypeObjectFactory.h>
#include <gtest/gtest.h>

#include "introspect/sample_decoder.hpp"

namespace softloop::introspect {
namespace {

namespace t = eprosima::fastrtps::types;

TypeDescription discovered(const std::string& name) {
  static const bool once = (registersoftloopTypes(), true);
  (void)once;
  auto* f = t::TypeObjectFactory::get_instance();
  const t::TypeIdentifier* id = f->get_type_identifier_trying_complete(name);
  const t::TypeObject* obj = f->get_type_object(id);
  return describe(f->build_dynamic_type(name, id, obj));
}

template <class PubSub, class Msg>
std::vector<std::uint8_t> serialize(Msg& m) {
  PubSub ps;
  eprosima::fastrtps::rtps::SerializedPayload_t p(ps.getSerializedSizeProvider(&m)());
  EXPECT_TRUE(ps.serialize(&m, &p));
  return std::vector<std::uint8_t>(p.data, p.data + p.length);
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
  const auto out = decoder.decode(serialize<msg::RobotStatePubSubType>(s));
  EXPECT_EQ(field(out, "robot_id"), "arm7");
  EXPECT_EQ(field(out, "seq"), "42");
  EXPECT_EQ(field(out, "sim_time_ns"), "-1234567890123");
  EXPECT_EQ(std::stod(field(out, "tip_position[0]")), 1.0 / 7.0);  // 17 digits round-trip
  EXPECT_EQ(field(out, "q"), "0.10000000000000001 0.33333333333333331 -1.9999999999999999e-308");
  EXPECT_EQ(field(out, "q_dot"), "");
  EXPECT_EQ(field(out, "tension"), "3 0.5");
  EXPECT_EQ(field(out, "solver_status"), "SOLVER_NON_FINITE");
  EXPECT_EQ(field(out, "solver_message"), "NaN, at step 3");
  EXPECT_EQ(out.json.substr(0, 35), "{\"robot_id\":\"arm7\",\"seq\":42,\"sim_ti");

  std::string robot;
  std::optional<std::int64_t> sim;
  EXPECT_TRUE(decoder.index(serialize<msg::RobotStatePubSubType>(s), robot, sim));
  EXPECT_EQ(robot, "arm7");
  EXPECT_EQ(sim, -1234567890123LL);
}

TEST(TypeDescription, NestedStructsAndSequencesOfStructs) {
  const auto d = discovered("softloop::msg::Clock");
  EXPECT_NE(to_idl(d).find("sequence<softloop::msg::RosterEntry, 16> roster;"), std::string::npos) << to_idl(d);
  EXPECT_NE(to_idl(d).find("struct softloop::msg::RosterEntry {"), std::string::npos);
  msg::Clock c;
  c.robot_id("a");
  msg::RosterEntry e;
  e.name("sensing");
  e.stage(1);
  e.counts({1, 2, 3, 4, 5});
  c.roster({e});
  SampleDecoder decoder(d);
  const auto out = decoder.decode(serialize<msg::ClockPubSubType>(c));
  EXPECT_EQ(field(out, "roster"), "[{\"name\":\"sensing\",\"stage\":1,\"counts\":[1,2,3,4,5]}]");
}

TEST(TypeDescription, TruncatedBytesAreRefusedNotCrashed) {
  SampleDecoder decoder(discovered("softloop::msg::PoseMeasurement"));
  msg::PoseMeasurement p;
  auto bytes = serialize<msg::PoseMeasurementPubSubType>(p);
  bytes.resize(10);
  EXPECT_THROW(decoder.decode(bytes), std::invalid_argument);
  EXPECT_THROW(from_json("{\"kind\": 3", "file.db"), std::invalid_argument);
  TypeDescription bad;
  bad.set_kind("union");
  EXPECT_THROW(build(bad), std::invalid_argument);
}

}  // namespace
}  // namespace softloop::introspect
