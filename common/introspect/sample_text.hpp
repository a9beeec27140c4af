#pragma once
// One decoded sample (Fast DDS DynamicData of a discovered or rebuilt type) as named fields, the one way echo
// and export print values:
//   flat fields: struct members as "a.b", array elements as "name[i]" (row-major for several dimensions), a
//     sequence of primitives as one field with its elements separated by spaces, a sequence of structs as one
//     field holding its JSON; the field names depend on the type only (column_names), so CSV columns are fixed;
//   JSON: nested objects and lists.
// Numbers are printed exactly: float64 with 17 significant digits, float32 with 9 (both round-trip); enums by
// their enumerator's name; non-finite numbers as nan / inf / -inf (JSON: null).

#include <string>
#include <vector>

#include <fastrtps/types/DynamicData.h>
#include <proto/introspect.pb.h>

namespace softloop::introspect {

struct Field {
  std::string name;
  std::string text;
};

struct DecodedSample {
  std::vector<Field> fields;
  std::string json;
};

// `data` holds a value of the struct type `type`. Throws std::invalid_argument if they do not fit.
DecodedSample decode(const TypeDescription& type, eprosima::fastrtps::types::DynamicData& data);

// The flat field names of the struct type `type`, in the order decode() produces them.
std::vector<std::string> column_names(const TypeDescription& type);

// One CSV cell: quoted (with "" for ") when it holds a comma, a quote or a line break.
std::string csv_cell(const std::string& text);

// A JSON string literal.
std::string json_quote(const std::string& text);

}  // namespace softloop::introspect
