// softloop-sensing: samples the physics' tip pose at its own rate, with seeded Gaussian noise, random drops
// and a latency (fixed plus jitter) in simulation time, and publishes PoseMeasurement (sensing/pose_sensor.hpp).
#include <cstdio>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/logging.hpp"
#include "app/report.hpp"
#include "app/shutdown.hpp"
#include "cosim/participant.hpp"
#include "dds/cli.hpp"
#include "sensing/pose_sensor.hpp"

using namespace softloop;

int main(int argc, char** argv) {
  CLI::App cli{"softloop-sensing: the tip-position sensor (RobotState -> PoseMeasurement)"};
  std::string log_level = "info";
  dds::ServiceOptions service;
  cosim::ParticipantOptions p;
  p.name = "sensing";
  p.stage = 1;
  sensing::SensorOptions s;
  double latency_s = 0.0, jitter_s = 0.0;
  bool print = false;
  std::string report_path;
  app::add_log_level_option(cli, log_level);
  dds::add_service_options(cli, service);
  cli.add_option("--name", p.name, "participant name (physics --participants lists it)")->capture_default_str();
  cli.add_option("--stage", p.stage, "lockstep stage (acts after lower stages within a step)")->capture_default_str();
  cli.add_option("--rate", s.rate_hz, "[Hz] sampling rate")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--noise-sigma", s.noise_sigma, "[m] Gaussian noise per axis")->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--drop", s.drop_probability, "[-] probability of dropping a sample")->check(CLI::Range(0.0, 0.999999))->capture_default_str();
  cli.add_option("--latency", latency_s, "[s] delivery latency in simulation time")->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--jitter", jitter_s, "[s] extra latency, uniform in [0, jitter]")->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--seed", s.seed, "noise, drop and jitter seed")->capture_default_str();
  cli.add_flag("--print", print, "print every published pose to stdout as CSV");
  cli.add_option("--report", report_path, "write the counters to this JSON file at exit");
  CLI11_PARSE(cli, argc, argv);

  try {
    app::init_logging("sensing", log_level);
    app::install_stop_handlers();
    s.latency_ns = cosim::from_seconds(latency_s, "--latency");
    s.jitter_ns = cosim::from_seconds(jitter_s, "--jitter");
    sensing::PoseSensor sensor(s);
    p.robot_id = service.robot_id;
    p.inputs = {cosim::DataTopic::robot_state};
    p.outputs = {cosim::DataTopic::pose_measurement};
    p.output_rate_hz = s.rate_hz;  // real time: the DDS deadline of its outputs
    p.cadence = sensor.cadence();  // lockstep: no StepAcks needed to count its poses
    p.timeout = std::chrono::milliseconds(static_cast<long>(service.timeout_s * 1000));
    service.domain.participant_name = "softloop-sensing";
    cosim::LockstepParticipant participant(dds::make_transport(service.domain), p);
    spdlog::info("{} on domain {}, robot {}: {} Hz, sigma {} m, drop {}, latency {} s + [0, {}] s, seed {}", p.name,
                 service.domain.domain_id, p.robot_id, s.rate_hz, s.noise_sigma, s.drop_probability, latency_s,
                 jitter_s, s.seed);
    if (print) std::printf("sample_time_s,delivery_time_s,seq,x,y,z\n");
    std::vector<cosim::PoseMeasurement> due;
    std::uint64_t published = 0, states_received = 0;
    cosim::SimTime last_t = 0;
    const auto result = participant.run(
        [&](const cosim::StepInputs& in, cosim::StepOutputs& out) {
          for (const auto& state : in.robot_states) sensor.on_state(state);
          states_received += in.robot_states.size();
          last_t = in.t;
          due.clear();
          sensor.advance_to(in.t, due);
          for (auto& m : due) {
            if (print) {
              std::printf("%.9f,%.9f,%llu,%.9f,%.9f,%.9f\n", cosim::to_seconds(m.sample_time_ns),
                          cosim::to_seconds(m.delivery_time_ns), static_cast<unsigned long long>(m.seq),
                          m.position[0], m.position[1], m.position[2]);
            }
            out.publish(std::move(m));
            ++published;
          }
          if (print) std::fflush(stdout);
          out.health().samples_dropped = sensor.dropped();
        },
        [] { return app::stop_requested(); });
    spdlog::info("{} poses published, {} dropped, {} steps", published, sensor.dropped(), result.steps);
    if (!report_path.empty()) {
      app::write_report(report_path, "sensing",
                        {{"steps", static_cast<std::int64_t>(result.steps)},
                         {"states_received", static_cast<std::int64_t>(states_received)},
                         {"poses_published", static_cast<std::int64_t>(published)},
                         {"poses_dropped", static_cast<std::int64_t>(sensor.dropped())},
                         {"dds_deadline_missed", static_cast<std::int64_t>(participant.health().dds_deadline_missed)},
                         {"peers_lost", static_cast<std::int64_t>(participant.health().peers_lost)}},
                        cosim::to_seconds(last_t));
    }
    return cosim::exit_code(result);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
