#include "dds/cli.hpp"

#include <CLI/CLI.hpp>

namespace softloop::dds {

void add_service_options(CLI::App& cli, ServiceOptions& o) {
  cli.add_option("--domain", o.domain.domain_id, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  cli.add_option("--dds-profiles", o.domain.profiles_file,
                 "Fast DDS XML profiles file (also read: FASTRTPS_DEFAULT_PROFILES_FILE), e.g. "
                 "deploy/dds/softloop-profiles.xml")
      ->check(CLI::ExistingFile);
  cli.add_option("--robot-id", o.robot_id, "robot this process serves (1 to 31 characters)")
      ->check([](const std::string& s) {
        return s.empty() || s.size() > 31 ? std::string("must have 1 to 31 characters") : std::string();
      })
      ->capture_default_str();
  cli.add_option("--security", o.domain.security_dir,
                 "DDS Security identity folder made by deploy/security/make-security.sh (e.g. SEC/physics); "
                 "default: unsecured")
      ->check(CLI::ExistingDirectory);
  cli.add_option("--timeout", o.timeout_s, "[s] wall time without progress before a lockstep run fails")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

}  // namespace softloop::dds
