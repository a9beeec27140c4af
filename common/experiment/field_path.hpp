#pragma once
// Fields of a Protobuf message named by a dotted path (an experiment axis: `defaults.controller.latency_s`,
// `phases.open_loop.controller.mode`, `model.sections.*.material.density`), found by reflection and set from
// text as a scenario file would write them.
//
// Components: a field name; on a repeated field an index, `*` (every element) or, for a repeated message with a
// `name` field (Scenario.phases), an element's name. A Phase takes its Processes' fields directly
// (`phases.open_loop.controller` = `phases.open_loop.processes.controller`).

#include <stdexcept>
#include <string>
#include <vector>

#include <google/protobuf/message.h>

namespace softloop::experiment {

// A path that names nothing, a value of the wrong type, an assignment that cannot be parsed; what() names the
// path and the value.
class AxisError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One scalar field (an element of it, for a repeated field) inside a message.
struct FieldRef {
  google::protobuf::Message* message = nullptr;
  const google::protobuf::FieldDescriptor* field = nullptr;
  int index = -1;  // element of a repeated field; -1 for a singular one
  std::string where;  // the concrete path, e.g. phases.1.processes.controller.latency_s
};

// Every scalar field `path` names in `root` (one, or more through `*`), in document order; submessages on the
// way are created. Throws AxisError("path P: ...") naming the component that does not exist and the fields
// that do.
std::vector<FieldRef> resolve_fields(google::protobuf::Message& root, const std::string& path);

// Sets the field from text: numbers (finite), true/false, enum value names, strings (optionally "quoted").
// Throws AxisError naming the path, the value and the type expected.
void set_field(const FieldRef& f, const std::string& value, const std::string& path);

// The field's value as a number (numeric fields only; AxisError otherwise).
double numeric_value(const FieldRef& f, const std::string& path);
bool is_numeric(const FieldRef& f);

// Sets a numeric field to `v` (integer fields: rounded; AxisError if out of range).
void set_numeric(const FieldRef& f, double v, const std::string& path, const std::string& shown_value);

// "double", "uint32", "bool", "enum ControlMode (CLOSED, OPEN, ...)", "string", ...
std::string type_name(const google::protobuf::FieldDescriptor* field);

}  // namespace softloop::experiment
