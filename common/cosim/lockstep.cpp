#include "cosim/lockstep.hpp"

#include <algorithm>

namespace softloop::cosim {

namespace {
bool has_ack(const AckTable& acks, const std::string& name, std::uint64_t step) {
  const auto it = acks.find(name);
  return it != acks.end() && it->second.step >= step;
}
}  // namespace

TopicMask shared_outputs(const std::vector<RosterEntry>& roster) {
  TopicMask once = 0;
  TopicMask twice = 0;
  for (const RosterEntry& q : roster) {
    twice |= once & q.outputs;
    once |= q.outputs;
  }
  return twice;
}

bool is_upstream(const RosterEntry& q, std::int16_t stage, TopicMask inputs, TopicMask outputs, TopicMask shared) {
  return q.stage < stage && ((q.outputs & inputs) != 0 || (q.inputs & outputs & shared) != 0);
}

TopicCounts required_counts(const Clock& clock, const AckTable& acks, std::int16_t stage, TopicMask inputs,
                                  TopicMask outputs) {
  TopicCounts required{};
  required[static_cast<std::size_t>(DataTopic::robot_state)] = clock.state_count;
  const TopicMask shared = shared_outputs(clock.roster);
  for (const RosterEntry& q : clock.roster) {
    const TopicCounts* c = &q.counts;
    if (is_upstream(q, stage, inputs, outputs, shared)) {
      const auto it = acks.find(q.name);
      if (it != acks.end() && it->second.step == clock.step) c = &it->second.counts;
    }
    for (std::size_t x = 0; x < kDataTopicCount; ++x) required[x] += (*c)[x];
  }
  return required;
}

std::vector<std::string> missing_acks(const Clock& clock, const AckTable& acks, std::int16_t stage, TopicMask inputs,
                                  TopicMask outputs) {
  std::vector<std::string> missing;
  const TopicMask shared = shared_outputs(clock.roster);
  for (const RosterEntry& q : clock.roster) {
    if (is_upstream(q, stage, inputs, outputs, shared) && !has_ack(acks, q.name, clock.step)) missing.push_back(q.name);
  }
  return missing;
}

std::vector<std::string> missing_acks(const Clock& clock, const AckTable& acks) {
  std::vector<std::string> missing;
  for (const RosterEntry& q : clock.roster) {
    if (!has_ack(acks, q.name, clock.step)) missing.push_back(q.name);
  }
  return missing;
}

const RosterEntry* find_in_roster(const Clock& clock, const std::string& name) {
  for (const RosterEntry& q : clock.roster) {
    if (q.name == name) return &q;
  }
  return nullptr;
}

TopicCounts acked_counts(const std::vector<RosterEntry>& roster, const AckTable& acks, std::uint64_t step) {
  TopicCounts sum{};
  for (const RosterEntry& q : roster) {
    const auto it = acks.find(q.name);
    if (it == acks.end() || it->second.step != step) continue;
    for (std::size_t x = 0; x < kDataTopicCount; ++x) sum[x] += it->second.counts[x];
  }
  return sum;
}

// depth(p) = 1 + max over upstream q of depth(q) (1: the Clock); hops = max depth + 1 (the last StepAck)
int critical_path_hops(const std::vector<RosterEntry>& roster) {
  std::vector<int> depth(roster.size(), 1);  // roster is sorted by stage: upstream entries come first
  int deepest = 0;
  const TopicMask shared = shared_outputs(roster);
  for (std::size_t p = 0; p < roster.size(); ++p) {
    for (std::size_t q = 0; q < p; ++q) {
      if (is_upstream(roster[q], roster[p].stage, roster[p].inputs, roster[p].outputs, shared)) {
        depth[p] = std::max(depth[p], depth[q] + 1);
      }
    }
    deepest = std::max(deepest, depth[p]);
  }
  return roster.empty() ? 0 : deepest + 1;
}

std::string describe_roster(const std::vector<RosterEntry>& roster) {
  std::string s;
  for (const RosterEntry& q : roster) {
    if (!s.empty()) s += ", ";
    s += q.name + " (stage " + std::to_string(q.stage) + ")";
  }
  return s.empty() ? "nobody" : s;
}

}  // namespace softloop::cosim
