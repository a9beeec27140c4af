#include "record/recorder.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <set>
#include <thread>

#include "app/atomic_file.hpp"
#include "introspect/observer.hpp"
#include "introspect/sample_decoder.hpp"
#include "introspect/type_description.hpp"
#include "record/gaps.hpp"
#include "record/store.hpp"

namespace softloop::record {

namespace {

using SteadyClock = std::chrono::steady_clock;

std::int64_t unix_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct Topic {
  std::int64_t id = 0;
  std::unique_ptr<introspect::SampleDecoder> decoder;
};

// `path` exists for this object's lifetime (nothing when empty): written whole, then renamed into place
// (app/atomic_file.hpp), so that its existence is the signal.
class ReadyFile {
 public:
  explicit ReadyFile(std::string path) : path_(std::move(path)) {
    if (!path_.empty()) app::write_file_atomically(path_, "recording " + std::to_string(getpid()) + "\n");
  }
  ~ReadyFile() {
    std::error_code e;
    if (!path_.empty()) std::filesystem::remove(path_, e);
  }
  ReadyFile(const ReadyFile&) = delete;
  ReadyFile& operator=(const ReadyFile&) = delete;

 private:
  std::string path_;
};

}  // namespace

bool topic_matches(const std::vector<std::string>& filters, const std::string& topic) {
  if (filters.empty()) return true;
  return std::any_of(filters.begin(), filters.end(),
                     [&](const std::string& f) { return f == topic || (f.find('/') == std::string::npos && "softloop/" + f == topic); });
}

introspect::RecordSummary record(const RecorderOptions& o, const std::function<bool()>& stop_requested, std::ostream* log) {
  Store store(o.out, Store::Mode::create);
  store.set_metadata("command", o.command);
  store.set_metadata("domain", std::to_string(o.domain_id));
  store.set_metadata("start_ns", std::to_string(unix_ns()));

  std::mutex queue_mutex;
  std::vector<introspect::Received> queue, batch;
  introspect::Observer observer(o.domain_id, "softloop-record", o.security_dir);
  const ReadyFile ready(o.ready_file);
  std::map<std::string, Topic> topics;
  std::set<std::string> refused;
  GapDetector gaps;
  std::int64_t transactions = 0;
  const auto t0 = SteadyClock::now();
  auto last_commit = t0;

  bool open = false;  // a transaction holds samples not committed yet
  auto drain = [&](bool all) {
    {
      std::lock_guard lock(queue_mutex);
      batch.swap(queue);
    }
    if (!batch.empty()) {
      store.begin();
      open = true;
    }
    for (auto& r : batch) {
      Topic& t = topics.at(*r.topic);
      MessageRow m;
      m.topic_id = t.id;
      t.decoder->index(r.bytes, m.robot_id, m.sim_time);
      m.writer_guid = *r.writer_guid;
      m.sequence_number = r.sequence;
      m.source_timestamp = r.source_ns;
      m.reception_timestamp = r.reception_ns;
      m.data = std::move(r.bytes);
      if (const auto gap = gaps.observe(m.writer_guid, m.sequence_number)) {
        store.add(GapRow{t.id, gap->writer_guid, gap->first_missing, gap->last_missing, m.reception_timestamp});
        if (log) *log << "gap: " << *r.topic << " writer " << gap->writer_guid << " lost " << gap->count()
                      << " samples (sequence numbers " << gap->first_missing << ".." << gap->last_missing << ")" << std::endl;
      }
      store.add(m);
    }
    batch.clear();
    const auto now = SteadyClock::now();
    if (open && (all || now - last_commit >= o.commit_period)) {
      store.commit();
      ++transactions;
      open = false;
    }
    if (all || now - last_commit >= o.commit_period) last_commit = now;
  };

  while (!stop_requested()) {
    if (o.duration_s > 0 && std::chrono::duration<double>(SteadyClock::now() - t0).count() >= o.duration_s) break;
    for (const auto& e : observer.endpoints()) {
      // a reader's topic too: subscribed before its writer exists, nothing a short-lived writer sends is missed
      if (topics.count(e.topic) || refused.count(e.topic) || !topic_matches(o.topics, e.topic)) continue;
      std::optional<introspect::Subscription> s;
      try {
        s = observer.subscribe(e.topic, [&queue_mutex, &queue](introspect::Received&& r) {
          std::lock_guard lock(queue_mutex);
          queue.push_back(std::move(r));
        });
      } catch (const std::exception& ex) {
        refused.insert(e.topic);
        if (log) *log << "not recorded: " << ex.what() << std::endl;
        continue;
      }
      if (!s) continue;  // its type is not known yet
      Topic t;
      t.id = store.add_topic({0, s->topic, s->type_name, introspect::to_json(s->type), s->qos.text()});
      t.decoder = std::make_unique<introspect::SampleDecoder>(s->type);
      topics.emplace(s->topic, std::move(t));
      if (log) {
        *log << "recording " << s->topic << " (" << s->type_name << ", " << s->qos.text() << "), "
             << std::chrono::duration_cast<std::chrono::milliseconds>(SteadyClock::now() - t0).count()
             << " ms after the start" << std::endl;
        for (const auto& n : s->qos.notes) *log << "  " << n << std::endl;
      }
    }
    // Sample callbacks only touch the queue; a topic's entry exists before its reader delivers.
    std::size_t pending = 0;
    {
      std::lock_guard lock(queue_mutex);
      pending = queue.size();
    }
    if (pending >= o.commit_max || SteadyClock::now() - last_commit >= o.commit_period) drain(false);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // Asked to stop, often just after the writers left: what already reached this host (in the sockets, in the
  // receive threads) is taken too, until nothing has arrived for kQuiet, for at most kDrainLimit (the queue
  // only grows until the last drain below, so its size tells).
  {
    constexpr auto kQuiet = std::chrono::milliseconds(50);
    constexpr auto kDrainLimit = std::chrono::seconds(1);
    const auto give_up = SteadyClock::now() + kDrainLimit;
    auto quiet_since = SteadyClock::now();
    std::size_t seen = 0;
    {
      std::lock_guard lock(queue_mutex);
      seen = queue.size();
    }
    while (SteadyClock::now() < give_up && SteadyClock::now() - quiet_since < kQuiet) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      std::lock_guard lock(queue_mutex);
      if (queue.size() != seen) {
        seen = queue.size();
        quiet_since = SteadyClock::now();
      }
    }
  }
  const double seconds = std::chrono::duration<double>(SteadyClock::now() - t0).count();
  if (observer.incompatible_qos() > 0 && log) {
    *log << observer.incompatible_qos() << " incompatible-QoS events: a writer's QoS does not allow this reader" << std::endl;
  }
  observer.close();  // no callback after this: what was delivered is in the queue
  drain(true);
  store.set_metadata("end_ns", std::to_string(unix_ns()));

  introspect::RecordSummary summary;
  summary.set_file(o.out);
  for (const auto& c : store.counts()) {
    (*summary.mutable_messages())[c.name] = c.messages;
    summary.set_total_messages(summary.total_messages() + c.messages);
    summary.set_bytes(summary.bytes() + c.bytes);
  }
  summary.set_gaps(static_cast<std::int64_t>(gaps.gaps()));
  summary.set_lost(static_cast<std::int64_t>(gaps.lost()));
  summary.set_seconds(seconds);
  summary.set_transactions(transactions);
  summary.set_writers(static_cast<std::int64_t>(gaps.writers()));
  return summary;
}

introspect::RecordSummary summarize(const std::string& file) {
  Store store(file, Store::Mode::read);
  introspect::RecordSummary summary;
  summary.set_file(file);
  std::int64_t first = 0, last = 0, writers = 0;
  for (const auto& c : store.counts()) {
    (*summary.mutable_messages())[c.name] = c.messages;
    summary.set_total_messages(summary.total_messages() + c.messages);
    summary.set_bytes(summary.bytes() + c.bytes);
    writers += c.writers;
    if (c.messages > 0) {
      first = first == 0 ? c.first_reception : std::min(first, c.first_reception);
      last = std::max(last, c.last_reception);
    }
  }
  for (const auto& g : store.gaps()) {
    summary.set_gaps(summary.gaps() + 1);
    summary.set_lost(summary.lost() + g.last_missing - g.first_missing + 1);
  }
  summary.set_seconds(static_cast<double>(last - first) * 1e-9);
  summary.set_writers(writers);
  return summary;
}

}  // namespace softloop::record
