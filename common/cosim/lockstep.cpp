#include "cosim/lockstep.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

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

OutputCadence output_cadence(CadenceKind kind, const RateGrid& grid, SimTime latency_ns) {
  return {kind, grid.numerator(), grid.denominator(), latency_ns};
}

std::optional<std::string> cadence_problem(const OutputCadence& c) {
  if (c.kind == CadenceKind::none) return std::nullopt;
  if (c.kind != CadenceKind::every_instant && c.kind != CadenceKind::newest_per_step) {
    return "kind " + std::to_string(static_cast<int>(c.kind)) + ", not a CadenceKind";
  }
  if (c.rate_numerator <= 0) return "rate_numerator " + std::to_string(c.rate_numerator) + ", must be > 0";
  if (c.rate_denominator <= 0) return "rate_denominator " + std::to_string(c.rate_denominator) + ", must be > 0";
  if (c.rate_denominator > kNanosecondsPerSecond) {
    return "rate_denominator " + std::to_string(c.rate_denominator) + ", must be <= 1e9";
  }
  if (c.rate_numerator / c.rate_denominator > kNanosecondsPerSecond ||
      (c.rate_numerator / c.rate_denominator == kNanosecondsPerSecond && c.rate_numerator % c.rate_denominator != 0)) {
    return "rate " + std::to_string(c.rate_numerator) + "/" + std::to_string(c.rate_denominator) + " Hz, must be <= 1e9 Hz";
  }
  if (c.latency_ns < 0) return "latency_ns " + std::to_string(c.latency_ns) + ", must be >= 0";
  return std::nullopt;
}

std::uint64_t declared_count(const OutputCadence& c, SimTime h, std::uint64_t k) {
  __extension__ typedef __int128 int128;  // exact products of steps, ns and rates
  if (!c.declared() || cadence_problem(c) || h <= 0) return 0;  // (a Clock from outside may carry anything)
  const RateGrid grid(c.rate_numerator, c.rate_denominator);
  const int128 t_k = static_cast<int128>(std::min<std::uint64_t>(k, INT64_MAX)) * h;
  // instants t_n <= x are published by step k
  const SimTime x = static_cast<SimTime>(std::min<int128>(t_k - c.latency_ns, INT64_MAX - 1));
  if (x < 0) return 0;
  // the period 1e9 den / num [ns] is below h: every step holds an instant, and the newest decides
  const bool every_step = c.kind == CadenceKind::newest_per_step &&
                          static_cast<int128>(kNanosecondsPerSecond) * c.rate_denominator <
                              static_cast<int128>(h) * c.rate_numerator;
  const std::int64_t after = grid.first_at_or_after(x + 1);  // the first instant > x
  if (!every_step) return static_cast<std::uint64_t>(after);
  // steps j with d_j <= x: those with t_j < t_after (d_j is the newest instant <= t_j)
  const int128 t_after = grid.time_of(after);
  return static_cast<std::uint64_t>((t_after + h - 1) / h);
}

TopicCounts declared_counts(const RosterEntry& q, SimTime h, std::uint64_t k) {
  TopicCounts c{};
  const std::uint64_t n = declared_count(q.cadence, h, k);
  for (std::size_t x = 0; x < kDataTopicCount; ++x) {
    if ((q.outputs & mask_of(static_cast<DataTopic>(x))) != 0) c[x] = n;
  }
  return c;
}

bool needs_ack(const RosterEntry& q, std::int16_t stage, TopicMask inputs, TopicMask outputs, TopicMask shared) {
  if (!is_upstream(q, stage, inputs, outputs, shared)) return false;
  return !q.cadence.declared() || (q.inputs & outputs & shared) != 0;
}

namespace {
// step_source without copying a name (the physics asks at every wake): the kind, and the upstream for upstream_acks.
std::pair<StepSource::Kind, const RosterEntry*> step_source_of(const Clock& first, const RosterEntry& p) {
  const std::pair<StepSource::Kind, const RosterEntry*> clocks{StepSource::Kind::clocks, nullptr};
  if (!first.lockstep || first.step_ns <= 0) return clocks;
  const TopicMask shared = shared_outputs(first.roster);
  const bool counted = std::ranges::all_of(first.roster, [&](const RosterEntry& q) {
    return &q == &p || (q.outputs & p.inputs) == 0 || q.cadence.declared() ||
           is_upstream(q, p.stage, p.inputs, p.outputs, shared);
  });
  if (!counted) return clocks;
  if (first.state_at_every_step && (p.inputs & mask_of(DataTopic::robot_state)) != 0) {
    return {StepSource::Kind::states, nullptr};
  }
  for (const RosterEntry& q : first.roster) {
    if (&q != &p && needs_ack(q, p.stage, p.inputs, p.outputs, shared)) return {StepSource::Kind::upstream_acks, &q};
  }
  return clocks;
}
}  // namespace

