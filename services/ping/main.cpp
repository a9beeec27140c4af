// softloop-ping: the transport floor on a domain. Starts its own echo process (itself with --echo), measures
// --count round trips of a lockstep hop (dds/ping.hpp) and prints the one-way latency; the last stdout line is
// JSON {"round_trips", "one_way_p50_us", "one_way_p99_us"}. softloop-run runs it before every real-time phase.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/logging.hpp"
#include "app/report.hpp"
#include "app/shutdown.hpp"
#include "dds/cli.hpp"
#include "dds/ping.hpp"

using namespace softloop;

namespace {

// The echo: this program with --echo, started before this process creates any DDS entity.
pid_t start_echo(const dds::DomainOptions& d, int count) {
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    std::vector<std::string> args{"/proc/self/exe", "--echo", "--domain", std::to_string(d.domain_id), "--count",
                                  std::to_string(count)};
    if (!d.profiles_file.empty()) args.insert(args.end(), {"--dds-profiles", d.profiles_file});
    if (!d.security_dir.empty()) args.insert(args.end(), {"--security", d.security_dir});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"softloop-ping: one-way latency of a lockstep hop on a DDS domain (the transport floor)"};
  std::string log_level = "warn", report_path;
  dds::ServiceOptions service;
  int count = 500;
  bool echo = false;
  app::add_log_level_option(cli, log_level);
  dds::add_service_options(cli, service);
  cli.add_option("--count", count, "round trips measured")->check(CLI::Range(10, 1'000'000))->capture_default_str();
  cli.add_option("--report", report_path, "also write the result here (JSON, for softloop-run)");
  cli.add_flag("--echo", echo, "internal: be the echo");
  CLI11_PARSE(cli, argc, argv);
  try {
    app::init_logging(echo ? "ping-echo" : "ping", log_level);
    app::install_stop_handlers();
    if (echo) {
      service.domain.participant_name = "softloop-ping-echo";
      return dds::run_echo(service.domain, count, [] { return app::stop_requested(); });
    }
    const pid_t child = start_echo(service.domain, count);
    if (child < 0) throw std::runtime_error("cannot start the echo process");
    service.domain.participant_name = "softloop-ping";
    dds::PingResult r;
    try {
      r = dds::ping(service.domain, count);
    } catch (...) {
      kill(child, SIGTERM);
      waitpid(child, nullptr, 0);
      throw;
    }
    int status = 0;
    waitpid(child, &status, 0);
    const auto ns = [](double us) { return static_cast<std::int64_t>(std::llround(us * 1e3)); };
    app::write_report(report_path, "ping",
                      {{"round_trips", r.round_trips}, {"one_way_p50_ns", ns(r.one_way_p50_us)},
                       {"one_way_p99_ns", ns(r.one_way_p99_us)}},
                      0.0);
    std::printf("one way p50 %.1f us, p99 %.1f us over %d round trips on domain %d\n", r.one_way_p50_us,
                r.one_way_p99_us, r.round_trips, service.domain.domain_id);
    std::printf("{\"round_trips\": %d, \"one_way_p50_us\": %.2f, \"one_way_p99_us\": %.2f}\n", r.round_trips,
                r.one_way_p50_us, r.one_way_p99_us);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
