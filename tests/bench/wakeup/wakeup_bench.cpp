// wakeup_bench: the scheduling floor of this machine, below any softloop code. One thread sleeps to an absolute
// grid of --period-us on CLOCK_MONOTONIC (clock_nanosleep TIMER_ABSTIME, timer slack 1 ns) for --duration seconds
// and measures, at every wake-up, how late it came:
//     late_k = t_wake,k - (t_0 + k period)     [us]
// With --fifo PRIO the thread runs under SCHED_FIFO at that priority with its memory locked (mlockall), the best a
// real-time process can ask of this kernel. A wake-up later than a period is a deadline the thread itself would
// miss; a later one than 10 ms is one a 100 Hz loop would miss. A stall (a wake-up late by more than --stall-us;
// the grid points it spans wake at its end, one after the other, so it is one stall, with the lateness of its first) is listed with
// its offset from the start and its wall-clock time (UTC), so that it can be laid beside the late steps a softloop
// process logs at the same time.
// Prints a summary and, as its last line, JSON:
//   {"period_us","duration_s","policy","wakeups","late_us":{"p50","p90","p99","max"},
//    "over_us":{"100":n,"1000":n,"10000":n},"over_period":n,"cpu_s","stalls":[{"t_s","utc","late_us"}, ...]}
// --check: exit 1 unless every wake-up of the grid was measured (the smoke test; lateness is reported, not checked).
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/percentiles.hpp"

namespace {

constexpr std::size_t kMaxStallsListed = 200;

struct Stall {
  double t_s;       // [s] since the start
  std::int64_t utc_ns;  // [ns] CLOCK_REALTIME at the wake-up
  double late_us;   // [us]
};

std::int64_t now_ns(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

// "2026-12-24T02:31:07.123Z"
std::string utc_text(std::int64_t ns) {
  const std::time_t s = static_cast<std::time_t>(ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>((ns / 1'000'000) % 1000));
  return out;
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  double period_us = 1000.0;  // [us]
  double duration_s = 60.0;   // [s]
  int fifo = 0;               // SCHED_FIFO priority; 0: SCHED_OTHER
  double stall_us = 1000.0;   // [us] wake-ups later than this are listed
  bool check = false;
  CLI::App cli{"wakeup_bench: how late a sleeping thread wakes on this machine (the floor of every real-time deadline)"};
  cli.add_option("--period-us", period_us, "Grid period [us]")->check(CLI::Range(10.0, 1e6));
  cli.add_option("--duration", duration_s, "Measured time [s]")->check(CLI::Range(0.01, 86400.0));
  cli.add_option("--fifo", fifo, "SCHED_FIFO priority (1-99) with mlockall; 0: the default policy")
      ->check(CLI::Range(0, 99));
  cli.add_option("--stall-us", stall_us, "List wake-ups later than this [us]")->check(CLI::Range(1.0, 1e9));
  cli.add_flag("--check", check, "Exit 1 unless every wake-up of the grid was measured");
  CLI11_PARSE(cli, argc, argv);

  // The default timer slack (50 us for SCHED_OTHER) would be measured as lateness: ask for 1 ns.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  if (fifo > 0) {
    sched_param p{};
    p.sched_priority = fifo;
    if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
      std::fprintf(stderr, "wakeup_bench: --fifo %d: sched_setscheduler: %s\n", fifo, std::strerror(errno));
      return 1;
    }
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      std::fprintf(stderr, "wakeup_bench: --fifo %d: mlockall: %s\n", fifo, std::strerror(errno));
      return 1;
    }
  }

  const auto period_ns = static_cast<std::int64_t>(std::llround(period_us * 1e3));
  const auto wakeups = static_cast<std::int64_t>(std::llround(duration_s * 1e9 / static_cast<double>(period_ns)));
  std::vector<double> late_us;
  late_us.reserve(static_cast<std::size_t>(wakeups));
  std::vector<Stall> stalls;
  std::int64_t over_100 = 0, over_1000 = 0, over_10000 = 0, over_period = 0;
  bool in_stall = false;
  double previous_late = 0.0;  // [us]
  const double cpu0 = cpu_seconds();
  const std::int64_t t0 = now_ns(CLOCK_MONOTONIC);
  for (std::int64_t k = 1; k <= wakeups; ++k) {
    const std::int64_t due = t0 + k * period_ns;
    const timespec w{static_cast<time_t>(due / 1'000'000'000), static_cast<long>(due % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &w, nullptr) == EINTR) {
    }
    const std::int64_t woke = now_ns(CLOCK_MONOTONIC);
    const double late = 1e-3 * static_cast<double>(woke - due);
    late_us.push_back(late);
    over_100 += late > 100.0;
    over_1000 += late > 1000.0;
    over_10000 += late > 10000.0;
    over_period += late > period_us;
    // A stall delays every grid point it spans, and they wake one after the other, each a period less late
    // (catching up): one stall, listed by its first. A wake-up later than the catch-up would be starts another.
    const bool late_here = late > stall_us;
    const bool catching_up = in_stall && late < previous_late - 0.5 * period_us;
    if (late_here && !catching_up && stalls.size() < kMaxStallsListed)
      stalls.push_back({1e-9 * static_cast<double>(woke - t0), now_ns(CLOCK_REALTIME), late});
    in_stall = late_here;
    previous_late = late;
  }
  const double cpu = cpu_seconds() - cpu0;
  const std::size_t measured = late_us.size();
  const softloop::app::Percentiles p = softloop::app::percentiles(std::move(late_us));

  const char* policy = fifo > 0 ? "SCHED_FIFO" : "SCHED_OTHER";
  const std::string priority = fifo > 0 ? " " + std::to_string(fifo) : "";
  std::printf("%zu wake-ups every %.0f us (%s%s): late p50 %.1f us, p99 %.1f us, max %.1f us; over 0.1 / 1 / 10 ms: "
              "%lld / %lld / %lld; over a period: %lld; CPU %.3f s\n",
              measured, period_us, policy, priority.c_str(), p.p50, p.p99, p.max,
              static_cast<long long>(over_100), static_cast<long long>(over_1000),
              static_cast<long long>(over_10000), static_cast<long long>(over_period), cpu);
  for (const Stall& s : stalls) std::printf("  stall at %.3f s (%s): %.0f us late\n", s.t_s, utc_text(s.utc_ns).c_str(), s.late_us);
  std::printf("{\"period_us\":%.0f,\"duration_s\":%.3f,\"policy\":\"%s\",\"priority\":%d,\"wakeups\":%zu,"
              "\"late_us\":{\"p50\":%.1f,\"p90\":%.1f,\"p99\":%.1f,\"max\":%.1f},"
              "\"over_us\":{\"100\":%lld,\"1000\":%lld,\"10000\":%lld},\"over_period\":%lld,\"cpu_s\":%.3f,\"stalls\":[",
              period_us, duration_s, policy, fifo, measured, p.p50, p.p90, p.p99, p.max,
              static_cast<long long>(over_100), static_cast<long long>(over_1000), static_cast<long long>(over_10000),
              static_cast<long long>(over_period), cpu);
  for (std::size_t i = 0; i < stalls.size(); ++i)
    std::printf("%s{\"t_s\":%.3f,\"utc\":\"%s\",\"late_us\":%.0f}", i ? "," : "", stalls[i].t_s,
                utc_text(stalls[i].utc_ns).c_str(), stalls[i].late_us);
  std::printf("]}\n");
  return check && static_cast<std::int64_t>(measured) != wakeups ? 1 : 0;
}
