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

TEST(ReaderQos, EveryWritersPartitionOnceAndTheWildcard) {
  const auto c = choose_reader_qos({{"w1", true, Durability::volatile_, {"a", "b"}}, {"w2", true, Durability::volatile_, {"b", "c"}}});
  EXPECT_EQ(c.partitions, (std::vector<std::string>{"a", "b", "c", "*"}));  // "*": the partitions of writers to come
}

TEST(ReaderQos, WithoutWritersTheWeakestReaderRequestMatchesEveryWriterTheReadersWill) {
  const auto strong = choose_reader_qos_from_readers({{"r1", true, Durability::transient_local, {"p"}}});
  EXPECT_EQ(strong.text(), "RELIABLE TRANSIENT_LOCAL KEEP_ALL partition=p partition=*");
  ASSERT_EQ(strong.notes.size(), 1u);
  EXPECT_NE(strong.notes[0].find("no writer yet"), std::string::npos);

  const auto weak = choose_reader_qos_from_readers({{"r1", true, Durability::transient_local, {}},
                                                    {"r2", false, Durability::volatile_, {}}});
  EXPECT_EQ(weak.text(), "BEST_EFFORT VOLATILE KEEP_ALL");
  ASSERT_EQ(weak.notes.size(), 3u);
  EXPECT_NE(weak.notes[1].find("reader r2 requests BEST_EFFORT"), std::string::npos);
  EXPECT_NE(weak.notes[2].find("reader r2 requests VOLATILE"), std::string::npos);
}

TEST(ReaderQos, ARateMeasurementReadsBestEffortVolatileAndSaysWhatItGaveUp) {
  const auto matched = choose_reader_qos({{"w1", true, Durability::transient_local, {"p"}}});
  const auto live = live_only(matched);
  EXPECT_EQ(live.text(), "BEST_EFFORT VOLATILE KEEP_ALL partition=p partition=*");
  ASSERT_EQ(live.notes.size(), 1u);
  EXPECT_NE(live.notes[0].find("instead of RELIABLE TRANSIENT_LOCAL KEEP_ALL partition=p partition=*"), std::string::npos);
  EXPECT_NE(live.notes[0].find("--reliable"), std::string::npos);

  // nothing to give up: no note
  const auto weak_matched = choose_reader_qos({{"w1", false, Durability::volatile_, {}}});
  const auto weak = live_only(weak_matched);
  EXPECT_EQ(weak.text(), "BEST_EFFORT VOLATILE KEEP_ALL");
  EXPECT_EQ(weak.notes, weak_matched.notes);
}

}  // namespace
}  // namespace softloop::introspect
