#pragma once
// Replay of a softloop-record file (no DDS here; the DDS side is softloop-replay).
//   Lockstep reproduction: the recorded TendonCommands of one robot, in recording order, to be re-published at
//   the macro step whose time t_k equals their stamp (a lockstep participant publishes a command stamped with
//   the t_k it acts on, cosim/participant.hpp), so a fresh softloop-physics receives the same commands at the
//   same steps. The recorded RobotStates are the reference: StateCheck compares each state the new physics
//   publishes with the recorded one of the same seq, byte for byte (the serialized sample).
//   Real-time replay: every message of the chosen topics in recording order with its reception time, to be sent
//   again with the recorded spacing divided by the rate factor.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cosim/messages.hpp"
#include "record/store.hpp"

namespace softloop::replay {

// Throws std::runtime_error naming the file when the recording has no softloop/TendonCommand topic or a sample
// does not decode.
std::vector<cosim::TendonCommand> recorded_commands(const record::Store& store, const std::string& robot_id);

// The serialized bytes of the generated msg::RobotState for `state` (what the physics' writer sends, before
// the writer's zero padding to a multiple of 4 bytes).
std::vector<std::uint8_t> serialize(const cosim::RobotState& state);

class StateCheck {
 public:
  // The recorded RobotStates of `robot_id`, by seq.
  StateCheck(const record::Store& store, const std::string& robot_id);
  // Compares one state of the replay with the recorded state of the same seq.
  void check(const cosim::RobotState& state);

  std::size_t recorded() const { return reference_.size(); }
  std::uint64_t identical() const { return identical_; }
  std::uint64_t different() const { return different_; }
  std::uint64_t missing_reference() const { return missing_; }  // replayed states with a seq not recorded
  const std::string& first_difference() const { return first_difference_; }

 private:
  std::map<std::uint64_t, std::vector<std::uint8_t>> reference_;
  std::uint64_t identical_ = 0, different_ = 0, missing_ = 0;
  std::string first_difference_;
};

}  // namespace softloop::replay
