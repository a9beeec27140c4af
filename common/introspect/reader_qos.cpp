#include "introspect/reader_qos.hpp"

#include <algorithm>
#include <string>

#include "dds/robot_filter.hpp"

namespace softloop::introspect {

std::string ReaderChoice::text() const {
  std::string s = std::string(reliable ? "RELIABLE" : "BEST_EFFORT") + " " +
                  (transient_local ? "TRANSIENT_LOCAL" : "VOLATILE") + " KEEP_ALL";
  for (const auto& p : partitions) s += " partition=" + p;
  return s;
}

namespace {

// `role`: "writer X is" (what it offers) or "reader X requests" (what it asks for)
ReaderChoice weakest(const std::vector<WriterQos>& endpoints, const std::string& role, const std::string& verb) {
  ReaderChoice c;
  for (const auto& w : endpoints) {
    if (!w.reliable && c.reliable) {
      c.reliable = false;
      c.notes.push_back(role + " " + w.guid + " " + verb + " BEST_EFFORT: reading best effort (samples it loses are lost)");
    }
    if (w.durability == Durability::volatile_ && c.transient_local) {
      c.transient_local = false;
      c.notes.push_back(role + " " + w.guid + " " + verb + " VOLATILE: reading volatile (no history for late joiners)");
    }
    for (const auto& p : w.partitions) {
      if (std::find(c.partitions.begin(), c.partitions.end(), p) == c.partitions.end()) c.partitions.push_back(p);
    }
  }
  if (!c.partitions.empty() &&
      std::find(c.partitions.begin(), c.partitions.end(), dds::kEveryRobot) == c.partitions.end()) {
    c.partitions.push_back(dds::kEveryRobot);
  }
  return c;
}

}  // namespace

ReaderChoice choose_reader_qos(const std::vector<WriterQos>& writers) { return weakest(writers, "writer", "is"); }

ReaderChoice choose_reader_qos_from_readers(const std::vector<WriterQos>& readers) {
  ReaderChoice c = weakest(readers, "reader", "requests");
  c.notes.insert(c.notes.begin(), "no writer yet: QoS from what the topic's " + std::to_string(readers.size()) +
                                      " reader(s) request, subscribed before the first sample");
  return c;
}

ReaderChoice live_only(ReaderChoice matched) {
  if (matched.reliable || matched.transient_local) {
    matched.notes.push_back("measuring the live stream: reading BEST_EFFORT VOLATILE instead of " + matched.text() +
                            " (--reliable reads every sample)");
  }
  matched.reliable = false;
  matched.transient_local = false;
  return matched;
}

}  // namespace softloop::introspect
