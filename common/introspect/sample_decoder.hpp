#pragma once
// Decodes serialized samples (CDR bytes with their encapsulation header, as RawType carries them) of one type,
// given as a TypeDescription: rebuilt into a DynamicType, so a recording decodes without the type's generated
// code. Also reads the fields a softloop message uses for indexing: `robot_id`, and the simulation time
// (`sim_time_ns`, else `sample_time_ns`).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <proto/introspect.pb.h>

#include "introspect/sample_text.hpp"

namespace softloop::introspect {

class SampleDecoder {
 public:
  explicit SampleDecoder(const TypeDescription& type);
  ~SampleDecoder();
  SampleDecoder(const SampleDecoder&) = delete;
  SampleDecoder& operator=(const SampleDecoder&) = delete;

  // Throws std::invalid_argument when the bytes are not a sample of this type, saying where they stop being one
  // (introspect::cdr_fault).
  DecodedSample decode(const std::vector<std::uint8_t>& bytes);
  // Only the indexing fields (cheaper than decode): false when the bytes do not deserialize.
  bool index(const std::vector<std::uint8_t>& bytes, std::string& robot_id, std::optional<std::int64_t>& sim_time_ns);

  const TypeDescription& type() const { return type_; }

 private:
  // Nothing when the bytes deserialized into Impl's DynamicData; otherwise why not.
  std::optional<std::string> deserialize(const std::vector<std::uint8_t>& bytes);
  struct Impl;
  TypeDescription type_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace softloop::introspect
