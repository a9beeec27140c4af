// softloop-discovery: a Fast DDS discovery server that knows softloop's types (dds/discovery_server.hpp), for
// networks without multicast. Its clients are the softloop processes started with ROS_DISCOVERY_SERVER=HOST:PORT.
//   softloop-discovery [--server-id 0] [--address 0.0.0.0] [--port 11811] [--domain 0]
// Runs until SIGINT/SIGTERM; logs every client that joins or leaves.
#include <chrono>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/logging.hpp"
#include "app/shutdown.hpp"
#include "dds/discovery_server.hpp"

using namespace softloop;

int main(int argc, char** argv) {
  CLI::App cli{"softloop-discovery: a Fast DDS discovery server for softloop's participants (clients through "
               "ROS_DISCOVERY_SERVER=HOST:PORT)"};
  std::string log_level = "info";
  dds::DiscoveryServerOptions o;
  app::add_log_level_option(cli, log_level);
  cli.add_option("--server-id", o.server_id,
                 "server id: GUID prefix 44.53.<id>.5f.45.50.52.4f.53.49.4d.41; the i-th address of a client's "
                 "ROS_DISCOVERY_SERVER list is expected to be server i")
      ->check(CLI::Range(0, 255))
      ->capture_default_str();
  cli.add_option("--address", o.address, "IPv4 address or host name to listen on (0.0.0.0: every interface)")
      ->capture_default_str();
  cli.add_option("--port", o.port, "UDP port")->check(CLI::Range(1, 65535))->capture_default_str();
  cli.add_option("--domain", o.domain_id, "DDS domain id of the clients")->check(CLI::Range(0, 232))->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  try {
    app::init_logging("discovery", log_level);
    app::install_stop_handlers();
    const dds::DiscoveryServer server(o);
    spdlog::info("discovery server {} on {} (domain {}), until SIGINT/SIGTERM", server.guid_prefix(), server.locator(),
                 o.domain_id);
    while (!app::stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
