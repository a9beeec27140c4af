// Peers: lost, ended, back and duplicate processes from Status samples and liveliness events, without a bus.
#include "cosim/peers.hpp"

#include <gtest/gtest.h>

namespace softloop::cosim {
namespace {

using Clock = std::chrono::steady_clock;

Status status_of(const std::string& name, std::uint64_t instance, std::int64_t started_ns, std::uint32_t pid = 100) {
  Status s;
  s.robot_id = "arm0";
  s.participant = name;
  s.instance = instance;
  s.started_ns = started_ns;
  s.pid = pid;
  s.host = "lab";
  s.state = ParticipantState::running;
  return s;
}

Transport::PeerLost lost_of(const Status& s) { return {s.robot_id, s.participant, s.instance, false}; }

TEST(Peers, ALostProcessIsDownUntilANewInstanceComesBack) {
  Peers p;
  const auto now = Clock::now();
  const Status a = status_of("controller", 1, 1000, 41);
  EXPECT_TRUE(p.on_status(a, now));
  EXPECT_TRUE(p.take_events().empty());
  p.on_lost(lost_of(a), now);
  auto e = p.take_events();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].kind, PeerEvent::Kind::lost);
  const std::string why = *p.down_reason("controller");
  EXPECT_NE(why.find("controller (pid 41 on host lab"), std::string::npos) << why;
  EXPECT_NE(why.find("lost: its liveliness lease expired"), std::string::npos) << why;
  // a second loss report of the same writer changes nothing
  p.on_lost(lost_of(a), now);
  EXPECT_TRUE(p.take_events().empty());
  const Status b = status_of("controller", 2, 5000, 42);
  EXPECT_TRUE(p.on_status(b, now));
  e = p.take_events();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].kind, PeerEvent::Kind::back);
  EXPECT_EQ(e[0].status.pid, 42u);
  ASSERT_TRUE(e[0].previous);
  EXPECT_EQ(e[0].previous->pid, 41u);
  EXPECT_FALSE(p.down_reason("controller"));
}

TEST(Peers, ALossOfAnOlderInstanceDoesNotTouchTheCurrentOne) {
  Peers p;
  const auto now = Clock::now();
  const Status a = status_of("sensing", 1, 1000);
  const Status b = status_of("sensing", 2, 2000);
  p.on_status(a, now);
  p.on_lost(lost_of(a), now);
  p.on_status(b, now);
  (void)p.take_events();
  p.on_lost({"arm0", "sensing", 1, true}, now);  // the old writer unmatched later (participant lease)
  EXPECT_TRUE(p.take_events().empty());
  EXPECT_FALSE(p.down_reason("sensing"));
}

TEST(Peers, AStoppedProcessIsEndedAndAGoodbyeIsNotALoss) {
  Peers p;
  const auto now = Clock::now();
  Status a = status_of("sensing", 1, 1000);
  p.on_status(a, now);
  a.state = ParticipantState::stopped;
  a.message = "stopped at step 7";
  p.on_status(a, now);
  auto e = p.take_events();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].kind, PeerEvent::Kind::ended);
  EXPECT_NE(p.down_reason("sensing")->find("stopped: stopped at step 7"), std::string::npos);
  p.on_lost({"arm0", "sensing", 1, true}, now);  // its endpoints go away after the goodbye
  EXPECT_TRUE(p.take_events().empty());
}

TEST(Peers, OfTwoLiveProcessesWithOneNameTheOlderIsCurrentWhicheverCameFirst) {
  Peers p;
  const auto now = Clock::now();
  const Status young = status_of("sensing", 2, 9000, 52);
  const Status old = status_of("sensing", 1, 1000, 51);
  EXPECT_TRUE(p.on_status(young, now));
  EXPECT_TRUE(p.on_status(old, now));   // the older one takes over as current
  EXPECT_FALSE(p.on_status(young, now));  // the younger one's later samples are not the current process'
  auto e = p.take_events();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].kind, PeerEvent::Kind::duplicate);
  EXPECT_EQ(e[0].status.pid, 52u);
  EXPECT_EQ(e[0].previous->pid, 51u);
  const std::string text = describe(e[0]);
  EXPECT_NE(text.find("a second sensing (pid 52"), std::string::npos) << text;
  EXPECT_NE(text.find("besides pid 51"), std::string::npos) << text;
  // the younger one leaves: nothing is down
  p.on_lost(lost_of(young), now);
  EXPECT_TRUE(p.take_events().empty());
  EXPECT_FALSE(p.down_reason("sensing"));
}

TEST(Peers, TheYoungerOfTwoProcessesWithItsOwnNameIsRefused) {
  const auto now = Clock::now();
  const Status me = status_of("sensing", 7, 5000, 70);
  Peers older_view, younger_view;
  younger_view.set_self(me);
  younger_view.on_status(me, now);                            // its own Status, looped back
  EXPECT_FALSE(younger_view.refusal());
  younger_view.on_status(status_of("sensing", 3, 1000, 30), now);  // one that started earlier
  const auto why = younger_view.refusal();
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("another sensing for robot arm0 is already running (pid 30 on host lab"), std::string::npos) << *why;
  EXPECT_NE(why->find("this one (pid 70 on host lab"), std::string::npos) << *why;
  // the older one sees a younger rival and stays
  older_view.set_self(status_of("sensing", 3, 1000, 30));
  older_view.on_status(me, now);
  EXPECT_FALSE(older_view.refusal());
  ASSERT_EQ(older_view.younger_rivals().size(), 1u);
  EXPECT_EQ(older_view.take_events().size(), 1u);
  // the rival's death clears it
  older_view.on_lost(lost_of(me), now);
  EXPECT_TRUE(older_view.younger_rivals().empty());
}

TEST(Peers, AHungProcessWhoseLivelinessReturnsIsBack) {
  Peers p;
  const auto now = Clock::now();
  const Status a = status_of("planner", 4, 1000);
  p.on_status(a, now);
  p.on_lost(lost_of(a), now);
  p.on_status(a, now);  // the same instance publishes again
  auto e = p.take_events();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[1].kind, PeerEvent::Kind::back);
  EXPECT_FALSE(p.down_reason("planner"));
}

}  // namespace
}  // namespace softloop::cosim
