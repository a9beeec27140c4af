#include "cosim/input_cadence.hpp"

#include <gtest/gtest.h>

namespace softloop::cosim {
namespace {

constexpr SimTime kMs = 1'000'000;

TEST(InputCadence, UnknownUntilTwoStampsThenDueEveryPeriod) {
  InputCadence c;
  EXPECT_TRUE(c.due(0));
  c.taken(0);
  EXPECT_TRUE(c.due(10 * kMs));
  c.taken(10 * kMs);
  EXPECT_TRUE(c.due(20 * kMs));
  EXPECT_TRUE(c.due(30 * kMs));  // a step skipped: still on the upstream's grid
  EXPECT_FALSE(c.due(25 * kMs));
  EXPECT_FALSE(c.due(10 * kMs));  // taken already
}

TEST(InputCadence, ASlowerUpstreamIsDueOnlyAtItsOwnInstants) {
  // poses at 25 Hz, a participant stepping at 100 Hz
  InputCadence c;
  c.taken(0);
  c.taken(40 * kMs);
  EXPECT_FALSE(c.due(50 * kMs));
  EXPECT_FALSE(c.due(60 * kMs));
  EXPECT_FALSE(c.due(70 * kMs));
  EXPECT_TRUE(c.due(80 * kMs));
}

TEST(InputCadence, AFasterUpstreamIsDueAtEveryStep) {
  // poses at 1 kHz, a participant acting every 10 ms: it took 9 and 10 ms at its last step
  InputCadence c;
  c.taken(9 * kMs);
  c.taken(10 * kMs);
  EXPECT_TRUE(c.due(20 * kMs));
}

TEST(InputCadence, TheRoundingOfARateGridIsAllowed) {
  // 30 Hz: instants 33 333 333 ns and 66 666 667 ns apart by one nanosecond more
  InputCadence c;
  c.taken(33'333'333);
  c.taken(66'666'667);
  EXPECT_TRUE(c.due(100'000'000));
  EXPECT_TRUE(c.due(1'000'000'000));
  EXPECT_FALSE(c.due(83'333'333));
}

TEST(InputCadence, AMissedInputIsNotDueUntilANewerSampleIsTaken) {
  InputCadence c;
  c.taken(0);
  c.taken(10 * kMs);
  c.missed();  // the upstream stopped after 10 ms
  EXPECT_FALSE(c.due(20 * kMs));
  EXPECT_FALSE(c.due(30 * kMs));
  c.taken(10 * kMs);  // an old stamp changes nothing
  EXPECT_FALSE(c.due(30 * kMs));
  c.taken(30 * kMs);  // it is back; the gap makes the period 20 ms until the next sample
  EXPECT_FALSE(c.due(40 * kMs));
  EXPECT_TRUE(c.due(50 * kMs));
  c.taken(40 * kMs);
  EXPECT_TRUE(c.due(50 * kMs));
}

}  // namespace
}  // namespace softloop::cosim
