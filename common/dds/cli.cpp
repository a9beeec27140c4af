#include "dds/cli.hpp"

#include <chrono>
#include <cmath>

#include <CLI/CLI.hpp>

namespace softloop::dds {

void add_service_options(CLI::App& cli, ServiceOptions& o) {
  cli.add_option("--domain", o.domain.domain_id, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  cli.add_option("--dds-profiles", o.domain.profiles_file,
                 "Fast DDS XML profiles file (also read: FASTRTPS_DEFAULT_PROFILES_FILE), e.g. "
                 "deploy/dds/softloop-profiles.xml")
      ->check(CLI::ExistingFile);
  cli.add_option("--robot-id", o.robot_id,
                 "robot this process serves (1 to 31 characters, no quote); it receives only this robot's samples")
      ->check([](const std::string& s) {
        if (s.empty() || s.size() > 31) return std::string("must have 1 to 31 characters");
        return s.find('\'') == std::string::npos ? std::string() : std::string("must not contain a quote");
      })
      ->capture_default_str();
  cli.add_option("--security", o.domain.security_dir,
                 "DDS Security identity folder made by deploy/security/make-security.sh (e.g. SEC/physics); "
                 "default: unsecured")
      ->check(CLI::ExistingDirectory);
  // the DDS content filter follows --robot-id (dds_transport.hpp, DomainOptions::robot_filter)
  cli.parse_complete_callback([&o] { o.domain.robot_filter = o.robot_id; });
  cli.add_option_function<double>(
         "--discovery-wait",
         [&o](double s) { o.domain.discovery_wait = std::chrono::milliseconds(std::lround(s * 1000)); },
         "[s] time on the domain before acting, to see an earlier process of this name and robot (which refuses "
         "this one); 0 where nothing else can be on the domain (softloop-run's own domains)")
      ->check(CLI::Range(0.0, 60.0))
      ->default_str("0.5");
  cli.add_option("--timeout", o.timeout_s, "[s] wall time without progress before a lockstep run fails")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli.add_option("--rt-priority", o.domain.fifo_priority,
                 "run under SCHED_FIFO at this priority (1-99), with every DDS thread; 0: the default policy "
                 "(real time with the least jitter; needs root or CAP_SYS_NICE)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
}

}  // namespace softloop::dds
