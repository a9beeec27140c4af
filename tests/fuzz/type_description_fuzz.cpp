// Type descriptions as a recording stores them (JSON in its topics table, introspect::from_json) and the samples
// decoded with them (softloop-record export, softloop-replay): the input is the JSON, a NUL byte, then a
// serialized sample. A description is either refused with std::invalid_argument naming the topic, or rebuilt
// into a DynamicType that prints as IDL, names its CSV columns and decodes (or refuses) the sample; Fast DDS
// must read every sample introspect::cdr_fault passes on to it.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <fastdds/dds/log/Log.hpp>
#include <fastrtps/types/DynamicDataFactory.h>

#include "fuzz_support.hpp"
#include "introspect/sample_decoder.hpp"
#include "introspect/type_description.hpp"

namespace {

// Fast DDS 2.9 leaves some DynamicData registered with its DynamicDataFactory (hundreds of thousands of inputs
// leave enough); its static releaser deletes them after the Log singleton is gone, and the error a nested delete
// logs crashed the process after its last input (SEGV in Log::QueueLog). An exit handler registered once Log
// exists runs before Log is destroyed: the factory is released there, while Log can still take the message.
void release_dynamic_data_at_exit() {
  static const bool registered = [] {
    (void)eprosima::fastdds::dds::Log::GetVerbosity();  // Log's resources exist before the handler is registered
    return std::atexit([] { eprosima::fastrtps::types::DynamicDataFactory::delete_instance(); }) == 0;
  }();
  if (!registered) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace softloop;
  release_dynamic_data_at_exit();
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t json_size = nul ? static_cast<std::size_t>(nul - data) : size;
  const std::string json = fuzz::text(data, json_size);
  const std::vector<std::uint8_t> sample(nul ? nul + 1 : data + size, data + size);
  introspect::TypeDescription type;
  try {
    type = introspect::from_json(json, "topic softloop/X");
  } catch (const std::invalid_argument& e) {
    fuzz::expect_names(e.what(), "topic softloop/X");
    return 0;
  }
  try {
    (void)introspect::to_idl(type);
    (void)introspect::build(type);
    if (type.kind() != "struct") return 0;
    (void)introspect::column_names(type);
    introspect::SampleDecoder decoder(type);
    std::string robot_id;
    std::optional<std::int64_t> sim_time;
    (void)decoder.index(sample, robot_id, sim_time);
    (void)decoder.decode(sample);
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).empty()) std::abort();
    // Fast DDS only sees bytes introspect::cdr_fault passes: those it must read
    if (std::string(e.what()).find("Fast DDS cannot deserialize it") != std::string::npos) {
      std::fprintf(stderr, "cdr_fault passed bytes Fast DDS cannot read: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}
