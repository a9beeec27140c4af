#pragma once
// Loading and validating rod model files (Protobuf text format, schema idl/rod_model.proto).

#include "rod/model.hpp"

#include <cstddef>
#include <memory>
#include <string>

namespace softloop::config { class RodModel; }

namespace softloop::rod {

// [-] the most generalized coordinates a model may have: MAX_DOFS of idl/softloop.idl (RobotState.q), 16 pieces of
// six strains. Larger models are refused on load (their dense n_q x n_q matrices would take gigabytes).
inline constexpr std::size_t kMaxCoordinates = 96;

// Reads, parses and validates a model file. Throws ConfigError("FILE: FIELD = VALUE: why").
std::shared_ptr<const RodModel> load_model(const std::string& path);

// Validates a parsed configuration and builds the model; `source` names it in error messages.
std::shared_ptr<const RodModel> build_model(const config::RodModel& config, const std::string& source);

// Parses Protobuf text (the contents of a model file) and builds the model; for tests and tools.
std::shared_ptr<const RodModel> parse_model(const std::string& text, const std::string& source);

}  // namespace softloop::rod
