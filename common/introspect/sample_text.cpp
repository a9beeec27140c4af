#include "introspect/sample_text.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <fastrtps/types/DynamicData.h>

namespace softloop::introspect {

namespace t = eprosima::fastrtps::types;
using t::MemberId;

namespace {

bool is_primitive(const TypeDescription& d) {
  return d.kind() != "struct" && d.kind() != "sequence" && d.kind() != "array";
}

std::string number(double v, int digits) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// The value of member/element `id` of `c` as text; `quoted` says whether JSON needs it as a string.
std::string scalar(const TypeDescription& d, t::DynamicData& c, MemberId id, bool& quoted) {
  quoted = false;
  const std::string& k = d.kind();
  if (k == "boolean") return c.get_bool_value(id) ? "true" : "false";
  if (k == "octet") return std::to_string(static_cast<unsigned>(c.get_byte_value(id)));
  if (k == "int16") return std::to_string(c.get_int16_value(id));
  if (k == "int32") return std::to_string(c.get_int32_value(id));
  if (k == "int64") return std::to_string(c.get_int64_value(id));
  if (k == "uint16") return std::to_string(c.get_uint16_value(id));
  if (k == "uint32") return std::to_string(c.get_uint32_value(id));
  if (k == "uint64") return std::to_string(c.get_uint64_value(id));
  if (k == "float32") return number(c.get_float32_value(id), 9);
  if (k == "float64") return number(c.get_float64_value(id), 17);
  quoted = true;
  if (k == "char8") return std::string(1, c.get_char8_value(id));
  if (k == "string") return c.get_string_value(id);
  if (k == "enum") {
    std::uint32_t v = 0;
    if (c.get_enum_value(v, id) != t::ReturnCode_t::RETCODE_OK) throw std::invalid_argument("cannot read an enum");
    for (const auto& e : d.enumerators()) {
      if (e.value() == v) return e.name();
    }
    return std::to_string(v);
  }
  throw std::invalid_argument("kind " + k + " is not a primitive");
}

std::string json_scalar(const std::string& text, bool quoted) {
  if (quoted) return json_quote(text);
  if (text == "nan" || text == "inf" || text == "-inf") return "null";
  return text;
}

std::string index_text(std::uint32_t flat, const TypeDescription& array) {
  std::string s;
  std::vector<std::uint32_t> idx(static_cast<std::size_t>(array.bounds_size()));
  for (int i = array.bounds_size() - 1; i >= 0; --i) {
    idx[static_cast<std::size_t>(i)] = flat % array.bounds(i);
    flat /= array.bounds(i);
  }
  for (const auto i : idx) s += "[" + std::to_string(i) + "]";
  return s;
}

std::uint32_t array_size(const TypeDescription& d) {
  std::uint32_t n = 1;
  for (const auto b : d.bounds()) n *= b;
  return n;
}

class Decoder {
 public:
  // Appends the value of member `id` of container `c` (type d) named `name` to fields, returns its JSON.
  std::string value(const TypeDescription& d, t::DynamicData& c, MemberId id, const std::string& name,
                    std::vector<Field>* fields) {
    if (is_primitive(d)) {
      bool quoted = false;
      const std::string text = scalar(d, c, id, quoted);
      if (fields) fields->push_back({name, text});
      return json_scalar(text, quoted);
    }
    t::DynamicData* inner = c.loan_value(id);
    if (!inner) throw std::invalid_argument("field " + name + ": cannot read its value");
    std::string json;
    try {
      json = composite(d, *inner, name, fields);
    } catch (...) {
      c.return_loaned_value(inner);
      throw;
    }
    c.return_loaned_value(inner);
    return json;
  }

  std::string composite(const TypeDescription& d, t::DynamicData& data, const std::string& name,
                        std::vector<Field>* fields) {
    std::string json;
    if (d.kind() == "struct") {
      json = "{";
      for (int i = 0; i < d.members_size(); ++i) {
        const Member& m = d.members(i);
        const std::string n = name.empty() ? m.name() : name + "." + m.name();
        json += (i ? "," : "") + json_quote(m.name()) + ":" + value(m.type(), data, m.id(), n, fields);
      }
      return json + "}";
    }
    if (d.kind() == "array") {
      json = "[";
      const std::uint32_t n = array_size(d);
      for (std::uint32_t i = 0; i < n; ++i) {
        json += (i ? "," : "") + value(d.element(), data, i, name + index_text(i, d), fields);
      }
      return json + "]";
    }
    // sequence: one field
    json = "[";
    std::string cell;
    const std::uint32_t n = data.get_item_count();
    const bool flat = is_primitive(d.element());
    for (std::uint32_t i = 0; i < n; ++i) {
      if (flat) {
        bool quoted = false;
        const std::string text = scalar(d.element(), data, i, quoted);
        cell += (i ? " " : "") + text;
        json += (i ? "," : "") + json_scalar(text, quoted);
      } else {
        json += (i ? "," : "") + value(d.element(), data, i, name + "[" + std::to_string(i) + "]", nullptr);
      }
    }
    json += "]";
    if (fields) fields->push_back({name, flat ? cell : json});
    return json;
  }
};

void names(const TypeDescription& d, const std::string& name, std::vector<std::string>& out) {
  if (is_primitive(d) || d.kind() == "sequence") {
    out.push_back(name);
  } else if (d.kind() == "struct") {
    for (const auto& m : d.members()) names(m.type(), name.empty() ? m.name() : name + "." + m.name(), out);
  } else {
    for (std::uint32_t i = 0; i < array_size(d); ++i) names(d.element(), name + index_text(i, d), out);
  }
}

}  // namespace

DecodedSample decode(const TypeDescription& type, t::DynamicData& data) {
  if (type.kind() != "struct") throw std::invalid_argument("only struct types are decoded (kind " + type.kind() + ")");
  DecodedSample s;
  Decoder decoder;
  try {
    s.json = decoder.composite(type, data, "", &s.fields);
  } catch (const t::ReturnCode_t::ReturnCodeValue& code) {
    // DynamicData's value getters throw their return code (not a std::exception) when a member id or kind does
    // not fit the data: a description whose member ids the type builder did not keep
    throw std::invalid_argument("type " + type.name() + ": a member does not fit the data (Fast DDS return code " +
                                std::to_string(static_cast<int>(code)) + ")");
  }
  return s;
}

std::vector<std::string> column_names(const TypeDescription& type) {
  std::vector<std::string> out;
  names(type, "", out);
  return out;
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char ch : text) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

std::string json_quote(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(ch)));
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

}  // namespace softloop::introspect
