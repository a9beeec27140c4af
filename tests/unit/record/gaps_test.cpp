#include "record/gaps.hpp"

#include <gtest/gtest.h>

namespace softloop::record {
namespace {

TEST(GapDetector, ContiguousSequencesHaveNoGap) {
  GapDetector g;
  for (int s = 1; s <= 100; ++s) EXPECT_FALSE(g.observe("w", s));
  EXPECT_EQ(g.gaps(), 0u);
  EXPECT_EQ(g.lost(), 0u);
}

TEST(GapDetector, AJumpIsAGapOfTheMissingNumbers) {
  GapDetector g;
  g.observe("w", 1);
  g.observe("w", 2);
  const auto gap = g.observe("w", 6);
  ASSERT_TRUE(gap);
  EXPECT_EQ(gap->writer_guid, "w");
  EXPECT_EQ(gap->first_missing, 3);
  EXPECT_EQ(gap->last_missing, 5);
  EXPECT_EQ(gap->count(), 3);
  EXPECT_FALSE(g.observe("w", 7));
  EXPECT_TRUE(g.observe("w", 9));
  EXPECT_EQ(g.gaps(), 2u);
  EXPECT_EQ(g.lost(), 4u);
}

TEST(GapDetector, TheFirstSampleOfAWriterIsItsBaselineAndWritersAreIndependent) {
  GapDetector g;
  EXPECT_FALSE(g.observe("late", 500));  // joined late: what came before is not lost by the recorder
  EXPECT_FALSE(g.observe("other", 1));
  EXPECT_FALSE(g.observe("late", 501));
  EXPECT_FALSE(g.observe("other", 2));
  EXPECT_EQ(g.writers(), 2u);
  EXPECT_EQ(g.gaps(), 0u);
}

TEST(GapDetector, RepeatsAndOlderNumbersAreCountedNotGaps) {
  GapDetector g;
  g.observe("w", 5);
  EXPECT_FALSE(g.observe("w", 5));
  EXPECT_FALSE(g.observe("w", 3));
  EXPECT_EQ(g.out_of_order(), 2u);
  EXPECT_FALSE(g.observe("w", 6));
  EXPECT_EQ(g.gaps(), 0u);
}

}  // namespace
}  // namespace softloop::record
