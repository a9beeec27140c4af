// The robot-id content filter without a network: robot_id read from the bytes the generated code serializes (both
// byte orders), malformed bytes refused, and the factory's expression and parameter checks.
#include "dds/robot_filter.hpp"

#include <vector>

#include <dds/softloop.h>
#include <dds/softloopPubSubTypes.h>
#include <fastdds/dds/core/StackAllocatedSequence.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include "../serialized.hpp"

namespace softloop::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

using softloop::test_support::serialized;

TEST(RobotIdFilter, ReadsTheRobotIdOfEverySoftloopType) {
  msg::TendonCommand c;
  c.robot_id("arm7");
  c.tension({1.0, 2.0, 3.0});
  auto bytes = serialized<msg::TendonCommandPubSubType>(c);
  EXPECT_EQ(robot_id_of(bytes.data(), bytes.size()), "arm7");
  msg::RobotState s;
  s.robot_id("a-robot-id-of-thirty-one-chars!");
  bytes = serialized<msg::RobotStatePubSubType>(s);
  EXPECT_EQ(robot_id_of(bytes.data(), bytes.size()), "a-robot-id-of-thirty-one-chars!");
  // big endian (CDR_BE): the length 5 in network order
  const std::vector<std::uint8_t> be{0, 0, 0, 0, 0, 0, 0, 5, 'a', 'r', 'm', '0', 0};
  EXPECT_EQ(robot_id_of(be.data(), be.size()), "arm0");
}

TEST(RobotIdFilter, MalformedBytesHoldNoRobotId) {
  const std::vector<std::uint8_t> ok{0, 1, 0, 0, 5, 0, 0, 0, 'a', 'r', 'm', '0', 0};
  ASSERT_EQ(robot_id_of(ok.data(), ok.size()), "arm0");
  for (std::size_t n = 0; n < ok.size(); ++n) EXPECT_FALSE(robot_id_of(ok.data(), n)) << n << " bytes";
  auto b = ok;
  b[0] = 1;  // an encapsulation other than CDR / CDR_LE (e.g. PL_CDR)
  EXPECT_FALSE(robot_id_of(b.data(), b.size()));
  b = ok;
  b[4] = 6;  // the length runs past the end
  EXPECT_FALSE(robot_id_of(b.data(), b.size()));
  b = ok;
  b[12] = 'x';  // no NUL where the length says
  EXPECT_FALSE(robot_id_of(b.data(), b.size()));
  b = ok;
  b[4] = 0;  // a zero length (a CDR string holds at least its NUL)
  EXPECT_FALSE(robot_id_of(b.data(), b.size()));
  EXPECT_FALSE(robot_id_of(nullptr, 13));
}

fdds::IContentFilter* make(const char* cls, const char* expression, std::vector<const char*> params, ReturnCode_t& rc) {
  fdds::StackAllocatedSequence<const char*, 4> seq;
  seq.length(static_cast<fdds::LoanableCollection::size_type>(params.size()));
  for (std::size_t i = 0; i < params.size(); ++i) seq[static_cast<fdds::LoanableCollection::size_type>(i)] = params[i];
  fdds::IContentFilter* filter = nullptr;
  rc = RobotFilterFactory::instance().create_content_filter(cls, "softloop::msg::TendonCommand", nullptr, expression,
                                                             seq, filter);
  return filter;
}

TEST(RobotIdFilter, PassesOnlyItsRobotsSamples) {
  ReturnCode_t rc;
  fdds::IContentFilter* f = make(kRobotFilterClass, kRobotFilterExpression, {"'arm0'"}, rc);
  ASSERT_EQ(rc, ReturnCode_t::RETCODE_OK);
  ASSERT_NE(f, nullptr);
  msg::TendonCommand c;
  const fdds::IContentFilter::FilterSampleInfo info{};
  const fdds::IContentFilter::GUID_t reader{};
  for (const char* id : {"arm0", "arm00", "arm", "arm1", ""}) {
    c.robot_id(id);
    auto bytes = serialized<msg::TendonCommandPubSubType>(c);
    eprosima::fastrtps::rtps::SerializedPayload_t p(static_cast<std::uint32_t>(bytes.size()));
    std::copy(bytes.begin(), bytes.end(), p.data);
    p.length = static_cast<std::uint32_t>(bytes.size());
    EXPECT_EQ(f->evaluate(p, info, reader), std::string(id) == "arm0") << id;
  }
  EXPECT_EQ(RobotFilterFactory::instance().delete_content_filter(kRobotFilterClass, f), ReturnCode_t::RETCODE_OK);
}

TEST(RobotIdFilter, RefusesAnyOtherClassExpressionOrParameter) {
  ReturnCode_t rc;
  EXPECT_EQ(make("DDSSQL", kRobotFilterExpression, {"'arm0'"}, rc), nullptr);
  EXPECT_EQ(rc, ReturnCode_t::RETCODE_BAD_PARAMETER);
  EXPECT_EQ(make(kRobotFilterClass, "robot_id <> %0", {"'arm0'"}, rc), nullptr);
  EXPECT_EQ(rc, ReturnCode_t::RETCODE_BAD_PARAMETER);
  for (const std::vector<const char*>& params : std::vector<std::vector<const char*>>{
           {}, {"arm0"}, {"''"}, {"'ar'm0'"}, {"'arm0'", "'arm1'"}, {"'a-robot-id-of-thirty-two-chars!!'"}}) {
    EXPECT_EQ(make(kRobotFilterClass, kRobotFilterExpression, params, rc), nullptr) << params.size();
    EXPECT_EQ(rc, ReturnCode_t::RETCODE_BAD_PARAMETER);
  }
}

}  // namespace
}  // namespace softloop::dds
