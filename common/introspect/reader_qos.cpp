#include "introspect/reader_qos.hpp"

#include <algorithm>

namespace softloop::introspect {

std::string ReaderChoice::text() const {
  std::string s = std::string(reliable ? "RELIABLE" : "BEST_EFFORT") + " " +
                  (transient_local ? "TRANSIENT_LOCAL" : "VOLATILE") + " KEEP_ALL";
  for (const auto& p : partitions) s += " partition=" + p;
  return s;
}

ReaderChoice choose_reader_qos(const std::vector<WriterQos>& writers) {
  ReaderChoice c;
  for (const auto& w : writers) {
    if (!w.reliable && c.reliable) {
      c.reliable = false;
      c.notes.push_back("writer " + w.guid + " is BEST_EFFORT: reading best effort (samples it loses are lost)");
    }
    if (w.durability == Durability::volatile_ && c.transient_local) {
      c.transient_local = false;
      c.notes.push_back("writer " + w.guid + " is VOLATILE: reading volatile (no history for late joiners)");
    }
    for (const auto& p : w.partitions) {
      if (std::find(c.partitions.begin(), c.partitions.end(), p) == c.partitions.end()) c.partitions.push_back(p);
    }
  }
  return c;
}

}  // namespace softloop::introspect
