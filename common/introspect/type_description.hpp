#pragma once
// A discovered DDS type (Fast DDS 2.9 DynamicType, built from the writer's TypeObject) as a TypeDescription
// (idl/introspect.proto) that can be printed, stored (softloop-record keeps it as JSON in its topics table) and
// rebuilt into an equal DynamicType, which decodes the stored samples without the type's generated code.
// Supported: primitives, bounded/unbounded strings, enums, structs, sequences, arrays, aliases (resolved).
// Unions, maps, bitsets and wide strings throw std::invalid_argument naming the type.

#include <cstddef>
#include <cstdint>
#include <string>

#include <fastrtps/types/DynamicTypePtr.h>
#include <proto/introspect.pb.h>

namespace softloop::introspect {

TypeDescription describe(const eprosima::fastrtps::types::DynamicType_ptr& type);
// Throws std::invalid_argument for a type with more than kMaxArrayElements array elements (check_array_elements)
// or a sequence of elements that serialize to no bytes (check_sequence_elements).
eprosima::fastrtps::types::DynamicType_ptr build(const TypeDescription& description);

// [-] the most elements a type may hold in its fixed-size arrays, nested ones multiplied out: Fast DDS 2.9's
// DynamicData creates every element when it is created (1 Mi float64 take about 2 s and 110 MB here).
inline constexpr std::uint64_t kMaxArrayElements = 1u << 20;
std::uint64_t array_elements(const TypeDescription& description);
// Throws std::invalid_argument naming the type when it holds more than kMaxArrayElements array elements, or an
// array without dimensions or with a dimension of 0.
void check_array_elements(const TypeDescription& description);
// [B] the fewest CDR bytes a value of the type takes (alignment aside; an empty struct: 0).
std::uint64_t min_serialized_size(const TypeDescription& description);
// Throws std::invalid_argument naming the type and member when a sequence's elements can serialize to no bytes
// (an empty struct, arrays of them): Fast DDS 2.9 neither checks a sequence's length against its bound nor
// against the bytes left, so one sample of such a type made it create ~2e9 elements (minutes, then out of memory).
void check_sequence_elements(const TypeDescription& description);

// IDL-like text, one member per line: "struct softloop::msg::PoseMeasurement {\n  @key string<32> robot_id;\n ...}".
std::string to_idl(const TypeDescription& description);

// [bytes] the CDR size of a primitive member kind as TypeDescription names it ("int16", "float64", "enum", ...);
// 0 for anything else (strings, sequences, structs).
std::size_t primitive_size(const std::string& kind);

// JSON (Protobuf's mapping, one line) and back; from_json throws std::invalid_argument naming `what`.
std::string to_json(const TypeDescription& description);
TypeDescription from_json(const std::string& json, const std::string& what);

}  // namespace softloop::introspect
