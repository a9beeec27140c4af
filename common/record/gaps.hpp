#pragma once
// Gap detection over writers' RTPS sequence numbers (pure: tested without DDS). Every DataWriter numbers its
// samples 1, 2, 3, ...; a reliable keep-all reader receives them in order, so a jump from s to s' > s + 1 means
// the samples s + 1 ... s' - 1 were lost (the writer dropped them from its history before delivering them, or
// the path lost them under best effort). The first sample seen from a writer sets its baseline: a recorder that
// joins late (or gets a keep-last writer's history) has not lost what came before it.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace softloop::record {

struct Gap {
  std::string writer_guid;
  std::int64_t first_missing = 0;  // [-] sequence numbers first_missing ... last_missing were not received
  std::int64_t last_missing = 0;
  std::int64_t count() const { return last_missing - first_missing + 1; }
};

class GapDetector {
 public:
  // Feeds the next sample of `writer_guid`; returns the gap that ends just before it, if any.
  std::optional<Gap> observe(const std::string& writer_guid, std::int64_t sequence);

  std::uint64_t gaps() const { return gaps_; }
  std::uint64_t lost() const { return lost_; }              // samples in all gaps
  std::uint64_t out_of_order() const { return out_of_order_; }  // repeated or older sequence numbers (ignored)
  std::size_t writers() const { return last_.size(); }

 private:
  std::map<std::string, std::int64_t> last_;
  std::uint64_t gaps_ = 0, lost_ = 0, out_of_order_ = 0;
};

}  // namespace softloop::record
