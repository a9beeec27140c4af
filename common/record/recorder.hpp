#pragma once
// softloop-record's loop: discovers the domain's topics (introspect::Observer), subscribes to every chosen one as
// soon as a writer and its type are known (reliable keep-all when the writers allow it), and stores every sample
// with its writer GUID, sequence number and timestamps in the Store, in transactions of at most `commit_period`
// or `commit_max` samples. Gaps in a writer's sequence numbers are stored and counted (record/gaps.hpp). On stop
// (stop_requested(), or `duration_s`) it first takes what is still arriving (until nothing has for 50 ms, at most
// 1 s: a stop often comes just after the writers left), then deletes the readers and commits what they delivered:
// a recording stopped by SIGINT/SIGTERM is complete up to that moment. `ready_file`, when given, exists while
// the recorder's participant is on the domain (written once it is, removed when recording ends), so that whoever
// starts the recorder can start the writers only after it: their discovery then finds it at once.

#include <chrono>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <proto/introspect.pb.h>

namespace softloop::record {

struct RecorderOptions {
  int domain_id = 0;
  std::string out;                               // the .db file (must not exist)
  std::vector<std::string> topics;               // empty: every topic; a name without '/' also matches "softloop/NAME"
  double duration_s = 0.0;                       // [s] wall time; 0: until stopped
  std::chrono::milliseconds commit_period{100};  // longest time a received sample waits for its transaction
  std::size_t commit_max = 20000;                // most samples in one transaction
  std::string command;                           // stored in metadata
  std::string security_dir;                      // DDS Security identity folder; empty: unsecured
  std::string ready_file;                        // written once recording, removed at the end; empty: none
};

// `log`: one line per subscribed topic and per gap (nullptr: quiet). Throws std::runtime_error on a store or
// DDS failure.
introspect::RecordSummary record(const RecorderOptions& options, const std::function<bool()>& stop_requested,
                                 std::ostream* log);

// The summary of an existing recording (softloop-record info).
introspect::RecordSummary summarize(const std::string& file);

bool topic_matches(const std::vector<std::string>& filters, const std::string& topic);

}  // namespace softloop::record
