#include "cosim/peers.hpp"

namespace softloop::cosim {

namespace {
bool terminal(ParticipantState s) {
  return s == ParticipantState::stopped || s == ParticipantState::failed || s == ParticipantState::finished;
}
}  // namespace

std::string describe(const PeerEvent& e) {
  const std::string who = e.name + " (" + describe(e.status) + ")";
  switch (e.kind) {
    case PeerEvent::Kind::lost: return who + " lost: its liveliness lease expired (killed or hung)";
    case PeerEvent::Kind::left: return who + " left the domain";
    case PeerEvent::Kind::ended:
      return who + " " + std::string(state_name(e.status.state)) + (e.status.message.empty() ? "" : ": " + e.status.message);
    case PeerEvent::Kind::back:
      return who + " is back" + (e.previous ? ", after " + describe(*e.previous) : "");
    case PeerEvent::Kind::duplicate:
      return "a second " + who + " besides " + (e.previous ? describe(*e.previous) : std::string("?"));
  }
  return who;
}

void Peers::push(PeerEvent::Kind kind, const Status& s, std::optional<Status> previous,
                 std::chrono::steady_clock::time_point now) {
  events_.push_back({kind, s.participant, s, std::move(previous), now});
}

bool Peers::on_status(const Status& s, std::chrono::steady_clock::time_point now) {
  if (self_ && s.participant == self_->participant) {
    if (s.instance == self_->instance || s.instance == 0) return true;
    auto& rivals = others_[s.participant];
    if (terminal(s.state)) {
      rivals.erase(s.instance);
    } else {
      if (!rivals.count(s.instance)) push(PeerEvent::Kind::duplicate, s, *self_, now);
      rivals[s.instance] = s;
    }
    return false;
  }
  const auto it = current_.find(s.participant);
  if (it == current_.end() || s.instance == it->second.instance || s.instance == 0 || it->second.instance == 0) {
    const bool was_down = down_.count(s.participant) != 0;
    std::optional<Status> before;
    if (it != current_.end()) before = it->second;
    current_[s.participant] = s;
    if (terminal(s.state)) {
      if (!was_down) {
        push(PeerEvent::Kind::ended, s, std::nullopt, now);
        // a process that finished with the run is not down: it did what it had to
        if (s.state != ParticipantState::finished) down_[s.participant] = describe(events_.back());
      }
    } else if (was_down) {  // the same process again: its liveliness came back (it was hung, not dead)
      down_.erase(s.participant);
      push(PeerEvent::Kind::back, s, before, now);
    }
    return true;
  }
  // another instance of a known name
  Status& cur = it->second;
  if (down_.count(s.participant) || terminal(cur.state)) {
    if (terminal(s.state)) return false;  // a late word of an older process
    Status previous = cur;
    cur = s;
    down_.erase(s.participant);
    others_[s.participant].erase(s.instance);
    push(PeerEvent::Kind::back, s, std::move(previous), now);
    return true;
  }
  auto& dups = others_[s.participant];
  if (terminal(s.state)) {
    dups.erase(s.instance);
    return false;
  }
  if (starts_before(s, cur)) {  // the older process is the current one, whichever was seen first
    push(PeerEvent::Kind::duplicate, cur, s, now);
    dups[cur.instance] = cur;
    dups.erase(s.instance);
    cur = s;
    return true;
  }
  if (!dups.count(s.instance)) push(PeerEvent::Kind::duplicate, s, cur, now);
  dups[s.instance] = s;
  return false;
}

void Peers::on_lost(const Transport::PeerLost& p, std::chrono::steady_clock::time_point now) {
  if (auto o = others_.find(p.participant); o != others_.end()) o->second.erase(p.instance);
  const auto it = current_.find(p.participant);
  if (it == current_.end() || it->second.instance != p.instance || down_.count(p.participant)) return;
  if (terminal(it->second.state)) return;  // it said goodbye already
  push(p.left ? PeerEvent::Kind::left : PeerEvent::Kind::lost, it->second, std::nullopt, now);
  down_[p.participant] = describe(events_.back());
}

std::vector<PeerEvent> Peers::take_events() {
  std::vector<PeerEvent> out;
  out.swap(events_);
  return out;
}

std::optional<std::string> Peers::refusal() const {
  if (!self_) return std::nullopt;
  const auto it = others_.find(self_->participant);
  if (it == others_.end()) return std::nullopt;
  for (const auto& [instance, s] : it->second) {
    if (starts_before(s, *self_)) {
      return "another " + self_->participant + " for robot " + self_->robot_id + " is already running (" + describe(s) +
             "); this one (" + describe(*self_) + ") refuses to join: give each participant its own --name, each robot its own --robot-id";
    }
  }
  return std::nullopt;
}

std::vector<Status> Peers::younger_rivals() const {
  std::vector<Status> out;
  if (!self_) return out;
  const auto it = others_.find(self_->participant);
  if (it == others_.end()) return out;
  for (const auto& [instance, s] : it->second) {
    if (!starts_before(s, *self_)) out.push_back(s);
  }
  return out;
}

}  // namespace softloop::cosim
