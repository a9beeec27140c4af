// softloop-controller: the learned controller (the paper's tau = clamp(F(x^c, x^d)), or another law of
// control/law.hpp) as a co-simulation participant (control/controller_node.hpp):
// PoseMeasurement + Setpoint (+ ModelUpdate) -> TendonCommand.

#include <cstdio>
#include <optional>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/atomic_file.hpp"
#include "app/logging.hpp"
#include "app/report.hpp"
#include "app/same_file.hpp"
#include "app/shutdown.hpp"
#include "control/controller_node.hpp"
#include "control/learned_models.hpp"
#include "cosim/participant.hpp"
#include "dds/cli.hpp"
#include "rod/config.hpp"
#include "rod/model.hpp"

using namespace softloop;

int main(int argc, char** argv) {
  CLI::App cli{"softloop-controller: learned controller (PoseMeasurement, Setpoint -> TendonCommand)"};
  std::string log_level = "info", robot_model, model_file, csv_path, report_path;
  control::Mode mode = control::Mode::closed;
  control::LossPolicy on_loss = control::LossPolicy::hold;
  control::LawOptions law;
  double rate_hz = 100, latency_s = 0, start_delay_s = 0, timeout_s = 0.05;
  dds::ServiceOptions service;
  app::add_log_level_option(cli, log_level);
  dds::add_service_options(cli, service);
  cli.add_option("--robot-model", robot_model, "rod model file: the tendons' tension ranges")
      ->required()->check(CLI::ExistingFile);
  cli.add_option("--law", law.kind, "control law: paper (eq. 7, the default), integral, inverse2 or mpc")
      ->transform(CLI::CheckedTransformer(std::map<std::string, control::LawKind>{
          {"paper", control::LawKind::paper}, {"integral", control::LawKind::integral},
          {"inverse2", control::LawKind::inverse2}, {"mpc", control::LawKind::mpc}}));
  cli.add_option("--model", model_file, "the model file the law runs on (inverse.pb for paper and integral, "
                 "inverse2.pb, forward2.pb for mpc); without one, zero tension until a ModelUpdate of that kind arrives")
      ->check(CLI::ExistingFile);
  cli.add_option("--rate", rate_hz, "[Hz] control rate; must be the model's sample rate")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--latency", latency_s, "[s] actuation latency (simulation time)")->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--mode", mode, "closed (default): x^c measured; open: x^c = where the law expected the arm")
      ->transform(CLI::CheckedTransformer(std::map<std::string, control::Mode>{{"closed", control::Mode::closed},
                                                                               {"open", control::Mode::open}}));
  cli.add_option("--start-delay", start_delay_s, "[s] zero tension before this time")->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--measurement-timeout", timeout_s, "[s] measurements older than this count as lost")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--on-loss", on_loss, "when measurements are lost: hold the last command (default), or relax to zero tension")
      ->transform(CLI::CheckedTransformer(std::map<std::string, control::LossPolicy>{
          {"hold", control::LossPolicy::hold}, {"relax", control::LossPolicy::relax}}));
  cli.add_option("--max-target-step", law.max_target_step_m,
                 "[m] inverse laws: give the model x^c + sat(x^d - x^c, this) (0: x^d itself)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--relax-alpha", law.relax_alpha, "[-] integral: target x^c + alpha (x^d - x^c)")
      ->check(CLI::Range(1e-6, 1.0))->capture_default_str();
  cli.add_option("--integral-gain", law.integral_gain, "[1/s] integral: K_I")->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--integral-limit", law.integral_limit_m, "[m] integral: saturation of K_I z")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--mpc-horizon", law.mpc.horizon, "[steps] mpc: prediction horizon N")->check(CLI::Range(1, 1000))->capture_default_str();
  cli.add_option("--mpc-moves", law.mpc.moves, "[-] mpc: free command moves M (<= N)")->check(CLI::Range(1, 1000))->capture_default_str();
  cli.add_option("--mpc-rate-weight", law.mpc.rate_weight, "[mm^2/N^2] mpc: weight of tension changes")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--mpc-disturbance-gain", law.mpc.disturbance_gain, "[-] mpc: filter gain of the disturbance estimate")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cli.add_option("--mpc-iterations", law.mpc.iterations, "[-] mpc: Gauss-Newton iterations per step")
      ->check(CLI::Range(1, 100))->capture_default_str();
  cli.add_option("--mpc-extrapolate", law.mpc.extrapolate, "mpc: extrapolate the setpoint at its last velocity")
      ->capture_default_str();
  cli.add_option("--commands-csv", csv_path, "write every control step (t, reason, x^c, x^d, tau) to this CSV");
  cli.add_option("--report", report_path, "write the counters to this JSON file at exit");
  CLI11_PARSE(cli, argc, argv);

  try {
    app::init_logging("controller", log_level);
    app::install_stop_handlers();
    control::validate(law);
    const auto rod = rod::load_model(robot_model);
    control::TendonRange range{Eigen::VectorXd(rod->n_tendons()), Eigen::VectorXd(rod->n_tendons())};
    for (int i = 0; i < rod->n_tendons(); ++i) {
      range.tension_min(i) = rod->tendon(i).tension_min;
      range.tension_max(i) = rod->tendon(i).tension_max;
    }
    app::refuse_output_over_input({"--commands-csv", csv_path}, {{"--robot-model", robot_model}, {"--model", model_file}});
    app::refuse_output_over_input({"--report", report_path}, {{"--robot-model", robot_model}, {"--model", model_file}});
    std::shared_ptr<control::Law> control_law;
    if (!model_file.empty()) control_law = control::load_law(law, model_file);
    control::ControllerNodeOptions o;
    o.rate_hz = rate_hz;
    o.law = law;
    o.control.period_ns = cosim::from_seconds(1.0 / rate_hz, "--rate");
    o.control.mode = mode;
    o.control.start_delay_ns = cosim::from_seconds(start_delay_s, "--start-delay");
    o.control.measurement_timeout_ns = cosim::from_seconds(timeout_s, "--measurement-timeout");
    o.control.on_loss = on_loss;
    o.latency_ns = cosim::from_seconds(latency_s, "--latency");
    // the commands file: written to CSV.partial, renamed to CSV unless the run failed (then the partial file
    // stays, under a name that says so)
    std::optional<app::AtomicFile> csv;
    if (!csv_path.empty()) csv.emplace(csv_path, app::Unfinished::keep);
    control::ControllerNode node(control_law, range, o, csv ? &csv->stream() : nullptr);

    cosim::ParticipantOptions p = control::ControllerNode::participant_options(service.robot_id);
    p.output_rate_hz = rate_hz;  // real time: the DDS deadline of its outputs
    p.cadence = node.cadence();  // lockstep: no StepAcks needed to count its commands
    p.timeout = std::chrono::milliseconds(static_cast<long>(service.timeout_s * 1000));
    service.domain.participant_name = "softloop-controller";
    cosim::LockstepParticipant participant(dds::make_transport(service.domain), p);
    spdlog::info("controller on domain {}, robot {}: {} law, {} Hz, {} loop, start delay {} s, latency {} s, on loss {} "
                 "after {} s, model {}", service.domain.domain_id, p.robot_id, control::to_string(law.kind), rate_hz,
                 control::to_string(mode), start_delay_s, latency_s, control::to_string(on_loss), timeout_s,
                 model_file.empty() ? std::string("(from ModelUpdate ") + control::required_model(law.kind) + ")" : model_file);
    double t_s = 0;
    const auto result = participant.run(
        [&](const cosim::StepInputs& in, cosim::StepOutputs& out) {
          node.on_step(in, out);
          t_s = cosim::to_seconds(in.t);
        },
        [] { return app::stop_requested(); });
    if (csv && result.outcome != cosim::RunOutcome::failed) csv->commit();
    const auto& c = node.controller().counters();
    app::write_report(report_path, "controller",
                              {{"steps", c.steps}, {"control", c.control}, {"start_delay", c.start_delay},
                               {"no_model", c.no_model}, {"no_setpoint", c.no_setpoint},
                               {"no_measurement", c.no_measurement}, {"lost_hold", c.lost_hold},
                               {"lost_relax", c.lost_relax}, {"non_finite", c.non_finite}, {"clamped", c.clamped},
                               {"measurements", c.measurements}, {"setpoints", c.setpoints},
                               {"rejected_inputs", c.rejected_inputs}, {"model_switches", c.model_switches},
                               {"commands_published", node.counters().commands_published},
                               {"model_updates_refused", node.counters().model_updates_refused},
                               {"dds_deadline_missed", static_cast<std::int64_t>(participant.health().dds_deadline_missed)},
                               {"peers_lost", static_cast<std::int64_t>(participant.health().peers_lost)},
                               {"inputs_late", static_cast<std::int64_t>(participant.health().inputs_late)}},
                              t_s);
    spdlog::info("{} control steps ({} clamped, {} without measurement), {} commands published", c.control, c.clamped,
                 c.no_measurement + c.lost_hold + c.lost_relax, node.counters().commands_published);
    return cosim::exit_code(result);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
