// softloop-run: runs a scenario (deploy/scenarios/*.pbtxt) as separate OS processes on a private DDS domain.
// Last line of output on success: the path of the run's summary.json.

#include <filesystem>
#include <iostream>
#include <set>
#include <string>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/logging.hpp"
#include "app/shutdown.hpp"
#include "dds/domain_probe.hpp"
#include "orchestrate/domain.hpp"
#include "orchestrate/run.hpp"
#include "orchestrate/scenario.hpp"
#include "security/security.hpp"

namespace fs = std::filesystem;
using namespace softloop;

int main(int argc, char** argv) {
  CLI::App cli{"softloop-run: start a scenario's processes (physics, sensing, trainer, planner, controller), "
               "supervise them, stop them cleanly and collect the results"};
  std::string scenario_path = std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/scenarios/default.pbtxt";
  std::string results_dir, bin_dir, plot_script = std::string(SOFTLOOP_SOURCE_DIR) + "/deploy/plot.py";
  int domain = -1;
  bool print = false, no_plots = false;
  std::string level = "info";
  cli.add_option("--scenario", scenario_path, "scenario file (Protobuf text, softloop.scenario.Scenario)")
      ->capture_default_str();
  cli.add_option("--results-dir", results_dir, "run folder (overrides the scenario's results_dir)");
  cli.add_option("--bin-dir", bin_dir, "folder of the softloop-* executables (default: this program's folder)");
  cli.add_option("--domain", domain,
                 "DDS domain id (overrides the scenario's; default: a free one in 1-232 derived from the pid, skipping "
                 "domains reserved by another run, with Fast DDS files in /dev/shm or with participants on them)")
      ->check(CLI::Range(0, 232));
  std::string pid_file;
  cli.add_option("--pid-file", pid_file,
                 "append 'PID PHASE NAME' of every process it starts to this file, one line each, as it starts them");
  int reserve_for = 0;
  cli.add_option("--reserve-domain-for", reserve_for,
                 "print a free DDS domain, chosen as a run chooses it and reserved for process PID until that process "
                 "exits, and exit (tests that start services themselves)")
      ->check(CLI::PositiveNumber);
  int reserve_count = 1;
  cli.add_option("--reserve-count", reserve_count, "with --reserve-domain-for: how many distinct domains (printed on one line)")
      ->check(CLI::Range(1, 16));
  std::string models_dir;
  cli.add_option("--models", models_dir,
                 "already-trained models (a TRAIN phase's RESULTS/PHASE/models folder): TRAIN phases are skipped");
  std::string security_dir;
  cli.add_option("--security", security_dir,
                 "run secured with DDS Security: the folder of deploy/security/make-security.sh (each process uses "
                 "DIR/<process>)")
      ->check(CLI::ExistingDirectory);
  cli.add_flag("--print-commands", print, "print 'PHASE PROCESS COMMAND' for every process and exit");
  cli.add_option("--plot-script", plot_script, "plot script run with /usr/bin/python3 RESULTS_DIR")->capture_default_str();
  cli.add_flag("--no-plots", no_plots, "do not make the PNG plots");
  app::add_log_level_option(cli, level);
  CLI11_PARSE(cli, argc, argv);
  try {
    app::init_logging("run", level);
  } catch (const std::exception& e) {
    std::cerr << "softloop-run: " << e.what() << "\n";
    return 2;
  }

  const auto domain_in_use = [](unsigned d) {
    try {
      return dds::participants_on_domain(d);
    } catch (const std::exception& e) {
      spdlog::warn("cannot probe DDS domain {}: {}", d, e.what());
      return false;
    }
  };
  if (reserve_for > 0) {
    try {
      std::set<unsigned> chosen;  // already ours: not again
      std::string line;
      for (int k = 0; k < reserve_count; ++k) {
        const unsigned d = orchestrate::choose_and_reserve_domain(
            reserve_for, [&](unsigned c) { return chosen.count(c) || domain_in_use(c); });
        chosen.insert(d);
        line += (k ? " " : "") + std::to_string(d);
      }
      std::cout << line << std::endl;
    } catch (const std::exception& e) {
      std::cerr << "softloop-run: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }

  scenario::Scenario s;
  try {
    s = orchestrate::load_scenario(scenario_path);
    if (!models_dir.empty()) {
      s.set_models_dir(fs::absolute(models_dir).lexically_normal().string());
      orchestrate::validate_scenario(s, scenario_path + " with --models");
    }
  } catch (const std::exception& e) {
    std::cerr << "softloop-run: " << e.what() << "\n";
    return 2;
  }
  if (domain >= 0) s.set_domain(static_cast<unsigned>(domain));
  if (!security_dir.empty()) {
    try {  // every identity a run may start, checked before anything runs
      for (const char* identity : {"physics", "sensing", "trainer", "planner", "controller", "ping", "record"}) {
        security::check_identity((fs::path(security_dir) / identity).string());
      }
    } catch (const std::exception& e) {
      std::cerr << "softloop-run: " << e.what() << "\n";
      return 2;
    }
  }

  orchestrate::RunOptions o;
  o.bin_dir = bin_dir.empty() ? fs::read_symlink("/proc/self/exe").parent_path().string() : bin_dir;
  o.results_dir = results_dir;
  o.plot_script = no_plots ? "" : plot_script;
  o.pid_file = pid_file;
  o.domain_in_use = domain_in_use;
  o.security_dir = security_dir.empty() ? "" : fs::absolute(security_dir).lexically_normal().string();
  if (print) {
    try {
      std::cout << orchestrate::print_commands(s, o);
    } catch (const std::exception& e) {
      std::cerr << "softloop-run: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }
  app::install_stop_handlers();
  o.progress = &std::cout;
  o.progress_in_place = isatty(STDOUT_FILENO) != 0;
  orchestrate::RunResult r;
  try {
    r = orchestrate::run_scenario(s, o);
  } catch (const std::exception& e) {
    std::cerr << "softloop-run: " << e.what() << "\n";
    return 1;
  }
  if (!r.ok) {
    std::cerr << "softloop-run: " << r.error << "\n";
    std::cerr << "softloop-run: every process stopped; summary in " << r.summary_path << "\n";
    return r.interrupted ? 130 : 1;
  }
  std::cout << "softloop-run: " << s.phases_size() << " phases done in " << r.wall_s << " s wall\n";
  std::cout << r.summary_path << std::endl;
  return 0;
}
