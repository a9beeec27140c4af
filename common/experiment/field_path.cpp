#include "experiment/field_path.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "app/number.hpp"

namespace softloop::experiment {

namespace pb = google::protobuf;
using FD = pb::FieldDescriptor;

namespace {

std::vector<std::string> split(const std::string& path) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(path);
  while (std::getline(in, part, '.')) out.push_back(part);
  if (!path.empty() && path.back() == '.') out.push_back("");
  return out;
}

bool is_index(const std::string& s, int* index) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return false;
  *index = std::stoi(s);
  return true;
}

std::string field_list(const pb::Descriptor* d) {
  std::string out;
  for (int i = 0; i < d->field_count(); ++i) out += (i ? ", " : "") + d->field(i)->name();
  return out;
}

[[noreturn]] void no_field(const std::string& path, const std::string& at, const std::string& component,
                           const pb::Descriptor* d) {
  throw AxisError("path " + path + ": " + (at.empty() ? "" : at + " has no field ") +
                  (at.empty() ? "no field " : "") + "\"" + component + "\" (" + d->full_name() + " has: " +
                  field_list(d) + ")");
}

void walk(pb::Message& m, const std::vector<std::string>& parts, std::size_t k, const std::string& at,
          const std::string& path, std::vector<FieldRef>& out) {
  const pb::Descriptor* d = m.GetDescriptor();
  const pb::Reflection* r = m.GetReflection();
  if (k == parts.size()) {
    throw AxisError("path " + path + ": " + at + " is a message (" + d->full_name() + "); name one of its fields: " +
                    field_list(d));
  }
  const std::string& name = parts[k];
  if (name == "*") {
    // Every submessage in which the rest of the path names a field: defaults.*.rate_hz
    const std::size_t before = out.size();
    std::string tried;
    for (int i = 0; i < d->field_count(); ++i) {
      const FD* sub = d->field(i);
      if (sub->is_repeated() || sub->cpp_type() != FD::CPPTYPE_MESSAGE) continue;
      if (k + 1 < parts.size() && !sub->message_type()->FindFieldByName(parts[k + 1])) continue;
      walk(*r->MutableMessage(&m, sub), parts, k + 1, at.empty() ? sub->name() : at + "." + sub->name(), path, out);
    }
    if (out.size() == before) {
      throw AxisError("path " + path + ": * matches nothing: no field of " + (at.empty() ? d->full_name() : at) +
                      " has a field \"" + (k + 1 < parts.size() ? parts[k + 1] : "") + "\"");
    }
    return;
  }
  const FD* f = d->FindFieldByName(name);
  if (!f && d->full_name() == "softloop.scenario.Phase") {
    // phases.<name>.<process>...: the phase's Processes
    const FD* processes = d->FindFieldByName("processes");
    if (processes->message_type()->FindFieldByName(name)) {
      walk(*r->MutableMessage(&m, processes), parts, k, at + ".processes", path, out);
      return;
    }
  }
  if (!f) no_field(path, at, name, d);
  const std::string here = at.empty() ? name : at + "." + name;
  if (!f->is_repeated()) {
    if (f->cpp_type() == FD::CPPTYPE_MESSAGE) {
      walk(*r->MutableMessage(&m, f), parts, k + 1, here, path, out);
      return;
    }
    if (k + 1 != parts.size()) {
      throw AxisError("path " + path + ": " + here + " is a " + type_name(f) + ", it has no field \"" + parts[k + 1] + "\"");
    }
    out.push_back({&m, f, -1, here});
    return;
  }
  // A repeated field: an index, *, or an element's name.
  const int size = r->FieldSize(m, f);
  if (k + 1 == parts.size()) {
    throw AxisError("path " + path + ": " + here + " is a list of " + std::to_string(size) +
                    "; name an element: an index 0-" + std::to_string(size - 1) + " or *");
  }
  const std::string& sel = parts[k + 1];
  std::vector<int> indices;
  int index = -1;
  if (sel == "*") {
    for (int i = 0; i < size; ++i) indices.push_back(i);
    if (indices.empty()) throw AxisError("path " + path + ": " + here + " is empty; * matches nothing");
  } else if (is_index(sel, &index)) {
    if (index >= size) {
      throw AxisError("path " + path + ": " + here + " has " + std::to_string(size) + " elements, no index " + sel);
    }
    indices.push_back(index);
  } else {
    const FD* key = f->cpp_type() == FD::CPPTYPE_MESSAGE ? f->message_type()->FindFieldByName("name") : nullptr;
    std::string names;
    for (int i = 0; key && i < size; ++i) {
      const std::string n = r->GetRepeatedMessage(m, f, i).GetReflection()->GetString(r->GetRepeatedMessage(m, f, i), key);
      names += (i ? ", " : "") + n;
      if (n == sel) indices.push_back(i);
    }
    if (indices.empty()) {
      throw AxisError("path " + path + ": " + here + " has no element \"" + sel + "\"" +
                      (key ? " (names: " + names + "; or an index, or *)" : " (give an index or *)"));
    }
  }
  for (int i : indices) {
    const std::string elem = here + "." + std::to_string(i);
    if (f->cpp_type() == FD::CPPTYPE_MESSAGE) {
      walk(*r->MutableRepeatedMessage(&m, f, i), parts, k + 2, elem, path, out);
    } else {
      if (k + 2 != parts.size()) throw AxisError("path " + path + ": " + elem + " is a " + type_name(f) + ", it has no fields");
      out.push_back({&m, f, i, elem});
    }
  }
}

