// introspect::cdr_fault against Fast DDS itself: on every truncation and on single-byte mutations of samples of
// softloop's types, cdr_fault passes exactly the bytes Fast DDS 2.9's DynamicData deserializes without throwing.
// And a decoder handed truncated samples no longer leaks what Fast DDS was building.
#include "introspect/cdr_check.hpp"

#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>

#include <dds/softloop.h>
#include <dds/softloopPubSubTypes.h>
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicDataPtr.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <gtest/gtest.h>

#include "../serialized.hpp"
#include "discovered.hpp"

#include "introspect/sample_decoder.hpp"
#include "introspect/type_description.hpp"

namespace softloop::introspect {
namespace {

namespace t = eprosima::fastrtps::types;
using softloop::test_support::discovered;
using softloop::test_support::serialized;

// Fast DDS's verdict, into a fresh DynamicData.
bool fast_dds_reads(const t::DynamicType_ptr& type, const std::vector<std::uint8_t>& bytes) {
  t::DynamicPubSubType pubsub(type);
  t::DynamicData_ptr data(t::DynamicDataFactory::get_instance()->create_data(type));
  eprosima::fastrtps::rtps::SerializedPayload_t p(static_cast<std::uint32_t>(bytes.size() + 1));
  std::copy(bytes.begin(), bytes.end(), p.data);
  p.length = static_cast<std::uint32_t>(bytes.size());
  try {
    return pubsub.deserialize(&p, data.get());
  } catch (...) {
    return false;
  }
}

// Fast DDS's verdicts on each of `samples`, found in a child process: each sample it cannot read leaks an
// element, and at exit its factory's teardown trips over those leaks (a heap corruption in this test's first
// version). The child leaves with _exit, before that teardown.
std::vector<bool> fast_dds_verdicts(const t::DynamicType_ptr& type, const std::vector<std::vector<std::uint8_t>>& samples) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    for (const auto& b : samples) {
      const char v = fast_dds_reads(type, b) ? 1 : 0;
      if (write(fd[1], &v, 1) != 1) _exit(2);
    }
    _exit(0);
  }
  close(fd[1]);
  std::vector<bool> verdicts;
  char v = 0;
  while (read(fd[0], &v, 1) == 1) verdicts.push_back(v == 1);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the child judging with Fast DDS failed";
  return verdicts;
}

// Every truncation, and every byte set to each of a few values, of `bytes`: both verdicts agree.
void expect_agreement(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  const TypeDescription d = discovered(name);
  std::vector<std::vector<std::uint8_t>> samples{bytes};
  std::vector<std::string> what{"as serialized"};
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    samples.emplace_back(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    what.push_back("truncated to " + std::to_string(n));
  }
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (const std::uint8_t v : {0x00, 0x01, 0x02, 0x05, 0x41, 0x80, 0xff}) {
      samples.push_back(bytes);
      samples.back()[i] = v;
      what.push_back("byte " + std::to_string(i) + " = " + std::to_string(v));
    }
  }
  const auto fast = fast_dds_verdicts(build(d), samples);
  ASSERT_EQ(fast.size(), samples.size());
  std::size_t readable = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto fault = cdr_fault(d, samples[i].data(), samples[i].size());
    readable += fast[i];
    EXPECT_EQ(!fault.has_value(), fast[i]) << name << ", " << what[i] << ": " << fault.value_or("no fault");
  }
  // both outcomes occur: the comparison is not vacuous
  EXPECT_GT(readable, 0u) << name;
  EXPECT_LT(readable, samples.size()) << name;
}

msg::Clock clock_with_roster() {
  msg::Clock c;
  c.robot_id("arm2");
  c.step(17);
  c.lockstep(true);
  msg::RosterEntry a, b;
  a.name("sensing");
  a.stage(1);
  a.counts({1, 2, 3, 4, 5});
  b.name("controller7");  // odd lengths move the alignment of what follows
  b.stage(2);
  c.roster({a, b});
  c.real_time_factor(0.5);
  return c;
}

