// Recorded or discovered samples of softloop's types decoded without the generated code (softloop-topic echo,
// softloop-record's index and export): byte 0 selects the type (mod 8, cosim::Topic order), the rest is the
// serialized payload. SampleDecoder::decode either decodes it or throws std::invalid_argument; index (the
// recorder's fast path, which reads robot_id and the simulation time straight from the CDR prefix) must agree
// with the full decode whenever both succeed. Bytes introspect::cdr_fault passes must decode: Fast DDS only sees
// those (it leaks what it was building when bytes run out).

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <vector>

#include "introspect/sample_decoder.hpp"
#include "softloop_types.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace softloop;
  static std::array<std::unique_ptr<introspect::SampleDecoder>, 8> decoders = [] {
    std::array<std::unique_ptr<introspect::SampleDecoder>, 8> d;
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = std::make_unique<introspect::SampleDecoder>(fuzz::softloop_types()[i]);
    return d;
  }();
  if (size < 1) return 0;
  auto& decoder = *decoders[data[0] % decoders.size()];
  const std::vector<std::uint8_t> bytes(data + 1, data + size);
  std::string robot_id;
  std::optional<std::int64_t> sim_time;
  const bool indexed = decoder.index(bytes, robot_id, sim_time);
  try {
    const introspect::DecodedSample s = decoder.decode(bytes);
    if (!indexed) {
      std::fprintf(stderr, "decode succeeds where index fails\n");
      std::abort();
    }
    // the member index() reads: sim_time_ns, else sample_time_ns
    std::string time_field = "sample_time_ns";
    for (const auto& m : decoder.type().members()) {
      if (m.name() == "sim_time_ns") time_field = m.name();
    }
    for (const auto& f : s.fields) {
      const bool robot = f.name == "robot_id" && f.text != robot_id;
      const bool time = f.name == time_field && (!sim_time || f.text != std::to_string(*sim_time));
      if (robot || time) {
        std::fprintf(stderr, "index and decode disagree on %s: decode \"%s\", index \"%s\" / %lld\n", f.name.c_str(),
                     f.text.c_str(), robot_id.c_str(), sim_time ? static_cast<long long>(*sim_time) : -1LL);
        std::abort();
      }
    }
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).empty()) std::abort();
    if (std::string(e.what()).find("Fast DDS cannot deserialize it") != std::string::npos) {
      std::fprintf(stderr, "cdr_fault passed bytes Fast DDS cannot read: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}