[[noreturn]] void bad_value(const std::string& path, const std::string& value, const FieldRef& f, const std::string& why) {
  throw AxisError("path " + path + " = " + value + ": " + why + " (" + f.where + " is a " + type_name(f.field) + ")");
}

template <class T>
bool parse_int(const std::string& s, T* v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

std::string type_name(const FD* f) {
  if (f->cpp_type() == FD::CPPTYPE_ENUM) {
    std::string names;
    for (int i = 0; i < f->enum_type()->value_count(); ++i) names += (i ? ", " : "") + f->enum_type()->value(i)->name();
    return "enum " + f->enum_type()->name() + " (" + names + ")";
  }
  return f->type_name();
}

std::vector<FieldRef> resolve_fields(pb::Message& root, const std::string& path) {
  const std::vector<std::string> parts = split(path);
  for (const auto& p : parts) {
    if (p.empty()) throw AxisError("path \"" + path + "\": empty component (write a.b.c)");
  }
  std::vector<FieldRef> out;
  walk(root, parts, 0, "", path, out);
  return out;
}

bool is_numeric(const FieldRef& f) {
  switch (f.field->cpp_type()) {
    case FD::CPPTYPE_DOUBLE: case FD::CPPTYPE_FLOAT: case FD::CPPTYPE_INT32: case FD::CPPTYPE_INT64:
    case FD::CPPTYPE_UINT32: case FD::CPPTYPE_UINT64:
      return true;
    default:
      return false;
  }
}

double numeric_value(const FieldRef& f, const std::string& path) {
  const pb::Reflection* r = f.message->GetReflection();
  const bool rep = f.index >= 0;
  switch (f.field->cpp_type()) {
    case FD::CPPTYPE_DOUBLE: return rep ? r->GetRepeatedDouble(*f.message, f.field, f.index) : r->GetDouble(*f.message, f.field);
    case FD::CPPTYPE_FLOAT: return rep ? r->GetRepeatedFloat(*f.message, f.field, f.index) : r->GetFloat(*f.message, f.field);
    case FD::CPPTYPE_INT32: return rep ? r->GetRepeatedInt32(*f.message, f.field, f.index) : r->GetInt32(*f.message, f.field);
    case FD::CPPTYPE_INT64: return static_cast<double>(rep ? r->GetRepeatedInt64(*f.message, f.field, f.index) : r->GetInt64(*f.message, f.field));
    case FD::CPPTYPE_UINT32: return rep ? r->GetRepeatedUInt32(*f.message, f.field, f.index) : r->GetUInt32(*f.message, f.field);
    case FD::CPPTYPE_UINT64: return static_cast<double>(rep ? r->GetRepeatedUInt64(*f.message, f.field, f.index) : r->GetUInt64(*f.message, f.field));
    default: throw AxisError("path " + path + ": " + f.where + " is a " + type_name(f.field) + ", not a number; a factor needs a number");
  }
}

void set_numeric(const FieldRef& f, double v, const std::string& path, const std::string& shown) {
  const pb::Reflection* r = f.message->GetReflection();
  pb::Message* m = f.message;
  const bool rep = f.index >= 0;
  if (!std::isfinite(v)) bad_value(path, shown, f, "not a finite number");
  auto whole = [&](double lo, double hi) {
    const double w = std::round(v);
    if (w < lo || w > hi) bad_value(path, shown, f, "out of range");
    return w;
  };
  switch (f.field->cpp_type()) {
    case FD::CPPTYPE_DOUBLE: rep ? r->SetRepeatedDouble(m, f.field, f.index, v) : r->SetDouble(m, f.field, v); return;
    case FD::CPPTYPE_FLOAT: rep ? r->SetRepeatedFloat(m, f.field, f.index, float(v)) : r->SetFloat(m, f.field, float(v)); return;
    case FD::CPPTYPE_INT32: { const auto w = static_cast<std::int32_t>(whole(INT32_MIN, INT32_MAX));
      rep ? r->SetRepeatedInt32(m, f.field, f.index, w) : r->SetInt32(m, f.field, w); return; }
    case FD::CPPTYPE_INT64: { const auto w = static_cast<std::int64_t>(whole(-9.2e18, 9.2e18));
      rep ? r->SetRepeatedInt64(m, f.field, f.index, w) : r->SetInt64(m, f.field, w); return; }
    case FD::CPPTYPE_UINT32: { const auto w = static_cast<std::uint32_t>(whole(0, UINT32_MAX));
      rep ? r->SetRepeatedUInt32(m, f.field, f.index, w) : r->SetUInt32(m, f.field, w); return; }
    case FD::CPPTYPE_UINT64: { const auto w = static_cast<std::uint64_t>(whole(0, 1.8e19));
      rep ? r->SetRepeatedUInt64(m, f.field, f.index, w) : r->SetUInt64(m, f.field, w); return; }
    default: bad_value(path, shown, f, "not a number field");
  }
}

void set_field(const FieldRef& f, const std::string& value, const std::string& path) {
  const pb::Reflection* r = f.message->GetReflection();
  pb::Message* m = f.message;
  const bool rep = f.index >= 0;
  switch (f.field->cpp_type()) {
    case FD::CPPTYPE_DOUBLE: case FD::CPPTYPE_FLOAT: {
      double v = 0;
      const auto res = std::from_chars(value.data(), value.data() + value.size(), v);
      if (value.empty() || res.ec != std::errc() || res.ptr != value.data() + value.size()) bad_value(path, value, f, "not a number");
      set_numeric(f, v, path, value);
      return;
    }
    case FD::CPPTYPE_INT32: case FD::CPPTYPE_INT64: {
      std::int64_t v = 0;
      if (!parse_int(value, &v)) bad_value(path, value, f, "not a whole number");
      set_numeric(f, static_cast<double>(v), path, value);
      return;
    }
    case FD::CPPTYPE_UINT32: case FD::CPPTYPE_UINT64: {
      std::uint64_t v = 0;
      if (!parse_int(value, &v)) bad_value(path, value, f, "not a whole number >= 0");
      set_numeric(f, static_cast<double>(v), path, value);
      return;
    }
    case FD::CPPTYPE_BOOL: {
      if (value != "true" && value != "false") bad_value(path, value, f, "not true or false");
      rep ? r->SetRepeatedBool(m, f.field, f.index, value == "true") : r->SetBool(m, f.field, value == "true");
      return;
    }
    case FD::CPPTYPE_ENUM: {
      const pb::EnumValueDescriptor* e = f.field->enum_type()->FindValueByName(value);
      if (!e) bad_value(path, value, f, "not a value of the enum");
      rep ? r->SetRepeatedEnum(m, f.field, f.index, e) : r->SetEnum(m, f.field, e);
      return;
    }
    case FD::CPPTYPE_STRING: {
      std::string v = value;
      if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
      rep ? r->SetRepeatedString(m, f.field, f.index, v) : r->SetString(m, f.field, v);
      return;
    }
    case FD::CPPTYPE_MESSAGE:
      bad_value(path, value, f, "a message cannot be set from one value");
  }
}

}  // namespace softloop::experiment
