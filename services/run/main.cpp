// softloop-run: runs a scenario (deploy/scenarios/*.pbtxt) as separate OS processes on a private DDS domain.
// Last line of output on success: the path of the run's summary.json.

#include <filesystem>
#include <iostream>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/logging.hpp"
#include "app/shutdown.hpp"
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
  cli.add_option("--domain", domain, "DDS domain id (overrides the scenario's; default derived from the pid)")
      ->check(CLI::Range(0, 232));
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
  o.security_dir = security_dir.empty() ? "" : fs::absolute(security_dir).lexically_normal().string();
  if (print) {
    std::cout << orchestrate::print_commands(s, o);
    return 0;
  }
  app::install_stop_handlers();
  o.progress = &std::cout;
  o.progress_in_place = isatty(STDOUT_FILENO) != 0;
  const orchestrate::RunResult r = orchestrate::run_scenario(s, o);
  if (!r.ok) {
    std::cerr << "softloop-run: " << r.error << "\n";
    std::cerr << "softloop-run: every process stopped; summary in " << r.summary_path << "\n";
    return r.interrupted ? 130 : 1;
  }
  std::cout << "softloop-run: " << s.phases_size() << " phases done in " << r.wall_s << " s wall\n";
  std::cout << r.summary_path << std::endl;
  return 0;
}
