#include "introspect/reader_qos.hpp"

#include <gtest/gtest.h>

namespace softloop::introspect {
namespace {

TEST(ReaderQos, ReliableTransientLocalWritersGetAReliableTransientLocalKeepAllReader) {
  const auto c = choose_reader_qos({{"w1", true, Durability::transient_local, {}}, {"w2", true, Durability::persistent, {}}});
  EXPECT_TRUE(c.reliable);
  EXPECT_TRUE(c.transient_local);
  EXPECT_TRUE(c.notes.empty());
  EXPECT_EQ(c.text(), "RELIABLE TRANSIENT_LOCAL KEEP_ALL");
}

TEST(ReaderQos, OneBestEffortWriterMakesTheReaderBestEffortAndSaysWhy) {
  const auto c = choose_reader_qos({{"w1", true, Durability::transient_local, {}}, {"w2", false, Durability::transient_local, {}}});
  EXPECT_FALSE(c.reliable);
  EXPECT_TRUE(c.transient_local);
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_NE(c.notes[0].find("writer w2 is BEST_EFFORT"), std::string::npos);
}

TEST(ReaderQos, OneVolatileWriterMakesTheReaderVolatile) {
  const auto c = choose_reader_qos({{"w1", true, Durability::volatile_, {}}});
  EXPECT_TRUE(c.reliable);
  EXPECT_FALSE(c.transient_local);
  EXPECT_EQ(c.text(), "RELIABLE VOLATILE KEEP_ALL");
}

TEST(ReaderQos, EveryWritersPartitionOnce) {
  const auto c = choose_reader_qos({{"w1", true, Durability::volatile_, {"a", "b"}}, {"w2", true, Durability::volatile_, {"b", "c"}}});
  EXPECT_EQ(c.partitions, (std::vector<std::string>{"a", "b", "c"}));
}

}  // namespace
}  // namespace softloop::introspect
