// softloop-planner: the paper's random linear paths p0 -> p1 -> p2 -> p1 over the workspace of a babbling
// dataset, published as Setpoints; records the ground-truth tracking (planner/planner_node.hpp).

#include <optional>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/atomic_file.hpp"
#include "app/logging.hpp"
#include "app/same_file.hpp"
#include "app/shutdown.hpp"
#include "cosim/participant.hpp"
#include "dds/cli.hpp"
#include "learn/dataset.hpp"
#include "app/report.hpp"
#include "planner/planner_node.hpp"

using namespace softloop;

int main(int argc, char** argv) {
  CLI::App cli{"softloop-planner: random linear paths over the babbled workspace (-> Setpoint)"};
  std::string log_level = "info", workspace_file, csv_path, report_path, progress_path;
  planner::PlannerNodeOptions o;
  double latency_s = 0;
  int paths = o.paths.paths;
  dds::ServiceOptions service;
  app::add_log_level_option(cli, log_level);
  dds::add_service_options(cli, service);
  cli.add_option("--workspace", workspace_file, "babbling dataset (its tip positions are the workspace)")
      ->required()->check(CLI::ExistingFile);
  cli.add_option("--rate", o.paths.rate_hz, "[Hz] setpoint rate")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--latency", latency_s, "[s] setpoint delivery latency")->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--paths", paths, "number of paths p0 -> p1 -> p2 -> p1")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--segment", o.paths.segment_s, "[s] time per segment")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--dwell", o.paths.dwell_s, "[s] hold at each vertex")->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--max-step", o.paths.max_step_m, "[m] cap on the distance between consecutive setpoints")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--min-segment", o.paths.min_segment_m, "[m] shortest segment drawn")->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--snap", o.paths.snap, "snap every setpoint to the nearest workspace point (true or false)")
      ->default_str(o.paths.snap ? "true" : "false");
  cli.add_option("--seed", o.paths.seed, "path seed")->capture_default_str();
  cli.add_option("--tracking-csv", csv_path, "write t, x_d, ground-truth x and tensions per RobotState to this CSV");
  cli.add_option("--report", report_path, "write the counters to this JSON file at exit");
  cli.add_option("--progress", progress_path, "keep the simulated time in this file (for softloop-run)");
  CLI11_PARSE(cli, argc, argv);

  try {
    app::init_logging("planner", log_level);
    app::install_stop_handlers();
    o.paths.paths = paths;
    o.latency_ns = cosim::from_seconds(latency_s, "--latency");
    for (const app::NamedPath& out : {app::NamedPath{"--tracking-csv", csv_path}, app::NamedPath{"--report", report_path},
                                      app::NamedPath{"--progress", progress_path}})
      app::refuse_output_over_input(out, {{"--workspace", workspace_file}});
    const learn::Dataset data = learn::load_dataset(workspace_file);
    std::vector<Eigen::Vector3d> points(static_cast<std::size_t>(data.n_samples()));
    for (Eigen::Index i = 0; i < data.n_samples(); ++i) points[static_cast<std::size_t>(i)] = data.tip_position.col(i);
    planner::Workspace ws(std::move(points));
    // the tracking file: written to CSV.partial, renamed to CSV unless the run failed (then the partial stays)
    std::optional<app::AtomicFile> csv;
    if (!csv_path.empty()) csv.emplace(csv_path, app::Unfinished::keep);
    planner::PlannerNode node(std::move(ws), o, csv ? &csv->stream() : nullptr);
    cosim::ParticipantOptions p = planner::PlannerNode::participant_options(service.robot_id);
    p.timeout = std::chrono::milliseconds(static_cast<long>(service.timeout_s * 1000));
    service.domain.participant_name = "softloop-planner";
    cosim::LockstepParticipant participant(dds::make_transport(service.domain), p);
    spdlog::info("planner on domain {}, robot {}: {} paths at {} Hz, {} s per segment, cap {} m per setpoint, snap {}, "
                 "workspace of {} points from {}", service.domain.domain_id, p.robot_id, paths, o.paths.rate_hz,
                 o.paths.segment_s, o.paths.max_step_m, o.paths.snap, data.n_samples(), workspace_file);
    app::ProgressFile progress(progress_path);
    double t_s = 0;
    const auto result = participant.run(
        [&](const cosim::StepInputs& in, cosim::StepOutputs& out) {
          node.on_step(in, out);
          t_s = cosim::to_seconds(in.t);
          progress.update(t_s);
        },
        [] { return app::stop_requested(); });
    progress.update(t_s, true);
    if (csv && result.outcome != cosim::RunOutcome::failed) csv->commit();
    const auto& c = node.counters();
    app::write_report(report_path, "planner",
                              {{"setpoints_published", c.setpoints_published}, {"states_recorded", c.states_recorded},
                               {"poses_received", c.poses_received},
                               {"dds_deadline_missed", static_cast<std::int64_t>(participant.health().dds_deadline_missed)},
                               {"peers_lost", static_cast<std::int64_t>(participant.health().peers_lost)},
                               {"setpoints_planned", node.trajectory() ? static_cast<std::int64_t>(node.trajectory()->setpoints.size()) : 0}},
                              t_s);
    spdlog::info("{} setpoints published, {} states recorded", c.setpoints_published, c.states_recorded);
    return cosim::exit_code(result);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
