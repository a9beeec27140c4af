#include "orchestrate/domain.hpp"

#include <fstream>
#include <set>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

namespace softloop::orchestrate {
namespace {

pid_t dead_pid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return child;
}

TEST(Domain, NeverZeroAndEveryCandidateOnce) {
  const auto nothing_busy = [](unsigned) { return false; };
  EXPECT_EQ(pick_domain(0, nothing_busy), 1u);
  EXPECT_EQ(pick_domain(231, nothing_busy), 232u);
  EXPECT_EQ(pick_domain(232, nothing_busy), 1u);   // 232 % 232 = 0 -> domain 1, not 0
  EXPECT_EQ(pick_domain(233 * 232, nothing_busy), 1u);
  std::set<unsigned> asked;
  EXPECT_THROW(pick_domain(5, [&](unsigned d) {
                 asked.insert(d);
                 return true;
               }),
               std::runtime_error);
  EXPECT_EQ(asked.size(), kMaxDomain);
  EXPECT_EQ(*asked.begin(), 1u);
  EXPECT_EQ(*asked.rbegin(), kMaxDomain);
  // busy ones are skipped, wrapping past 232 to 1
  EXPECT_EQ(pick_domain(231, [](unsigned d) { return d == 232; }), 1u);
  EXPECT_EQ(pick_domain(9, [](unsigned d) { return d == 10 || d == 11; }), 12u);
}

TEST(Domain, ShmPortFilesNameTheirDomain) {
  // port 7400 + 250 d + offset
  EXPECT_EQ(domains_with_shm_ports({"fastrtps_port7400", "fastrtps_port7413_el", "sem.fastrtps_port7650_mutex",
                                    "fastrtps_port9161", "fastrtps_abc", "other"}),
            (std::set<unsigned>{0, 7}));
}

TEST(Domain, AReservationOfALiveProcessIsRespectedAStaleOneReplaced) {
  test::TempDir dir("domain");
  const std::string d = dir.path.string();
  const pid_t self = getpid(), other = getppid();  // the parent (ctest) is alive
  EXPECT_TRUE(reserve_domain(5, other, d));
  EXPECT_EQ(reserved_by_another(5, self, d), other);
  EXPECT_EQ(reserved_by_another(5, other, d), 0);
  EXPECT_FALSE(reserve_domain(5, self, d));
  release_domain(5, self, d);  // not ours: stays
  EXPECT_EQ(reserved_by_another(5, self, d), other);
  release_domain(5, other, d);
  EXPECT_EQ(reserved_by_another(5, self, d), 0);

  const pid_t gone = dead_pid();
  EXPECT_TRUE(reserve_domain(6, gone, d));
  EXPECT_EQ(reserved_by_another(6, self, d), 0);  // its holder is dead
  EXPECT_TRUE(reserve_domain(6, self, d));
  EXPECT_EQ(reserved_by_another(6, other, d), self);
}

TEST(Domain, ChooseSkipsReservedShmAndProbedDomainsAndReserves) {
  test::TempDir dir("domain-choose");
  const std::string res = (dir.path / "res").string(), shm = (dir.path / "shm").string();
  std::filesystem::create_directories(res);
  std::filesystem::create_directories(shm);
  const pid_t self = 40;  // candidates start at 41
  ASSERT_TRUE(reserve_domain(41, getppid(), res));
  dir.file("shm/fastrtps_port" + std::to_string(7400 + 250 * 42 + 11), "x");
  std::set<unsigned> probed;
  const unsigned d = choose_and_reserve_domain(self, [&](unsigned c) {
    probed.insert(c);
    return c == 43;
  }, res, shm);
  EXPECT_EQ(d, 44u);
  EXPECT_EQ(probed, (std::set<unsigned>{43, 44}));  // the cheap checks first: 41 and 42 were never probed
  std::ifstream in(reservation_path(44, res));
  int holder = 0;
  in >> holder;
  EXPECT_EQ(holder, self);
}

}  // namespace
}  // namespace softloop::orchestrate
