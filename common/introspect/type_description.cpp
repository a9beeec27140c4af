#include "introspect/type_description.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/DynamicTypeBuilder.h>
#include <fastrtps/types/DynamicTypeBuilderFactory.h>
#include <fastrtps/types/DynamicTypeBuilderPtr.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/MemberDescriptor.h>
#include <fastrtps/types/TypeDescriptor.h>
#include <google/protobuf/util/json_util.h>

namespace softloop::introspect {

namespace t = eprosima::fastrtps::types;

namespace {

const std::map<t::TypeKind, std::string>& primitive_names() {
  static const std::map<t::TypeKind, std::string> names{
      {t::TK_BOOLEAN, "boolean"}, {t::TK_BYTE, "octet"},     {t::TK_INT16, "int16"},     {t::TK_INT32, "int32"},
      {t::TK_INT64, "int64"},     {t::TK_UINT16, "uint16"},  {t::TK_UINT32, "uint32"},   {t::TK_UINT64, "uint64"},
      {t::TK_FLOAT32, "float32"}, {t::TK_FLOAT64, "float64"}, {t::TK_CHAR8, "char8"}};
  return names;
}

t::DynamicType_ptr primitive(const std::string& kind) {
  auto* f = t::DynamicTypeBuilderFactory::get_instance();
  if (kind == "boolean") return f->create_bool_type();
  if (kind == "octet") return f->create_byte_type();
  if (kind == "int16") return f->create_int16_type();
  if (kind == "int32") return f->create_int32_type();
  if (kind == "int64") return f->create_int64_type();
  if (kind == "uint16") return f->create_uint16_type();
  if (kind == "uint32") return f->create_uint32_type();
  if (kind == "uint64") return f->create_uint64_type();
  if (kind == "float32") return f->create_float32_type();
  if (kind == "float64") return f->create_float64_type();
  if (kind == "char8") return f->create_char8_type();
  return t::DynamicType_ptr(nullptr);
}

// Members of a struct or enum in member-id order (get_all_members fills a map by id).
std::map<t::MemberId, t::DynamicTypeMember*> members_of(const t::DynamicType_ptr& type) {
  std::map<t::MemberId, t::DynamicTypeMember*> members;
  type->get_all_members(members);
  return members;
}

}  // namespace

TypeDescription describe(const t::DynamicType_ptr& type) {
  if (!type) throw std::invalid_argument("no type (the writer announced no TypeObject, or a nested type is unknown)");
  TypeDescription d;
  const t::TypeKind kind = type->get_kind();
  if (const auto it = primitive_names().find(kind); it != primitive_names().end()) {
    d.set_kind(it->second);
    return d;
  }
  switch (kind) {
    case t::TK_STRING8:
      d.set_kind("string");
      d.add_bounds(type->get_bounds(0));
      return d;
    case t::TK_ALIAS:
      return describe(type->get_descriptor()->get_base_type());
    case t::TK_ENUM:
      d.set_kind("enum");
      d.set_name(type->get_name());
      for (const auto& [id, m] : members_of(type)) {
        Enumerator* e = d.add_enumerators();
        e->set_value(id);
        e->set_name(m->get_name());
      }
      return d;
    case t::TK_STRUCTURE:
      d.set_kind("struct");
      d.set_name(type->get_name());
      if (type->get_descriptor()->get_base_type()) {
        throw std::invalid_argument("type " + type->get_name() + ": struct inheritance is not supported");
      }
      for (const auto& [id, m] : members_of(type)) {
        Member* out = d.add_members();
        out->set_id(id);
        out->set_name(m->get_name());
        out->set_key(m->key_annotation());
        *out->mutable_type() = describe(m->get_descriptor()->get_type());
      }
      return d;
    case t::TK_SEQUENCE:
      d.set_kind("sequence");
      d.add_bounds(type->get_bounds(0));
      *d.mutable_element() = describe(type->get_descriptor()->get_element_type());
      return d;
    case t::TK_ARRAY:
      d.set_kind("array");
      for (std::uint32_t i = 0; i < type->get_bounds_size(); ++i) d.add_bounds(type->get_bounds(i));
      *d.mutable_element() = describe(type->get_descriptor()->get_element_type());
      return d;
    default:
      throw std::invalid_argument("type " + type->get_name() + ": kind 0x" +
                                  std::to_string(static_cast<int>(kind)) + " is not supported");
  }
}

std::uint64_t array_elements(const TypeDescription& d) {
  // n(array) = prod(bounds) n(element); n(struct) = sum over members; a sequence holds what its data holds
  const auto capped = [](double n) { return n > 1e18 ? std::uint64_t{1'000'000'000'000'000'000} : static_cast<std::uint64_t>(n); };
  if (d.kind() == "array") {
    double n = 1.0;
    for (const auto b : d.bounds()) n *= b;
    return capped(n * static_cast<double>(std::max<std::uint64_t>(1, array_elements(d.element()))));
  }
  if (d.kind() == "struct") {
    double n = 0.0;
    for (const auto& m : d.members()) n += static_cast<double>(array_elements(m.type()));
    return capped(n);
  }
  if (d.kind() == "sequence") return array_elements(d.element());
  return 0;
}

namespace {

// Fast DDS 2.9 makes a dimension of 0 into 100 elements (MAX_ELEMENTS_COUNT) and an array without dimensions
// into none: neither is an IDL array, and array_elements would misjudge both.
void check_dimensions(const TypeDescription& d, const std::string& root, const std::string& path) {
  if (d.kind() == "array") {
    if (d.bounds_size() == 0 || std::find(d.bounds().begin(), d.bounds().end(), 0u) != d.bounds().end()) {
      throw std::invalid_argument("type " + root + ": " + (path.empty() ? "the type" : path) +
                                  ": an array needs dimensions, each at least 1");
    }
  }
  if (d.kind() == "array" || d.kind() == "sequence") check_dimensions(d.element(), root, path + "[]");
  if (d.kind() == "struct") {
    for (const auto& m : d.members()) check_dimensions(m.type(), root, path.empty() ? m.name() : path + "." + m.name());
  }
}

}  // namespace

void check_array_elements(const TypeDescription& d) {
  check_dimensions(d, d.name(), "");
  const std::uint64_t n = array_elements(d);
  if (n > kMaxArrayElements) {
    throw std::invalid_argument("type " + d.name() + ": " + std::to_string(n) + " elements in fixed-size arrays, at most " +
                                std::to_string(kMaxArrayElements) + " (a DynamicData holds every element)");
  }
}

std::uint64_t min_serialized_size(const TypeDescription& d) {
  // the fewest CDR bytes a value can take (alignment aside): strings, enums and sequences at least their 4-byte
  // length or value; an array its elements; a struct the sum of its members; an empty struct none
  if (const std::size_t p = primitive_size(d.kind())) return p;
  if (d.kind() == "string" || d.kind() == "enum" || d.kind() == "sequence") return 4;
  if (d.kind() == "array") {
    std::uint64_t n = 1;
    for (const auto b : d.bounds()) n = b == 0 ? 0 : std::min<std::uint64_t>(n * b, 1u << 30);
    return n == 0 ? 0 : std::min<std::uint64_t>(n * min_serialized_size(d.element()), 1u << 30);
  }
  if (d.kind() == "struct") {
    std::uint64_t n = 0;
    for (const auto& m : d.members()) n = std::min<std::uint64_t>(n + min_serialized_size(m.type()), 1u << 30);
    return n;
  }
  return 0;
}

namespace {

void check_sequences(const TypeDescription& d, const std::string& root, const std::string& path) {
  if (d.kind() == "sequence") {
    if (min_serialized_size(d.element()) == 0) {
      throw std::invalid_argument("type " + root + ": " + path + ": a sequence of elements that serialize to no bytes (" +
                                  d.element().kind() + " " + d.element().name() +
                                  "): a sample's length field alone would make Fast DDS create that many elements");
    }
    check_sequences(d.element(), root, path + "[]");
  } else if (d.kind() == "array") {
    check_sequences(d.element(), root, path + "[]");
  } else if (d.kind() == "struct") {
    for (const auto& m : d.members()) check_sequences(m.type(), root, path.empty() ? m.name() : path + "." + m.name());
  }
}

}  // namespace

void check_sequence_elements(const TypeDescription& d) { check_sequences(d, d.name(), ""); }

namespace {

// Fast DDS's builders return a null builder or type, with only a log line, for a description it finds
// inconsistent (e.g. a type name that is not an IDL identifier): refuse it by name rather than hand a null type on.
t::DynamicType_ptr checked(t::DynamicType_ptr type, const TypeDescription& d) {
  if (!type) throw std::invalid_argument("type " + d.name() + " (" + d.kind() + "): Fast DDS cannot build it from this description");
  return type;
}
t::DynamicType_ptr built(const t::DynamicTypeBuilder_ptr& b, const TypeDescription& d) {
  return checked(b ? b->build() : t::DynamicType_ptr(), d);
}

t::DynamicType_ptr build_type(const TypeDescription& d) {
  auto* f = t::DynamicTypeBuilderFactory::get_instance();
  if (auto p = primitive(d.kind())) return p;
  if (d.kind() == "string") return checked(f->create_string_type(d.bounds_size() ? d.bounds(0) : t::MAX_STRING_LENGTH), d);
  if (d.kind() == "enum") {
    t::DynamicTypeBuilder_ptr b = f->create_enum_builder();
    b->set_name(d.name());
    for (const auto& e : d.enumerators()) b->add_empty_member(e.value(), e.name());
    return built(b, d);
  }
  if (d.kind() == "struct") {
    t::DynamicTypeBuilder_ptr b = f->create_struct_builder();
    b->set_name(d.name());
    for (const auto& m : d.members()) {
      if (b->add_member(m.id(), m.name(), build_type(m.type())) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        throw std::invalid_argument("type " + d.name() + ": cannot add member " + m.name());
      }
      if (m.key()) b->apply_annotation_to_member(m.id(), t::ANNOTATION_KEY_ID, "value", "true");
    }
    return built(b, d);
  }
  if (d.kind() == "sequence") {
    t::DynamicTypeBuilder_ptr b =
        f->create_sequence_builder(build_type(d.element()), d.bounds_size() ? d.bounds(0) : t::BOUND_UNLIMITED);
    return built(b, d);
  }
  if (d.kind() == "array") {
    std::vector<std::uint32_t> bounds(d.bounds().begin(), d.bounds().end());
    t::DynamicTypeBuilder_ptr b = f->create_array_builder(build_type(d.element()), bounds);
    return built(b, d);
  }
  throw std::invalid_argument("type description: kind = \"" + d.kind() + "\": unknown");
}

}  // namespace

t::DynamicType_ptr build(const TypeDescription& d) {
  check_array_elements(d);
  check_sequence_elements(d);
  return build_type(d);
}

namespace {

std::string type_text(const TypeDescription& d) {
  if (d.kind() == "string") return d.bounds_size() && d.bounds(0) ? "string<" + std::to_string(d.bounds(0)) + ">" : "string";
  if (d.kind() == "sequence") {
    const std::string e = type_text(d.element());
    return d.bounds_size() && d.bounds(0) ? "sequence<" + e + ", " + std::to_string(d.bounds(0)) + ">" : "sequence<" + e + ">";
  }
  if (d.kind() == "array") return type_text(d.element());  // dimensions follow the member name
  if (d.kind() == "struct" || d.kind() == "enum") return d.name();
  return d.kind();
}

void idl(const TypeDescription& d, const std::string& indent, std::string& out) {
  if (d.kind() == "enum") {
    out += indent + "enum " + d.name() + " {";
    for (int i = 0; i < d.enumerators_size(); ++i) {
      out += (i ? ", " : " ") + d.enumerators(i).name() + " = " + std::to_string(d.enumerators(i).value());
    }
    out += " }\n";
    return;
  }
  if (d.kind() != "struct") {
    out += indent + type_text(d) + "\n";
    return;
  }
  out += indent + "struct " + d.name() + " {\n";
  for (const auto& m : d.members()) {
    const TypeDescription* inner = &m.type();
    std::string dims;
    while (inner->kind() == "array") {
      for (const auto b : inner->bounds()) dims += "[" + std::to_string(b) + "]";
      inner = &inner->element();
    }
    out += indent + "  " + (m.key() ? "@key " : "") + type_text(*inner) + " " + m.name() + dims + ";\n";
  }
  out += indent + "};\n";
  // nested named types, once each
  for (const auto& m : d.members()) {
    const TypeDescription* inner = &m.type();
    while (inner->kind() == "array" || inner->kind() == "sequence") inner = &inner->element();
    if ((inner->kind() == "struct" || inner->kind() == "enum") && out.find(" " + inner->name() + " {") == std::string::npos) {
      idl(*inner, indent, out);
    }
  }
}

}  // namespace

std::string to_idl(const TypeDescription& d) {
  std::string out;
  idl(d, "", out);
  return out;
}

std::string to_json(const TypeDescription& d) {
  std::string out;
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  if (!google::protobuf::util::MessageToJsonString(d, &out, o).ok()) throw std::logic_error("TypeDescription to JSON");
  return out;
}

TypeDescription from_json(const std::string& json, const std::string& what) {
  TypeDescription d;
  const auto status = google::protobuf::util::JsonStringToMessage(json, &d);
  if (!status.ok()) throw std::invalid_argument(what + ": not a type description: " + std::string(status.message()));
  return d;
}

std::size_t primitive_size(const std::string& kind) {
  if (kind == "boolean" || kind == "octet" || kind == "char8") return 1;
  if (kind == "int16" || kind == "uint16") return 2;
  if (kind == "int32" || kind == "uint32" || kind == "float32" || kind == "enum") return 4;
  if (kind == "int64" || kind == "uint64" || kind == "float64") return 8;
  return 0;
}

}  // namespace softloop::introspect