StepSource step_source(const Clock& first, const std::string& name) {
  const RosterEntry* p = find_in_roster(first, name);
  if (!p) return {};
  const auto [kind, upstream] = step_source_of(first, *p);
  return {kind, upstream ? upstream->name : ""};
}

namespace {
// Whether a declared participant publishes a sample in step k: its declared count grows there.
bool publishes_in(const OutputCadence& c, SimTime h, std::uint64_t k) {
  return declared_count(c, h, k) > (k == 0 ? 0 : declared_count(c, h, k - 1));
}

// Whether a declared participant publishes a sample in every step from k on: its period is at most h (every step
// holds an instant) and t_k >= L (the instants' samples are due from then on).
bool publishes_from(const OutputCadence& c, SimTime h, std::uint64_t k) {
  __extension__ typedef __int128 int128;
  if (!c.declared() || cadence_problem(c) || h <= 0) return false;
  return static_cast<int128>(kNanosecondsPerSecond) * c.rate_denominator <= static_cast<int128>(h) * c.rate_numerator &&
         static_cast<int128>(k) * h >= c.latency_ns;
}

// Whether a participant downstream of q reads one of its outputs (waits for it, acts after it).
bool read_downstream(const std::vector<RosterEntry>& roster, const RosterEntry& q, TopicMask shared) {
  return std::ranges::any_of(roster, [&](const RosterEntry& r) {
    return &r != &q && (q.outputs & r.inputs) != 0 && is_upstream(q, r.stage, r.inputs, r.outputs, shared);
  });
}

// Rule 6: an undeclared q that takes its steps from the data, publishes no TendonCommand and whose outputs only
// downstream readers read (through its StepAcks), one at least. The physics needs nothing of it.
bool unheard(const Clock& clock, const RosterEntry& q, TopicMask shared) {
  if (q.cadence.declared() || (q.outputs & mask_of(DataTopic::tendon_command)) != 0) return false;
  if (step_source_of(clock, q).first == StepSource::Kind::clocks) return false;
  const bool all_downstream = std::ranges::all_of(clock.roster, [&](const RosterEntry& r) {
    return &r == &q || (q.outputs & r.inputs) == 0 || is_upstream(q, r.stage, r.inputs, r.outputs, shared);
  });
  return all_downstream && read_downstream(clock.roster, q, shared);
}

// The physics knows that roster[i] has ended step k once it has its StepAck(k) or roster[i] is covered at k
// (rule 5): it publishes in step k, and the physics counts that sample (TendonCommand) or a participant downstream
// of it waits for it (reads it, acts after it); or (rule 6) the physics needs nothing of it. The physics knows
// when that downstream one ended step k in turn: by its StepAck, or because it is covered itself.
bool covered(const Clock& clock, std::size_t i, TopicMask shared, std::uint64_t k) {
  const RosterEntry& q = clock.roster[i];
  if (unheard(clock, q, shared)) return true;
  if (!q.cadence.declared() || !publishes_in(q.cadence, clock.step_ns, k)) return false;
  if ((q.outputs & mask_of(DataTopic::tendon_command)) != 0) return true;
  return read_downstream(clock.roster, q, shared);
}
}  // namespace

bool ack_in_setpoints(const Clock& first, const std::string& name) {
  const RosterEntry* q = find_in_roster(first, name);
  constexpr TopicMask kSetpoint = mask_of(DataTopic::setpoint);
  if (!q || q->outputs != kSetpoint) return false;
  const TopicMask shared = shared_outputs(first.roster);
  if ((shared & kSetpoint) != 0 || !unheard(first, *q, shared)) return false;
  return std::ranges::all_of(first.roster, [&](const RosterEntry& p) {
    return &p == q || !needs_ack(*q, p.stage, p.inputs, p.outputs, shared) || (p.inputs & kSetpoint) != 0;
  });
}

bool master_needs_ack(const Clock& clock, std::size_t i) {
  return !covered(clock, i, shared_outputs(clock.roster), clock.step);
}

bool acks_needed(const Clock& clock, std::size_t i) {
  if (master_needs_ack(clock, i)) return true;
  const TopicMask shared = shared_outputs(clock.roster);
  return std::ranges::any_of(clock.roster, [&](const RosterEntry& p) {
    return needs_ack(clock.roster[i], p.stage, p.inputs, p.outputs, shared);
  });
}

bool master_needs_no_more_acks(const Clock& clock) {
  const TopicMask shared = shared_outputs(clock.roster);
  return std::ranges::all_of(clock.roster, [&](const RosterEntry& q) {
    if (unheard(clock, q, shared)) return true;
    if (!publishes_from(q.cadence, clock.step_ns, clock.step)) return false;
    return (q.outputs & mask_of(DataTopic::tendon_command)) != 0 || read_downstream(clock.roster, q, shared);
  });
}

