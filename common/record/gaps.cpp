#include "record/gaps.hpp"

namespace softloop::record {

std::optional<Gap> GapDetector::observe(const std::string& writer, std::int64_t sequence) {
  const auto it = last_.find(writer);
  if (it == last_.end()) {
    last_.emplace(writer, sequence);
    return std::nullopt;
  }
  if (sequence <= it->second) {
    ++out_of_order_;
    return std::nullopt;
  }
  std::optional<Gap> gap;
  if (sequence > it->second + 1) {
    gap = Gap{writer, it->second + 1, sequence - 1};
    ++gaps_;
    lost_ += static_cast<std::uint64_t>(gap->count());
  }
  it->second = sequence;
  return gap;
}

}  // namespace softloop::record
