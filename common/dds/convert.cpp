#include "dds/convert.hpp"

#include <stdexcept>

namespace softloop::dds {

namespace {

const std::string& bounded(const std::string& s, std::size_t max, const char* type, const char* field) {
  if (s.size() > max) {
    throw std::invalid_argument(std::string(type) + "." + field + " = \"" + s + "\": longer than " +
                                std::to_string(max) + " characters");
  }
  return s;
}

const std::vector<double>& bounded(const std::vector<double>& v, std::size_t max, const char* type,
                                   const char* field) {
  if (v.size() > max) {
    throw std::invalid_argument(std::string(type) + "." + field + ": " + std::to_string(v.size()) +
                                " values, at most " + std::to_string(max));
  }
  return v;
}

constexpr std::size_t kName = cosim::kMaxNameLength - 1;

}  // namespace

msg::RobotState to_idl(const cosim::RobotState& m) {
  msg::RobotState o;
  o.robot_id(bounded(m.robot_id, kName, "RobotState", "robot_id"));
  o.seq(m.seq);
  o.sim_time_ns(m.sim_time_ns);
  o.q(bounded(m.q, cosim::kMaxDofs, "RobotState", "q"));
  o.q_dot(bounded(m.q_dot, cosim::kMaxDofs, "RobotState", "q_dot"));
  o.tip_position(m.tip_position);
  o.tip_orientation(m.tip_orientation);
  o.tension(bounded(m.tension, cosim::kMaxTendons, "RobotState", "tension"));
  o.solver_status(static_cast<msg::SolverStatus>(m.solver_status));
  o.solver_message(m.solver_message.substr(0, 127));
  o.outside_model_domain(m.outside_model_domain);
  return o;
}

msg::PoseMeasurement to_idl(const cosim::PoseMeasurement& m) {
  msg::PoseMeasurement o;
  o.robot_id(bounded(m.robot_id, kName, "PoseMeasurement", "robot_id"));
  o.seq(m.seq);
  o.sample_time_ns(m.sample_time_ns);
  o.delivery_time_ns(m.delivery_time_ns);
  o.position(m.position);
  return o;
}

msg::TendonCommand to_idl(const cosim::TendonCommand& m) {
  msg::TendonCommand o;
  o.robot_id(bounded(m.robot_id, kName, "TendonCommand", "robot_id"));
  o.seq(m.seq);
  o.source(bounded(m.source, kName, "TendonCommand", "source"));
  o.sim_time_ns(m.sim_time_ns);
  o.measurement_time_ns(m.measurement_time_ns);
  o.tension(bounded(m.tension, cosim::kMaxTendons, "TendonCommand", "tension"));
  return o;
}

msg::Setpoint to_idl(const cosim::Setpoint& m) {
  msg::Setpoint o;
  o.robot_id(bounded(m.robot_id, kName, "Setpoint", "robot_id"));
  o.seq(m.seq);
  o.sim_time_ns(m.sim_time_ns);
  o.position(m.position);
  o.ends_step(m.ends_step);
  return o;
}

msg::ModelUpdate to_idl(const cosim::ModelUpdate& m) {
  msg::ModelUpdate o;
  o.robot_id(bounded(m.robot_id, kName, "ModelUpdate", "robot_id"));
  o.version(m.version);
  o.sim_time_ns(m.sim_time_ns);
  o.kind(bounded(m.kind, 15, "ModelUpdate", "kind"));
  o.model(m.model);
  return o;
}

namespace {
// RosterEntry and Status carry the cadence as flat fields (idl/softloop.idl); an unknown kind stays as it came, for
// cosim::cadence_problem to name.
template <class Idl>
void cadence_to_idl(const cosim::OutputCadence& c, Idl& o) {
  o.cadence_kind(static_cast<std::uint8_t>(c.kind));
  o.cadence_rate_numerator(c.rate_numerator);
  o.cadence_rate_denominator(c.rate_denominator);
  o.cadence_latency_ns(c.latency_ns);
}
template <class Idl>
cosim::OutputCadence cadence_from_idl(const Idl& m) {
  return {static_cast<cosim::CadenceKind>(m.cadence_kind()), m.cadence_rate_numerator(), m.cadence_rate_denominator(),
          m.cadence_latency_ns()};
}
}  // namespace

msg::Clock to_idl(const cosim::Clock& m) {
  msg::Clock o;
  o.robot_id(bounded(m.robot_id, kName, "Clock", "robot_id"));
  o.step(m.step);
  o.sim_time_ns(m.sim_time_ns);
  o.step_ns(m.step_ns);
  o.lockstep(m.lockstep);
  o.end_of_run(m.end_of_run);
  o.state_at_every_step(m.state_at_every_step);
  o.state_count(m.state_count);
  if (m.roster.size() > cosim::kMaxParticipants) {
    throw std::invalid_argument("Clock.roster: " + std::to_string(m.roster.size()) + " participants, at most " +
                                std::to_string(cosim::kMaxParticipants));
  }
  for (const auto& e : m.roster) {
    msg::RosterEntry r;
    r.name(bounded(e.name, kName, "RosterEntry", "name"));
    r.stage(e.stage);
    r.inputs(e.inputs);
    r.outputs(e.outputs);
    r.counts(e.counts);
    cadence_to_idl(e.cadence, r);
    o.roster().push_back(std::move(r));
  }
  o.real_time_factor(m.real_time_factor);
  return o;
}

msg::StepAck to_idl(const cosim::StepAck& m) {
  msg::StepAck o;
  o.robot_id(bounded(m.robot_id, kName, "StepAck", "robot_id"));
  o.participant(bounded(m.participant, kName, "StepAck", "participant"));
  o.step(m.step);
  o.counts(m.counts);
  return o;
}

msg::Status to_idl(const cosim::Status& m) {
  msg::Status o;
  o.robot_id(bounded(m.robot_id, kName, "Status", "robot_id"));
  o.participant(bounded(m.participant, kName, "Status", "participant"));
  o.stage(m.stage);
  o.inputs(m.inputs);
  o.outputs(m.outputs);
  o.state(static_cast<msg::ParticipantState>(m.state));
  o.sim_time_ns(m.sim_time_ns);
  o.samples_received(m.samples_received);
  o.samples_dropped(m.samples_dropped);
  o.commands_rejected(m.commands_rejected);
  o.commands_clamped(m.commands_clamped);
  o.bad_messages(m.bad_messages);
  o.deadline_misses(m.deadline_misses);
  o.solver_failures(m.solver_failures);
  o.message(m.message.substr(0, 255));
  o.host(m.host.substr(0, 63));
  o.pid(m.pid);
  o.instance(m.instance);
  o.started_ns(m.started_ns);
  o.dds_deadline_missed(m.dds_deadline_missed);
  o.peers_lost(m.peers_lost);
  cadence_to_idl(m.cadence, o);
  return o;
}

cosim::RobotState from_idl(const msg::RobotState& m) {
  cosim::RobotState o;
  o.robot_id = m.robot_id();
  o.seq = m.seq();
  o.sim_time_ns = m.sim_time_ns();
  o.q = m.q();
  o.q_dot = m.q_dot();
  o.tip_position = m.tip_position();
  o.tip_orientation = m.tip_orientation();
  o.tension = m.tension();
  o.solver_status = m.solver_status() <= msg::SOLVER_NON_FINITE ? static_cast<cosim::SolverStatus>(m.solver_status())
                                                                : cosim::SolverStatus::solver_failure;
  o.solver_message = m.solver_message();
  o.outside_model_domain = m.outside_model_domain();
  return o;
}

cosim::PoseMeasurement from_idl(const msg::PoseMeasurement& m) {
  cosim::PoseMeasurement o;
  o.robot_id = m.robot_id();
  o.seq = m.seq();
  o.sample_time_ns = m.sample_time_ns();
  o.delivery_time_ns = m.delivery_time_ns();
  o.position = m.position();
  return o;
}

cosim::TendonCommand from_idl(const msg::TendonCommand& m) {
  cosim::TendonCommand o;
  o.robot_id = m.robot_id();
  o.seq = m.seq();
  o.source = m.source();
  o.sim_time_ns = m.sim_time_ns();
  o.measurement_time_ns = m.measurement_time_ns();
  o.tension = m.tension();
  return o;
}

cosim::Setpoint from_idl(const msg::Setpoint& m) {
  cosim::Setpoint o;
  o.robot_id = m.robot_id();
  o.seq = m.seq();
  o.sim_time_ns = m.sim_time_ns();
  o.position = m.position();
  o.ends_step = m.ends_step();
  return o;
}

cosim::ModelUpdate from_idl(const msg::ModelUpdate& m) {
  cosim::ModelUpdate o;
  o.robot_id = m.robot_id();
  o.version = m.version();
  o.sim_time_ns = m.sim_time_ns();
  o.kind = m.kind();
  o.model = m.model();
  return o;
}

cosim::Clock from_idl(const msg::Clock& m) {
  cosim::Clock o;
  o.robot_id = m.robot_id();
  o.step = m.step();
  o.sim_time_ns = m.sim_time_ns();
  o.step_ns = m.step_ns();
  o.lockstep = m.lockstep();
  o.end_of_run = m.end_of_run();
  o.state_at_every_step = m.state_at_every_step();
  o.state_count = m.state_count();
  for (const auto& r : m.roster()) {
    cosim::RosterEntry e;
    e.name = r.name();
    e.stage = r.stage();
    e.inputs = r.inputs();
    e.outputs = r.outputs();
    for (std::size_t x = 0; x < cosim::kDataTopicCount; ++x) e.counts[x] = r.counts()[x];
    e.cadence = cadence_from_idl(r);
    o.roster.push_back(std::move(e));
  }
  o.real_time_factor = m.real_time_factor();
  return o;
}

cosim::StepAck from_idl(const msg::StepAck& m) {
  cosim::StepAck o;
  o.robot_id = m.robot_id();
  o.participant = m.participant();
  o.step = m.step();
  o.counts = m.counts();
  return o;
}

cosim::Status from_idl(const msg::Status& m) {
  cosim::Status o;
  o.robot_id = m.robot_id();
  o.participant = m.participant();
  o.stage = m.stage();
  o.inputs = m.inputs();
  o.outputs = m.outputs();
  o.state = m.state() <= msg::STATE_FAILED ? static_cast<cosim::ParticipantState>(m.state())
                                           : cosim::ParticipantState::failed;
  o.sim_time_ns = m.sim_time_ns();
  o.samples_received = m.samples_received();
  o.samples_dropped = m.samples_dropped();
  o.commands_rejected = m.commands_rejected();
  o.commands_clamped = m.commands_clamped();
  o.bad_messages = m.bad_messages();
  o.deadline_misses = m.deadline_misses();
  o.solver_failures = m.solver_failures();
  o.message = m.message();
  o.host = m.host();
  o.pid = m.pid();
  o.instance = m.instance();
  o.started_ns = m.started_ns();
  o.dds_deadline_missed = m.dds_deadline_missed();
  o.peers_lost = m.peers_lost();
  o.cadence = cadence_from_idl(m);
  return o;
}

}  // namespace softloop::dds
