// softloop-trainer: motor babbling over DDS (TendonCommand out, PoseMeasurement in), then training of the
// first-order and second-order NARX forward models and the first- and second-order inverse models
// (control/trainer_node.hpp).

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/logging.hpp"
#include "app/report.hpp"
#include "app/same_file.hpp"
#include "app/shutdown.hpp"
#include "control/trainer_node.hpp"
#include "cosim/participant.hpp"
#include "dds/cli.hpp"
#include "learn/training.hpp"
#include "rod/config.hpp"
#include "rod/model.hpp"

using namespace softloop;

int main(int argc, char** argv) {
  CLI::App cli{"softloop-trainer: babble over DDS, record poses, train forward1/forward2/inverse/inverse2, publish ModelUpdate"};
  std::string log_level = "info", robot_model, report_path, progress_path;
  control::TrainerNodeOptions o;
  double latency_s = 0;
  dds::ServiceOptions service;
  app::add_log_level_option(cli, log_level);
  dds::add_service_options(cli, service);
  cli.add_option("--robot-model", robot_model, "rod model file: the tendons' tension ranges")
      ->required()->check(CLI::ExistingFile);
  cli.add_option("--rate", o.rate_hz, "[Hz] babbling command and sample rate")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--latency", latency_s, "[s] actuation latency of the commands")->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--duration", o.babble_duration_s, "[s] babbling time")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--epochs", o.epochs, "LM epoch cap")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--hidden-forward", o.hidden_forward, "hidden units of both forward models")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--hidden-inverse", o.hidden_inverse, "hidden units of both inverse models")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--divide", o.divide, "70:15:15 division")
      ->transform(CLI::CheckedTransformer(std::map<std::string, learn::Divide>{
          {"random", learn::Divide::random}, {"block", learn::Divide::block}}))
      ->default_str("random");
  cli.add_option("--seed", o.seed, "babbling and training seed")->capture_default_str();
  cli.add_option("--out", o.out_dir, "folder for dataset.pb, forward1.pb, forward2.pb, inverse.pb, inverse2.pb")->required();
  cli.add_flag("--online", o.train_in_run, "train inside the run when babbling ends and publish ModelUpdates "
               "(the lockstep waits: raise every --timeout above the training time)");
  cli.add_option("--report", report_path, "write the counters to this JSON file at exit");
  cli.add_option("--progress", progress_path, "keep the simulated time in this file (for softloop-run)");
  CLI11_PARSE(cli, argc, argv);

  try {
    app::init_logging("trainer", log_level);
    app::install_stop_handlers();
    o.latency_ns = cosim::from_seconds(latency_s, "--latency");
    for (const app::NamedPath& out : {app::NamedPath{"--report", report_path}, app::NamedPath{"--progress", progress_path}})
      app::refuse_output_over_input(out, {{"--robot-model", robot_model}});
    const auto rod = rod::load_model(robot_model);
    for (const auto kind : {learn::ModelKind::forward1, learn::ModelKind::forward2})
      learn::check_hidden(kind, rod->n_tendons(), o.hidden_forward, "--hidden-forward");
    for (const auto kind : {learn::ModelKind::inverse, learn::ModelKind::inverse2})
      learn::check_hidden(kind, rod->n_tendons(), o.hidden_inverse, "--hidden-inverse");
    control::TendonRange range{Eigen::VectorXd(rod->n_tendons()), Eigen::VectorXd(rod->n_tendons())};
    for (int i = 0; i < rod->n_tendons(); ++i) {
      range.tension_min(i) = rod->tendon(i).tension_min;
      range.tension_max(i) = rod->tendon(i).tension_max;
    }
    control::TrainerNode node(range, o);
    cosim::ParticipantOptions p = control::TrainerNode::participant_options(service.robot_id);
    p.output_rate_hz = o.rate_hz;  // real time: the DDS deadline of its outputs
    p.timeout = std::chrono::milliseconds(static_cast<long>(service.timeout_s * 1000));
    service.domain.participant_name = "softloop-trainer";
    cosim::LockstepParticipant participant(dds::make_transport(service.domain), p);
    spdlog::info("trainer on domain {}, robot {}: babbling {} s at {} Hz (seed {}), latency {} s; then {} epochs, "
                 "hidden {} / {}, {} division -> {}", service.domain.domain_id, p.robot_id, o.babble_duration_s,
                 o.rate_hz, o.seed, latency_s, o.epochs, o.hidden_forward, o.hidden_inverse, learn::to_string(o.divide), o.out_dir);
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
    if (result.outcome == cosim::RunOutcome::failed) {
      spdlog::error("{}", result.message);
      return 1;
    }
    if (result.outcome == cosim::RunOutcome::stopped) {
      spdlog::info("{}; not training", result.message);
      return 0;
    }
    if (!node.babbling_done()) {
      spdlog::error("the run ended at t = {} s, before babbling finished ({} s)", t_s, o.babble_duration_s);
      return 1;
    }
    if (!node.trained()) {
      const learn::Dataset data = node.dataset();
      spdlog::info("babbling done: {} samples ({} skipped before the first measurement, {} stale); training",
                   data.n_samples(), node.counters().samples_skipped, node.counters().stale_samples);
      node.train_and_write(
          data, [](const std::string& line) { spdlog::info("{}", line); },
          [&](const std::string& status) { progress.update(t_s, false, status); });
      progress.update(t_s, true);
    }
    const auto& c = node.counters();
    std::map<std::string, std::int64_t> counters{
        {"commands_published", c.commands_published}, {"samples_recorded", c.samples_recorded},
        {"samples_skipped", c.samples_skipped},       {"stale_samples", c.stale_samples},
        {"model_updates_published", c.model_updates_published}};
    for (const auto& [kind, ms] : c.train_wall_ms) counters["train_wall_ms_" + kind] = ms;
    counters["dds_deadline_missed"] = static_cast<std::int64_t>(participant.health().dds_deadline_missed);
    counters["peers_lost"] = static_cast<std::int64_t>(participant.health().peers_lost);
    app::write_report(report_path, "trainer", counters, t_s);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
