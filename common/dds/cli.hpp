#pragma once
// The command-line options every softloop DDS service shares: --domain, --dds-profiles, --robot-id, --security,
// --discovery-wait, --timeout, --rt-priority.

#include <string>

#include "dds/dds_transport.hpp"

namespace CLI { class App; }

namespace softloop::dds {

struct ServiceOptions {
  DomainOptions domain;
  std::string robot_id = "arm0";
  double timeout_s = 10.0;  // [s] wall time without progress before a lockstep run fails
};

// Adds --domain N (0..232), --dds-profiles FILE, --robot-id ID, --security DIR, --discovery-wait S, --timeout S and
// --rt-priority P (0..99) to `cli`.
void add_service_options(CLI::App& cli, ServiceOptions& options);

}  // namespace softloop::dds