TEST(CdrCheck, AgreesWithFastDdsOnEverySoftloopTypeTruncatedAndMutated) {
  msg::RobotState s;
  s.robot_id("arm");
  s.q({0.1, 0.2, 0.3});
  s.q_dot({1.0});
  s.tension({3.0, 0.5, 0.25});
  s.solver_message("ok");
  s.outside_model_domain(true);
  expect_agreement("softloop::msg::RobotState", serialized<msg::RobotStatePubSubType>(s));
  auto clock = clock_with_roster();
  expect_agreement("softloop::msg::Clock", serialized<msg::ClockPubSubType>(clock));
  msg::TendonCommand c;
  c.robot_id("r1");
  c.source("x");
  c.tension({1.0, 2.0});
  expect_agreement("softloop::msg::TendonCommand", serialized<msg::TendonCommandPubSubType>(c));
  msg::ModelUpdate m;
  m.model({1, 2, 3, 4, 5, 6, 7});
  expect_agreement("softloop::msg::ModelUpdate", serialized<msg::ModelUpdatePubSubType>(m));
  msg::Status st;
  st.participant("physics");
  st.message("a status");
  expect_agreement("softloop::msg::Status", serialized<msg::StatusPubSubType>(st));
  msg::PoseMeasurement p;
  p.robot_id("arm0");
  expect_agreement("softloop::msg::PoseMeasurement", serialized<msg::PoseMeasurementPubSubType>(p));
}

TEST(CdrCheck, NamesTheMemberWhereTheBytesStop) {
  auto clock = clock_with_roster();
  auto bytes = serialized<msg::ClockPubSubType>(clock);
  const TypeDescription d = discovered("softloop::msg::Clock");
  EXPECT_EQ(cdr_fault(d, bytes.data(), bytes.size()), std::nullopt);
  // the second roster entry's name, "controller7": its length field (12, little-endian) says 200
  const std::string name = "controller7";
  const auto at = std::search(bytes.begin(), bytes.end(), name.begin(), name.end()) - bytes.begin();
  ASSERT_EQ(bytes[static_cast<std::size_t>(at) - 4], 12u);
  auto long_name = bytes;
  long_name[static_cast<std::size_t>(at) - 4] = 200;
  EXPECT_EQ(cdr_fault(d, long_name.data(), long_name.size()),
            "at byte " + std::to_string(at) + ", member roster[1].name (string): a string of 200 bytes, " +
                std::to_string(bytes.size() - static_cast<std::size_t>(at)) + " left");
  bytes.resize(bytes.size() - 8);
  EXPECT_EQ(cdr_fault(d, bytes.data(), bytes.size()),
            "at byte " + std::to_string(bytes.size()) + ", member real_time_factor (float64): 8 bytes needed, 0 left");
  // a count the bytes left cannot hold is refused before its elements are walked
  auto roster = bytes;
  roster.resize(roster.size() - 100);
  EXPECT_NE(cdr_fault(d, roster.data(), roster.size())->find("member roster: 2 elements of at least 75 bytes"),
            std::string::npos);
  EXPECT_EQ(cdr_fault(d, bytes.data(), 3), "3 bytes: no 4-byte encapsulation header");
  bytes[1] = 9;
  EXPECT_NE(cdr_fault(d, bytes.data(), bytes.size())->find("byte 1 is 9"), std::string::npos);
  SampleDecoder decoder(d);
  bytes[1] = 1;
  try {
    decoder.decode(bytes);
    FAIL() << "decoded a truncated Clock";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("are not a sample of softloop::msg::Clock: at byte "), std::string::npos) << e.what();
  }
}

#if defined(__SANITIZE_ADDRESS__)
// (declared here: GCC does not ship sanitizer/allocator_interface.h; libasan exports it)
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
long heap_in_use() { return static_cast<long>(__sanitizer_get_current_allocated_bytes()); }
#else
long heap_in_use() { return static_cast<long>(mallinfo2().uordblks); }  // glibc: bytes in allocated chunks
#endif

// Before the check, each of these decodes leaked the RosterEntry Fast DDS was reading: 3.6 MB after 1000 samples.
TEST(CdrCheck, TruncatedSamplesOfASequenceOfStructsLeakNothing) {
  auto clock = clock_with_roster();
  auto bytes = serialized<msg::ClockPubSubType>(clock);
  bytes.resize(bytes.size() - 16);
  SampleDecoder decoder(discovered("softloop::msg::Clock"));
  EXPECT_THROW(decoder.decode(bytes), std::invalid_argument);  // first use: lazily built state
  const long before = heap_in_use();
  for (int i = 0; i < 1000; ++i) EXPECT_THROW(decoder.decode(bytes), std::invalid_argument);
  EXPECT_LT(heap_in_use() - before, 64 * 1024) << "bytes still allocated after 1000 truncated samples";
}

}  // namespace
}  // namespace softloop::introspect
