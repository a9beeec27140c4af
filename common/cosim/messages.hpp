#pragma once
// The co-simulation messages as plain C++ values, field for field the types of idl/softloop.idl (see there
// for the meaning of each field). common/cosim works on these, so that it is tested without DDS;
// common/dds converts them to and from the generated types.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "cosim/time.hpp"

namespace softloop::cosim {

// The data topics whose samples are counted by the lockstep protocol, in the order of the IDL TOPIC_* constants.
enum class DataTopic : std::uint8_t { robot_state = 0, pose_measurement, tendon_command, setpoint, model_update };
inline constexpr std::size_t kDataTopicCount = 5;
// Every topic, data topics first.
enum class Topic : std::uint8_t {
  robot_state = 0, pose_measurement, tendon_command, setpoint, model_update, clock, step_ack, status
};
inline constexpr std::size_t kTopicCount = 8;

// "RobotState", … : the DDS topic is "softloop/" + this name.
std::string_view topic_name(Topic topic);

// [-] cumulative sample counts per data topic, indexed by DataTopic.
using TopicCounts = std::array<std::uint64_t, kDataTopicCount>;
// A set of data topics: bit 1 << DataTopic.
using TopicMask = std::uint16_t;
inline constexpr TopicMask mask_of(DataTopic t) { return static_cast<TopicMask>(1u << static_cast<unsigned>(t)); }

enum class SolverStatus : std::uint8_t { ok = 0, solver_failure, non_finite };
enum class ParticipantState : std::uint8_t { joining = 0, running, finished, stopped, failed };
std::string_view state_name(ParticipantState state);

struct RobotState {
  std::string robot_id;
  std::uint64_t seq = 0;
  SimTime sim_time_ns = 0;            // [ns]
  std::vector<double> q;              // [1/m | -] (n_q)
  std::vector<double> q_dot;          // [1/(m s) | 1/s] (n_q)
  std::array<double, 3> tip_position{};     // [m] world frame
  std::array<double, 4> tip_orientation{1.0, 0.0, 0.0, 0.0};  // [-] unit quaternion (w, x, y, z), world frame
  std::vector<double> tension;        // [N] (n_tendons) applied over the step ending here
  SolverStatus solver_status = SolverStatus::ok;
  std::string solver_message;
  bool outside_model_domain = false;  // the strain left the model's domain (rod/strain_domain.hpp)
};

struct PoseMeasurement {
  std::string robot_id;
  std::uint64_t seq = 0;
  SimTime sample_time_ns = 0;          // [ns]
  SimTime delivery_time_ns = 0;        // [ns]
  std::array<double, 3> position{};    // [m] world frame
};

struct TendonCommand {
  std::string robot_id;
  std::uint64_t seq = 0;
  std::string source;
  SimTime sim_time_ns = 0;             // [ns]
  SimTime measurement_time_ns = -1;    // [ns] sample time of the newest pose it reacts to; -1: none
  std::vector<double> tension;         // [N] (n_tendons)
};

struct Setpoint {
  std::string robot_id;
  std::uint64_t seq = 0;
  SimTime sim_time_ns = 0;             // [ns]
  std::array<double, 3> position{};    // [m] world frame
  bool ends_step = false;              // lockstep: its writer's last Setpoint of the step, for its StepAck (rule 7)
};

struct ModelUpdate {
  std::string robot_id;
  std::uint32_t version = 0;
  SimTime sim_time_ns = 0;             // [ns]
  std::string kind;                    // "forward1" | "forward2" | "inverse"
  std::vector<std::uint8_t> model;     // serialized ModelFile
};

// What a participant publishes on each of its outputs, declared in its Status before the run (rule 5 of
// cosim/lockstep.hpp; the cadence_* fields of idl/softloop.idl): one sample per instant t_n of a rate grid
// (RateGrid(rate_numerator, rate_denominator)), published at the first step t_k >= t_n + latency_ns.
enum class CadenceKind : std::uint8_t {
  none = 0,         // not declared: its StepAcks carry its counts
  every_instant,    // a sample for every instant, several in one step if the rate is above 1/h (a sensor)
  newest_per_step   // a sample per step that holds instants, for the newest of them (a controller)
};
struct OutputCadence {
  CadenceKind kind = CadenceKind::none;
  std::int64_t rate_numerator = 0;    // [-] rate = rate_numerator / rate_denominator [Hz]
  std::int64_t rate_denominator = 1;  // [s]
  SimTime latency_ns = 0;             // [ns] >= 0
  bool declared() const { return kind != CadenceKind::none; }
};

struct RosterEntry {
  std::string name;
  std::int16_t stage = 0;
  TopicMask inputs = 0;                // the data topics it subscribes to
  TopicMask outputs = 0;               // the data topics it publishes
  TopicCounts counts{};                // as of the end of step k-1
  OutputCadence cadence{};             // its declared output cadence (Status::cadence)
};

struct Clock {
  std::string robot_id;
  std::uint64_t step = 0;
  SimTime sim_time_ns = 0;             // [ns] t_k
  SimTime step_ns = 0;                 // [ns] h
  bool lockstep = true;
  bool end_of_run = false;
  bool state_at_every_step = false;    // lockstep: a RobotState stamped t_j precedes Clock(j) at every j < end (rule 6)
  std::uint64_t state_count = 0;
  std::vector<RosterEntry> roster;
  double real_time_factor = 0.0;       // [-] real time: simulated s per wall s; 0 in lockstep
};

struct StepAck {
  std::string robot_id;
  std::string participant;
  std::uint64_t step = 0;
  TopicCounts counts{};                // step k included
};

struct Status {
  std::string robot_id;
  std::string participant;
  std::int16_t stage = 0;
  TopicMask inputs = 0;                // the data topics it subscribes to
  TopicMask outputs = 0;               // the data topics it publishes
  ParticipantState state = ParticipantState::joining;
  SimTime sim_time_ns = 0;             // [ns]
  std::uint64_t samples_received = 0;
  std::uint64_t samples_dropped = 0;
  std::uint64_t commands_rejected = 0;
  std::uint64_t commands_clamped = 0;
  std::uint64_t bad_messages = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t solver_failures = 0;
  std::string message;
  // who sends it (cosim/identity.hpp)
  std::string host;
  std::uint32_t pid = 0;
  std::uint64_t instance = 0;          // [-] random, new for every start
  std::int64_t started_ns = 0;         // [ns] Unix epoch
  std::uint64_t dds_deadline_missed = 0;  // [-] DDS deadline QoS misses (not the physics' pacing misses)
  std::uint64_t peers_lost = 0;        // [-] peers seen dying or stopping (real time)
  OutputCadence cadence{};             // lockstep: what it will publish, if declared (rule 5)
};

// One sample of any topic; the variant index equals the Topic value.
using Message =
    std::variant<RobotState, PoseMeasurement, TendonCommand, Setpoint, ModelUpdate, Clock, StepAck, Status>;

inline Topic topic_of(const Message& m) { return static_cast<Topic>(m.index()); }
const std::string& robot_id_of(const Message& m);

// Bounds of the wire types (idl/softloop.idl); messages beyond them cannot be sent.
inline constexpr std::size_t kMaxTendons = 16;
inline constexpr std::size_t kMaxDofs = 96;
inline constexpr std::size_t kMaxParticipants = 16;
inline constexpr std::size_t kMaxNameLength = 32;

}  // namespace softloop::cosim
