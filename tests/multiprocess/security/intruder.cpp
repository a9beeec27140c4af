// A participant that does not take part in the co-simulation: it publishes TendonCommands at a fixed wall-clock
// rate and counts the RobotStates it receives, with or without a DDS Security identity. The security test runs it
// unauthenticated (nothing may reach the physics or reach it), with an identity that lacks the permission to
// publish TendonCommand (refused), and with the controller's identity (the positive control).
// A secured handshake can take seconds on a loaded machine: --wait-for-state waits for the physics first.
// Last stdout line: {"published": N, "robot_states": M}. Exit 3 if the TendonCommand writer is refused.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "app/shutdown.hpp"
#include "dds/cli.hpp"

using namespace softloop;

int main(int argc, char** argv) {
  CLI::App cli{"security_intruder: publishes TendonCommands and counts RobotStates, outside the lockstep"};
  dds::ServiceOptions service;
  double duration_s = 3.0, rate_hz = 100.0, wait_s = 0.0;
  std::vector<double> tension{0.0, 1.0, 0.0};
  dds::add_service_options(cli, service);
  cli.add_option("--duration", duration_s, "[s] wall time to publish")->check(CLI::PositiveNumber);
  cli.add_option("--wait-for-state", wait_s,
                 "[s] first wait up to this long for a RobotState (authentication and matching done), 0: do not")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--rate", rate_hz, "[Hz] commands per second")->check(CLI::PositiveNumber);
  cli.add_option("--tension", tension, "[N] the commanded tensions")->delimiter(',');
  CLI11_PARSE(cli, argc, argv);
  app::install_stop_handlers();
  service.domain.participant_name = "security-intruder";
  std::unique_ptr<cosim::Transport> t;
  std::atomic<long> states{0};
  try {
    t = dds::make_transport(service.domain);
    t->subscribe(cosim::Topic::robot_state, [&](cosim::Message&&) { ++states; });
    t->advertise(cosim::Topic::tendon_command);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "security_intruder: %s\n", e.what());
    std::printf("{\"published\": 0, \"robot_states\": %ld}\n", states.load());
    return 3;
  }
  const auto wait_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (states == 0 && !app::stop_requested() && std::chrono::steady_clock::now() < wait_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  long published = 0;
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  const auto t0 = std::chrono::steady_clock::now();
  while (!app::stop_requested() && std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(duration_s)) {
    cosim::TendonCommand c;
    c.robot_id = service.robot_id;
    c.seq = static_cast<std::uint64_t>(published);
    c.source = "intruder";
    c.tension = tension;
    t->publish(c);
    ++published;
    std::this_thread::sleep_for(period);
  }
  t->close();
  std::printf("{\"published\": %ld, \"robot_states\": %ld}\n", published, states.load());
  return 0;
}
