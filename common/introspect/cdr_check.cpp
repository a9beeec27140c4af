#include "introspect/cdr_check.hpp"

#include <algorithm>
#include <vector>

#include "introspect/type_description.hpp"

namespace softloop::introspect {

namespace {

// Walks the body of a sample as Fast CDR reads it; `off` is relative to the start of the body, which is where
// Fast CDR's alignment starts (read_encapsulation resets it there).
class Walk {
 public:
  Walk(const std::uint8_t* body, std::size_t size, bool little_endian) : body_(body), n_(size), little_(little_endian) {}

  bool value(const TypeDescription& d) {
    if (const std::size_t size = primitive_size(d.kind())) return primitive(d.kind(), size);
    if (d.kind() == "string") {
      std::uint32_t length = 0;
      if (!length_field(length)) return false;
      if (length > n_ - off_) {
        kind_ = &d.kind();
        return fail("a string of " + std::to_string(length) + " bytes, " + left() + " left");
      }
      off_ += length;
      return true;
    }
    if (d.kind() == "sequence") {
      std::uint32_t length = 0;
      if (!length_field(length)) return false;
      return elements(d.element(), length, false);
    }
    if (d.kind() == "array") {
      // (check_array_elements refuses the two that Fast DDS reads otherwise: no dimension, a dimension of 0)
      if (d.bounds_size() == 0) return fail("an array without dimensions");
      std::uint64_t count = 1;
      for (const auto b : d.bounds()) count = std::min<std::uint64_t>(count * b, kMaxArrayElements + 1);
      if (count == 0) return fail("an array with a dimension of 0");
      if (count > kMaxArrayElements) return fail("an array of over " + std::to_string(kMaxArrayElements) + " elements");
      return elements(d.element(), count, true);
    }
    if (d.kind() == "struct") {
      // Fast DDS's struct builder numbers members 0, 1, ... in the order they are added (the description's
      // order, whatever ids it gives) and drops an unnamed one, whose number is then skipped; DynamicData reads
      // numbers 0 .. (named members - 1).
      int named = 0;
      for (const auto& m : d.members()) named += !m.name().empty();
      for (int i = 0; i < named; ++i) {
        const Member& m = d.members(i);
        if (m.name().empty()) continue;
        path_.push_back({&m.name(), -1});
        if (!value(m.type())) return false;
        path_.pop_back();
      }
      return true;
    }
    return fail("a member of kind \"" + d.kind() + "\", which cannot be decoded");
  }

  std::optional<std::string> fault() const { return fault_; }

 private:
  struct Frame {
    const std::string* name;
    std::int64_t index;  // -1: a struct member
  };

  // An array's count is bounded by kMaxArrayElements; a sequence's comes from the bytes.
  bool elements(const TypeDescription& element, std::uint64_t count, bool array) {
    if (count == 0) return true;
    // each element takes at least its minimum size: refuse a count the bytes left cannot hold before walking it
    const std::uint64_t min = min_serialized_size(element);
    if (min == 0 && !array) return fail(std::to_string(count) + " elements that serialize to no bytes");
    if (min > 0 && count > (n_ - off_) / min) {
      return fail(std::to_string(count) + " elements of at least " + std::to_string(min) + " bytes, " + left() + " left");
    }
    static const std::string kElement;
    path_.push_back({&kElement, 0});
    for (std::uint64_t i = 0; i < count; ++i) {
      path_.back().index = static_cast<std::int64_t>(i);
      if (!value(element)) return false;
    }
    path_.pop_back();
    return true;
  }

  bool length_field(std::uint32_t& length) {
    static const std::string kLength = "uint32 length";
    if (!primitive(kLength, 4)) return false;
    const std::uint8_t* p = body_ + off_ - 4;
    length = 0;
    for (int i = 0; i < 4; ++i) length |= static_cast<std::uint32_t>(p[little_ ? i : 3 - i]) << (8 * i);
    return true;
  }

  bool primitive(const std::string& kind, std::size_t size) {
    const std::size_t aligned = (off_ + size - 1) / size * size;
    if (aligned > n_ || n_ - aligned < size) {
      kind_ = &kind;
      return fail(std::to_string(size) + " bytes needed, " + std::to_string(n_ > aligned ? n_ - aligned : 0) + " left");
    }
    if (kind == "boolean" && body_[aligned] > 1) {
      kind_ = &kind;
      off_ = aligned;
      return fail("a boolean of value " + std::to_string(body_[aligned]) + " (Fast CDR reads only 0 and 1)");
    }
    off_ = aligned + size;
    return true;
  }

  std::string left() const { return std::to_string(n_ - off_); }

  bool fail(const std::string& what) {
    std::string where;
    for (const auto& f : path_) {
      if (f.index >= 0) {
        where += "[" + std::to_string(f.index) + "]";
      } else {
        where += (where.empty() ? "" : ".") + *f.name;
      }
    }
    fault_ = "at byte " + std::to_string(4 + off_) + (where.empty() ? "" : ", member " + where) +
             (kind_ ? " (" + *kind_ + ")" : "") + ": " + what;
    return false;
  }

  const std::uint8_t* body_;
  std::size_t n_;
  bool little_;
  std::size_t off_ = 0;
  const std::string* kind_ = nullptr;
  std::vector<Frame> path_;
  std::optional<std::string> fault_;
};

}  // namespace

std::optional<std::string> cdr_fault(const TypeDescription& type, const std::uint8_t* bytes, std::size_t size) {
  if (size < 4) return std::to_string(size) + " bytes: no 4-byte encapsulation header";
  if (bytes[0] != 0) return "encapsulation header: byte 0 is " + std::to_string(bytes[0]) + ", not 0";
  if (bytes[1] > 3) return "encapsulation header: byte 1 is " + std::to_string(bytes[1]) + ", not a CDR encapsulation (0-3)";
  Walk walk(bytes + 4, size - 4, (bytes[1] & 1) != 0);
  if (walk.value(type)) return std::nullopt;
  return walk.fault();
}

}  // namespace softloop::introspect