TopicCounts required_counts(const Clock& clock, const AckTable& acks, std::int16_t stage, TopicMask inputs,
                                  TopicMask outputs) {
  TopicCounts required{};
  required[static_cast<std::size_t>(DataTopic::robot_state)] = clock.state_count;
  const TopicMask shared = shared_outputs(clock.roster);
  for (const RosterEntry& q : clock.roster) {
    TopicCounts c = q.counts;
    if (is_upstream(q, stage, inputs, outputs, shared)) {
      if (q.cadence.declared()) {
        c = declared_counts(q, clock.step_ns, clock.step);  // rule 5
      } else if (const auto it = acks.find(q.name); it != acks.end() && it->second.step == clock.step) {
        c = it->second.counts;
      }
    }
    for (std::size_t x = 0; x < kDataTopicCount; ++x) required[x] += c[x];
  }
  return required;
}

std::vector<std::string> missing_acks(const Clock& clock, const AckTable& acks, std::int16_t stage, TopicMask inputs,
                                  TopicMask outputs) {
  std::vector<std::string> missing;
  const TopicMask shared = shared_outputs(clock.roster);
  for (const RosterEntry& q : clock.roster) {
    if (needs_ack(q, stage, inputs, outputs, shared) && !has_ack(acks, q.name, clock.step)) missing.push_back(q.name);
  }
  return missing;
}

std::vector<std::string> missing_acks(const Clock& clock, const AckTable& acks) {
  std::vector<std::string> missing;
  for (std::size_t i = 0; i < clock.roster.size(); ++i) {
    const RosterEntry& q = clock.roster[i];
    if (!has_ack(acks, q.name, clock.step) && master_needs_ack(clock, i)) {
      missing.push_back(q.name);
    }
  }
  return missing;
}

const RosterEntry* find_in_roster(const Clock& clock, const std::string& name) {
  for (const RosterEntry& q : clock.roster) {
    if (q.name == name) return &q;
  }
  return nullptr;
}

namespace {
// q's counts at the end of step k (rules 3, 5, 6): declared, else its StepAck(k)'s, else (or unheard) zero.
TopicCounts counts_at(const Clock& clock, const RosterEntry& q, const AckTable& acks, TopicMask shared) {
  if (q.cadence.declared()) return declared_counts(q, clock.step_ns, clock.step);
  if (unheard(clock, q, shared)) return {};  // the same whether its StepAck came or not: every run alike
  if (const auto it = acks.find(q.name); it != acks.end() && it->second.step == clock.step) return it->second.counts;
  return {};
}
}  // namespace

std::vector<TopicCounts> step_counts(const Clock& clock, const AckTable& acks) {
  const TopicMask shared = shared_outputs(clock.roster);
  std::vector<TopicCounts> counts;
  counts.reserve(clock.roster.size());
  for (const RosterEntry& q : clock.roster) counts.push_back(counts_at(clock, q, acks, shared));
  return counts;
}

// No allocation: the physics evaluates it at every wake while it waits for a step.
TopicCounts step_totals(const Clock& clock, const AckTable& acks) {
  const TopicMask shared = shared_outputs(clock.roster);
  TopicCounts sum{};
  for (const RosterEntry& q : clock.roster) {
    const TopicCounts c = counts_at(clock, q, acks, shared);
    for (std::size_t x = 0; x < kDataTopicCount; ++x) sum[x] += c[x];
  }
  return sum;
}

// t_n = floor(n 1e9 den / num) = k h for n = k h num / (1e9 den): an integer for every k iff 1e9 den divides h num
bool state_grid_holds_steps(const RateGrid& state_grid, SimTime h) {
  __extension__ typedef __int128 int128;
  if (h <= 0) return false;
  const int128 period_scaled = static_cast<int128>(kNanosecondsPerSecond) * state_grid.denominator();
  return static_cast<int128>(h) * state_grid.numerator() % period_scaled == 0;
}

SimTime step_time(std::uint64_t k, SimTime h) {
  __extension__ typedef __int128 int128;
  return static_cast<SimTime>(std::clamp<int128>(static_cast<int128>(k) * h, INT64_MIN, INT64_MAX));
}

Clock clock_at(const Clock& first, std::uint64_t k, std::uint64_t state_count) {
  Clock c = first;
  c.step = k;
  c.sim_time_ns = step_time(k, first.step_ns);
  c.end_of_run = false;
  c.state_count = state_count;
  for (RosterEntry& q : c.roster) {
    if (q.cadence.declared()) q.counts = k == 0 ? TopicCounts{} : declared_counts(q, first.step_ns, k - 1);
  }
  return c;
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
