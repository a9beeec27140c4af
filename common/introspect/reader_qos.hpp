#pragma once
// The QoS of an introspecting reader, chosen from the QoS its topic's writers announce in discovery, so that it
// matches every writer and misses nothing it could get (pure: tested without DDS).
//   reliability: RELIABLE when every writer is reliable; one best-effort writer makes it BEST_EFFORT (a reliable
//     reader never matches a best-effort writer);
//   durability: TRANSIENT_LOCAL when every writer is at least transient local (late joiners get the history),
//     otherwise VOLATILE (a transient-local reader never matches a volatile writer);
//   partitions: every partition a writer publishes in;
//   history: KEEP_ALL (history is not announced in discovery; keep-all never drops a sample the reader has not
//     taken; the recorder and the statistics take every sample).
// Each downgrade is explained in `notes`, naming the writer.

#include <string>
#include <vector>

namespace softloop::introspect {

enum class Durability { volatile_ = 0, transient_local = 1, transient = 2, persistent = 3 };

struct WriterQos {
  std::string guid;
  bool reliable = true;
  Durability durability = Durability::volatile_;
  std::vector<std::string> partitions;
};

struct ReaderChoice {
  bool reliable = true;
  bool transient_local = true;
  std::vector<std::string> partitions;
  std::vector<std::string> notes;
  std::string text() const;  // "RELIABLE TRANSIENT_LOCAL KEEP_ALL"
};

ReaderChoice choose_reader_qos(const std::vector<WriterQos>& writers);

}  // namespace softloop::introspect
