#pragma once
// A discovered DDS type (Fast DDS 2.9 DynamicType, built from the writer's TypeObject) as a TypeDescription
// (idl/introspect.proto) that can be printed, stored (softloop-record keeps it as JSON in its topics table) and
// rebuilt into an equal DynamicType, which decodes the stored samples without the type's generated code.
// Supported: primitives, bounded/unbounded strings, enums, structs, sequences, arrays, aliases (resolved).
// Unions, maps, bitsets and wide strings throw std::invalid_argument naming the type.

#include <cstddef>
#include <string>

#include <fastrtps/types/DynamicTypePtr.h>
#include <proto/introspect.pb.h>

namespace softloop::introspect {

TypeDescription describe(const eprosima::fastrtps::types::DynamicType_ptr& type);
eprosima::fastrtps::types::DynamicType_ptr build(const TypeDescription& description);

// IDL-like text, one member per line: "struct softloop::msg::PoseMeasurement {\n  @key string<32> robot_id;\n ...}".
std::string to_idl(const TypeDescription& description);

// [bytes] the CDR size of a primitive member kind as TypeDescription names it ("int16", "float64", "enum", ...);
// 0 for anything else (strings, sequences, structs).
std::size_t primitive_size(const std::string& kind);

// JSON (Protobuf's mapping, one line) and back; from_json throws std::invalid_argument naming `what`.
std::string to_json(const TypeDescription& description);
TypeDescription from_json(const std::string& json, const std::string& what);

}  // namespace softloop::introspect
