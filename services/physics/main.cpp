// softloop-physics: the clock master. Loads a rod model, integrates it (sim::Simulator), applies validated
// TendonCommands with zero-order hold, publishes RobotState and Clock, in lockstep or real time
// (cosim/clock_master.hpp).
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/atomic_file.hpp"
#include "app/logging.hpp"
#include "app/report.hpp"
#include "app/same_file.hpp"
#include "app/shutdown.hpp"
#include "cosim/clock_master.hpp"
#include "dds/cli.hpp"
#include "rod/config.hpp"
#include "simulator_plant.hpp"

using namespace softloop;

int main(int argc, char** argv) {
  CLI::App cli{"softloop-physics: the PCS rod as a DDS service and the co-simulation clock master"};
  std::string log_level = "info";
  dds::ServiceOptions service;
  cosim::MasterOptions m;
  std::string model_path, out_path, participants, report_path, initial = "rest";
  sim::SolverOptions solver;
  double step_s = 0.01, duration_s = 0.0, real_time = 0.0, relax_after_s = 0.5;
  std::optional<double> rel_tol, abs_tol;
  app::add_log_level_option(cli, log_level);
  dds::add_service_options(cli, service);
  cli.add_option("--model", model_path, "rod model (Protobuf text), e.g. deploy/configs/octopus-1section.pbtxt")
      ->required()->check(CLI::ExistingFile);
  cli.add_option("--dynamics", solver.dynamics, "second (M q'' + ... , eq. 13) or first (eq. 3)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, sim::Dynamics>{
          {"second", sim::Dynamics::second_order}, {"first", sim::Dynamics::first_order}}))
      ->default_str("second");
  cli.add_option("--method", solver.method,
                 "integrator: bdf (CVODE), esdirk (ARKODE ESDIRK436), rosenbrock_w (ROS34PW2; at the default "
                 "tolerances the fastest for --dynamics first on four sections), ida (IDA) or rodas (RODASPR2; the "
                 "fastest for --dynamics first within 10 um: --rel-tol 3e-2 --abs-tol 3e-4 on one section, 2.5e-3 "
                 "and 2.5e-5 on four, at tip errors of 2 and 9 um); ida and rodas with --dynamics first only")
      ->transform(CLI::CheckedTransformer(sim::method_names()))
      ->default_str("bdf");
  cli.add_option("--rel-tol", rel_tol, "integrator relative tolerance (default: the simulator's)");
  cli.add_option("--abs-tol", abs_tol, "integrator absolute tolerance (default: the simulator's)");
  cli.add_option("--initial", initial,
                 "initial state, also after a reset: rest (unloaded equilibrium), straight (xi = xi*, at rest), or a "
                 "CSV from an earlier run (its last row's q0.. and, if present, qd0.. columns)")
      ->capture_default_str();
  cli.add_option("--participants", participants,
                 "comma-separated lockstep participants to wait for, e.g. sensing,controller");
  cli.add_option("--step", step_s, "[s] macro step h (commands take effect at its boundaries)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli.add_option("--state-rate", m.state_rate_hz, "[Hz] RobotState rate")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--duration", duration_s, "[s] simulated time; 0 runs until SIGINT/SIGTERM")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cli.add_option("--real-time", real_time,
                 "pace to the wall clock at this factor (1 = real time, at least " +
                     std::to_string(cosim::kMinRealTimeFactor).substr(0, 5) + "); 0 = lockstep")
      ->check([](const std::string& text) -> std::string {
        double f = 0.0;
        try {
          std::size_t used = 0;
          f = std::stod(text, &used);
          if (used != text.size()) throw std::invalid_argument(text);
        } catch (const std::exception&) {
          return "--real-time = " + text + ": not a number";
        }
        if (f == 0.0 || (std::isfinite(f) && f >= cosim::kMinRealTimeFactor)) return "";
        return "--real-time = " + text + ": must be 0 (lockstep) or a finite factor >= " +
               std::to_string(cosim::kMinRealTimeFactor).substr(0, 5) + " (slower pacing is not supported)";
      })
      ->capture_default_str();
  cli.add_option("--on-command-loss", m.on_command_loss,
                 "real time, a participant that publishes TendonCommand dies or stops: hold the last tensions, or "
                 "relax them to each tendon's minimum after --relax-after without a command")
      ->transform(CLI::CheckedTransformer(std::map<std::string, cosim::CommandLossPolicy>{
          {"hold", cosim::CommandLossPolicy::hold}, {"relax", cosim::CommandLossPolicy::relax}}))
      ->default_str("hold");
  cli.add_option("--relax-after", relax_after_s, "[s] --on-command-loss relax: wall time without a command before relaxing")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cli.add_option("--out-of-range", m.out_of_range, "a finite tension outside its range: clamp or reject")
      ->transform(CLI::CheckedTransformer(std::map<std::string, cosim::OutOfRangePolicy>{
          {"clamp", cosim::OutOfRangePolicy::clamp}, {"reject", cosim::OutOfRangePolicy::reject}}))
      ->default_str("clamp");
  cli.add_option("--on-solver-failure", m.on_solver_failure, "stop the run, or reset the arm to rest and go on")
      ->transform(CLI::CheckedTransformer(std::map<std::string, cosim::SolverFailurePolicy>{
          {"stop", cosim::SolverFailurePolicy::stop}, {"reset", cosim::SolverFailurePolicy::reset}}))
      ->default_str("stop");
  cli.add_option("--report", report_path, "write the run's counters here when it ends (JSON, for softloop-run)");
  cli.add_option("--out", out_path, "also write every published state to this CSV (t,x,y,z,qw,qx,qy,qz,T...,q...)");
  CLI11_PARSE(cli, argc, argv);

  try {
    app::init_logging("physics", log_level);
    app::install_stop_handlers();
    for (const app::NamedPath& out : {app::NamedPath{"--out", out_path}, app::NamedPath{"--report", report_path}})
      app::refuse_output_over_input(out, {{"--model", model_path}, {"--initial", initial}});
    const auto model = rod::load_model(model_path);
    if (rel_tol) solver.rel_tol = *rel_tol;
    if (abs_tol) solver.abs_tol = *abs_tol;
    physics::SimulatorPlant plant(model, solver);
    plant.set_initial(sim::initial_state(initial, *model, plant.simulator().equilibrium()));

    m.robot_id = service.robot_id;
    std::stringstream names(participants);
    for (std::string n; std::getline(names, n, ',');) {
      if (!n.empty()) m.participants.push_back(n);
    }
    m.step_ns = cosim::from_seconds(step_s, "--step");
    m.duration_ns = cosim::from_seconds(duration_s, "--duration");
    if (real_time > 0) m.real_time_factor = real_time;
    m.relax_after = std::chrono::milliseconds(std::llround(relax_after_s * 1000));
    m.timeout = std::chrono::milliseconds(static_cast<long>(service.timeout_s * 1000));
    // the state file: written to OUT.partial, renamed to OUT unless the run failed (then the partial file stays)
    std::optional<app::AtomicFile> file;
    if (!out_path.empty()) {
      file.emplace(out_path, app::Unfinished::keep);
      std::ostream& out = file->stream();
      out.precision(17);
      out << "t,x,y,z,qw,qx,qy,qz";
      for (int i = 0; i < model->n_tendons(); ++i) out << ",T" << i;
      for (int i = 0; i < model->n_q(); ++i) out << ",q" << i;
      out << '\n';
      m.on_state = [&out](const cosim::RobotState& s) {
        out << cosim::to_seconds(s.sim_time_ns);
        for (const double v : s.tip_position) out << ',' << v;
        for (const double v : s.tip_orientation) out << ',' << v;
        for (const double v : s.tension) out << ',' << v;
        for (const double v : s.q) out << ',' << v;
        out << '\n';
      };
    }
    service.domain.participant_name = "softloop-physics";
    cosim::ClockMaster master(dds::make_transport(service.domain), m);
    spdlog::info("{} ({} dofs, {} tendons, {} order, {}) on domain {}, robot {}; waiting for: {}", model_path,
                 model->n_q(), model->n_tendons(),
                 solver.dynamics == sim::Dynamics::first_order ? "first" : "second", sim::to_string(solver.method),
                 service.domain.domain_id, m.robot_id, participants.empty() ? "nobody" : participants);
    const auto t0 = std::chrono::steady_clock::now();
    const cosim::RunResult r = master.run(plant, [] { return app::stop_requested(); });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& c = master.counters();
    spdlog::info("{} steps, {} states, {} commands ({} rejected, {} clamped), {} solver failures, {} deadline misses "
                 "(pacing), {} DDS deadline misses, {} peers lost, {} back, {} relaxations; "
                 "wall {:.3f} s; stepping {:.3f} s: plant {:.3f} s, waiting for acks {:.3f} s",
                 c.steps, c.states, c.commands_received, c.commands_rejected, c.commands_clamped, c.solver_failures,
                 c.deadline_misses, c.dds_deadline_missed, c.peers_lost, c.peers_back, c.relaxations, wall,
                 c.loop_seconds, c.plant_seconds, c.wait_seconds);
    if (file && r.outcome != cosim::RunOutcome::failed) file->commit();
    if (plant.states_outside_domain() > 0)
      spdlog::warn("{} of {} states were outside the model's strain domain (RobotState.outside_model_domain)",
                   plant.states_outside_domain(), c.states);
    const cosim::LatencySummary lat = master.loop_latency();
    const auto ns = [](double us) { return static_cast<std::int64_t>(std::llround(us * 1e3)); };
    std::map<std::string, std::int64_t> counters{
                       {"steps", static_cast<std::int64_t>(c.steps)}, {"states_published", static_cast<std::int64_t>(c.states)},
                       {"commands_received", static_cast<std::int64_t>(c.commands_received)},
                       {"commands_rejected", static_cast<std::int64_t>(c.commands_rejected)},
                       {"commands_clamped", static_cast<std::int64_t>(c.commands_clamped)},
                       {"solver_failures", static_cast<std::int64_t>(c.solver_failures)},
                       {"states_outside_domain", plant.states_outside_domain()},
                       {"deadline_misses", static_cast<std::int64_t>(c.deadline_misses)},
                       {"dds_deadline_missed", static_cast<std::int64_t>(c.dds_deadline_missed)},
                       {"peers_lost", static_cast<std::int64_t>(c.peers_lost)},
                       {"peers_back", static_cast<std::int64_t>(c.peers_back)},
                       {"relaxations", static_cast<std::int64_t>(c.relaxations)},
                       {"plant_ns", ns(c.plant_seconds * 1e6)}, {"wait_ns", ns(c.wait_seconds * 1e6)},
                       {"loop_ns", ns(c.loop_seconds * 1e6)},
                       {"loop_latency_samples", static_cast<std::int64_t>(lat.samples)},
                       {"loop_latency_p50_ns", ns(lat.p50_us)}, {"loop_latency_p99_ns", ns(lat.p99_us)},
                       {"loop_latency_max_ns", ns(lat.max_us)}};
    if (lat.samples > 0) {
      for (std::size_t i = 0; i < lat.histogram.size(); ++i) {
        counters[cosim::latency_bin_counter(i)] = static_cast<std::int64_t>(lat.histogram[i]);
      }
    }
    app::write_report(report_path, "physics", counters, cosim::to_seconds(master.sim_time()));
    return cosim::exit_code(r);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
