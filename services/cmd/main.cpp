// softloop-cmd: publishes scripted tendon commands from a CSV (t,T0,T1,…; zero-order hold) as a lockstep
// participant, and optionally records the poses it receives (for tests and for poking at the arm).
#include <chrono>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/atomic_file.hpp"
#include "app/logging.hpp"
#include "app/same_file.hpp"
#include "app/shutdown.hpp"
#include "cosim/participant.hpp"
#include "cosim/tension_schedule.hpp"
#include "dds/cli.hpp"

using namespace softloop;

int main(int argc, char** argv) {
  CLI::App cli{"softloop-cmd: scripted tendon commands from a CSV (t,T0,T1,... in s and N)"};
  std::string log_level = "info";
  dds::ServiceOptions service;
  cosim::ParticipantOptions p;
  p.name = "cmd";
  p.stage = 2;
  std::string inputs, record;
  double linger_s = 0;
  app::add_log_level_option(cli, log_level);
  dds::add_service_options(cli, service);
  cli.add_option("--inputs", inputs, "CSV with header t,T0,T1,... (s, N); each row holds until the next")
      ->required()->check(CLI::ExistingFile);
  cli.add_option("--record", record, "write every PoseMeasurement received to this CSV");
  cli.add_option("--name", p.name, "participant name (physics --participants lists it)")->capture_default_str();
  cli.add_option("--stage", p.stage, "lockstep stage (2: after sensing, so recorded poses are those of the step)")
      ->capture_default_str();
  cli.add_option("--linger", linger_s,
                 "[s] after the run, keep the commands' writer (its transient-local history) this long for observers "
                 "that have not matched it yet, e.g. a softloop-record started with the run (SIGINT ends it)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  CLI11_PARSE(cli, argc, argv);

  try {
    app::init_logging("cmd", log_level);
    app::install_stop_handlers();
    app::refuse_output_over_input({"--record", record}, {{"--inputs", inputs}});
    const auto schedule = cosim::TensionSchedule::load_csv(inputs);
    // the record: written to RECORD.partial, renamed to RECORD when the run finished (else the partial file stays)
    std::optional<app::AtomicFile> file;
    if (!record.empty()) {
      file.emplace(record, app::Unfinished::keep);
      file->stream() << "received_time_ns,seq,sample_time_ns,delivery_time_ns,x,y,z\n";
      file->stream().precision(17);
      p.inputs = {cosim::DataTopic::pose_measurement};
    }
    p.robot_id = service.robot_id;
    p.outputs = {cosim::DataTopic::tendon_command};
    p.timeout = std::chrono::milliseconds(static_cast<long>(service.timeout_s * 1000));
    service.domain.participant_name = "softloop-cmd";
    cosim::LockstepParticipant participant(dds::make_transport(service.domain), p);
    spdlog::info("{} on domain {}, robot {}: {} rows of {} tensions from {}", p.name, service.domain.domain_id,
                 p.robot_id, schedule.rows().size(), schedule.n_tendons(), inputs);
    std::ptrdiff_t sent_row = -1;
    std::uint64_t poses = 0, commands = 0;
    bool warned = false;
    const auto result = participant.run(
        [&](const cosim::StepInputs& in, cosim::StepOutputs& out) {
          if (!warned) {
            warned = true;
            for (const auto& row : schedule.rows()) {
              if (row.t % in.step_ns != 0) {
                spdlog::warn("{}: the row at t = {} s takes effect at the next macro step boundary (h = {} s)",
                             inputs, cosim::to_seconds(row.t), cosim::to_seconds(in.step_ns));
                break;
              }
            }
          }
          for (const auto& m : in.poses) {
            if (!file) break;
            file->stream() << in.t << ',' << m.seq << ',' << m.sample_time_ns << ',' << m.delivery_time_ns << ','
                           << m.position[0] << ',' << m.position[1] << ',' << m.position[2] << '\n';
            ++poses;
          }
          const std::ptrdiff_t row = schedule.row_at(in.t);
          if (row > sent_row) {
            cosim::TendonCommand c;
            c.tension = schedule.rows()[static_cast<std::size_t>(row)].tension;
            out.publish(std::move(c));
            sent_row = row;
            ++commands;
          }
        },
        [] { return app::stop_requested(); });
    spdlog::info("{} commands published, {} poses recorded, {} steps", commands, poses, result.steps);
    const auto linger_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(linger_s);
    while (std::chrono::steady_clock::now() < linger_end && !app::stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (file) {
      if (result.outcome == cosim::RunOutcome::finished) {
        file->commit();
      } else {
        spdlog::warn("{}: left incomplete (the run did not finish)", file->partial_path());
      }
    }
    return cosim::exit_code(result);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
