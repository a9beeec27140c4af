// Many robots on one domain: with DomainOptions::robot_filter a transport's endpoints are in the robot's own
// partition and its readers read a content-filtered topic, so DDS delivers only the own robot's samples to the
// handler (the Inbox's own check never sees another robot's). Real Fast DDS in one process, on a reserved private
// domain.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <map>
#include <set>
#include <vector>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "dds/dds_transport.hpp"
#include "dds/robot_filter.hpp"
#include "introspect/observer.hpp"
#include "orchestrate/domain.hpp"

using namespace softloop;

namespace {

struct Received {
  std::mutex mutex;
  std::map<std::string, int> by_robot;
  int total() {
    std::lock_guard lock(mutex);
    int n = 0;
    for (const auto& [robot, count] : by_robot) n += count;
    return n;
  }
};

std::unique_ptr<cosim::Transport> reader(int domain, const std::string& filter, Received& r) {
  dds::DomainOptions d;
  d.domain_id = domain;
  d.robot_filter = filter;
  auto t = dds::make_transport(d);
  t->subscribe(cosim::Topic::robot_state, [&r](cosim::Message&& m) {
    std::lock_guard lock(r.mutex);
    ++r.by_robot[std::get<cosim::RobotState>(m).robot_id];
  });
  return t;
}

bool wait_for(const std::function<bool()>& done, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace

TEST(DdsRobotFilter, EachReaderGetsOnlyItsOwnRobotsSamples) {
  const int domain = static_cast<int>(orchestrate::choose_and_reserve_domain(getpid(), {}));  // free, reserved
  Received arm0, arm1, all;
  auto r0 = reader(domain, "arm0", arm0);
  auto r1 = reader(domain, "arm1", arm1);
  auto r_all = reader(domain, "", all);
  dds::DomainOptions d;
  d.domain_id = domain;
  auto writer = dds::make_transport(d);
  writer->advertise(cosim::Topic::robot_state);
  // arm0: 5 states, arm1: 3, arm2 (nobody's): 4, interleaved; TRANSIENT_LOCAL keeps them for late matches
  int seq = 0;
  for (const char* robot : {"arm0", "arm1", "arm2", "arm0", "arm2", "arm1", "arm0", "arm2", "arm0", "arm1", "arm2", "arm0"}) {
    cosim::RobotState s;
    s.robot_id = robot;
    s.seq = static_cast<std::uint64_t>(seq++);
    s.tension = {1.0, 2.0, 3.0};
    writer->publish(s);
  }
  ASSERT_TRUE(wait_for([&] { return all.total() == 12 && arm0.total() == 5 && arm1.total() == 3; },
                       std::chrono::seconds(10)))
      << "all " << all.total() << ", arm0 " << arm0.total() << ", arm1 " << arm1.total();
  // nothing else arrives later
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(arm0.by_robot, (std::map<std::string, int>{{"arm0", 5}}));
  EXPECT_EQ(arm1.by_robot, (std::map<std::string, int>{{"arm1", 3}}));
  EXPECT_EQ(all.by_robot, (std::map<std::string, int>{{"arm0", 5}, {"arm1", 3}, {"arm2", 4}}));
  for (auto* t : {r0.get(), r1.get(), r_all.get(), writer.get()}) t->close();
}

TEST(DdsRobotFilter, RobotsWritersReachTheirOwnRobotsReadersAndTheUnfilteredOnes) {
  const int domain = static_cast<int>(orchestrate::choose_and_reserve_domain(getpid(), {}));
  Received arm0, arm1, all;
  auto r0 = reader(domain, "arm0", arm0);
  auto r1 = reader(domain, "arm1", arm1);
  auto r_all = reader(domain, "", all);
  std::vector<std::unique_ptr<cosim::Transport>> writers;
  for (const char* robot : {"arm0", "arm1"}) {
    dds::DomainOptions d;
    d.domain_id = domain;
    d.robot_filter = robot;
    writers.push_back(dds::make_transport(d));
    writers.back()->advertise(cosim::Topic::robot_state);
    for (int k = 0; k < (robot == std::string("arm0") ? 4 : 2); ++k) {
      cosim::RobotState s;
      s.robot_id = robot;
      s.seq = static_cast<std::uint64_t>(k);
      s.tension = {1.0, 2.0, 3.0};
      writers.back()->publish(s);
    }
  }
  ASSERT_TRUE(wait_for([&] { return all.total() == 6 && arm0.total() == 4 && arm1.total() == 2; },
                       std::chrono::seconds(10)))
      << "all " << all.total() << ", arm0 " << arm0.total() << ", arm1 " << arm1.total();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(arm0.by_robot, (std::map<std::string, int>{{"arm0", 4}}));
  EXPECT_EQ(arm1.by_robot, (std::map<std::string, int>{{"arm1", 2}}));
  EXPECT_EQ(all.by_robot, (std::map<std::string, int>{{"arm0", 4}, {"arm1", 2}}));

  // the isolation is in matching, not only in the filter: each robot's endpoints are in its own partition, the
  // unfiltered reader in the wildcard one (what discovery announces, seen by a third participant)
  introspect::Observer observer(domain, "robot-filter-test");
  std::map<std::string, std::vector<std::string>> partitions;  // writer/reader GUID => partitions
  ASSERT_TRUE(wait_for([&] {
    partitions.clear();
    for (const auto& e : observer.endpoints()) {
      if (e.topic == "softloop/RobotState") partitions[(e.writer ? "w " : "r ") + e.guid] = e.qos.partitions;
    }
    return partitions.size() == 5;
  }, std::chrono::seconds(10))) << partitions.size() << " RobotState endpoints";
  std::multiset<std::string> seen;
  for (const auto& [endpoint, p] : partitions) {
    ASSERT_EQ(p.size(), 1u) << endpoint;
    seen.insert(endpoint.substr(0, 2) + p.front());
  }
  EXPECT_EQ(seen, (std::multiset<std::string>{"w softloop.robot.arm0", "w softloop.robot.arm1", "r softloop.robot.arm0",
                                              "r softloop.robot.arm1", "r *"}));
  observer.close();
  for (auto& t : writers) t->close();
  for (auto* t : {r0.get(), r1.get(), r_all.get()}) t->close();
}

TEST(DdsRobotFilter, RefusesARobotIdWithAQuote) {
  dds::DomainOptions d;
  d.domain_id = 1;  // refused before any participant is made
  d.robot_filter = "arm'0";
  try {
    dds::make_transport(d);
    FAIL() << "a robot id with a quote was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("robot id \"arm'0\": must not contain a quote"), std::string::npos) << e.what();
  }
}
