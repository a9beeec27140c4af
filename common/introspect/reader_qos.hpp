#pragma once
// The QoS of an introspecting reader, chosen from the QoS its topic's writers announce in discovery, so that it
// matches every writer and misses nothing it could get (pure: tested without DDS).
//   reliability: RELIABLE when every writer is reliable; one best-effort writer makes it BEST_EFFORT (a reliable
//     reader never matches a best-effort writer);
//   durability: TRANSIENT_LOCAL when every writer is at least transient local (late joiners get the history),
//     otherwise VOLATILE (a transient-local reader never matches a volatile writer);
//   partitions: every partition a writer publishes in, and then "*" too (dds::kEveryRobot), so that the writers that come later in
//     other partitions match as well (softloop puts each robot in its own, dds/robot_filter.hpp);
//   history: KEEP_ALL (history is not announced in discovery; keep-all never drops a sample the reader has not
//     taken; the recorder and the statistics take every sample).
// Each downgrade is explained in `notes`, naming the writer.
// Before any writer exists, the topic's readers stand for the writers to come: a reader requesting a QoS
// matches only writers offering at least that, so the weakest request over all readers (the same rule, applied
// to what they request) matches every writer any of them will match, and the introspecting reader is in place
// before the first sample is published.

#include <string>
#include <vector>

namespace softloop::introspect {

enum class Durability { volatile_ = 0, transient_local = 1, transient = 2, persistent = 3 };

struct WriterQos {  // also what a reader requests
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
ReaderChoice choose_reader_qos_from_readers(const std::vector<WriterQos>& readers);  // no writer discovered yet

// The reader of a rate measurement (softloop-topic hz): BEST_EFFORT VOLATILE, whatever the writers offer, with a
// note when that is weaker than `matched`. It measures the stream as it arrives and takes no part in it: no
// acknowledgements and no repairs (a writer never waits for it), no history burst from a transient-local writer
// in its periods, and less than half a reliable reader's CPU (hz_cpu.sh: Fast DDS 2.9 as Debian builds it runs its
// reliable reader's assertions, 8 gettid system calls per sample). What it loses shows as sequence gaps.
ReaderChoice live_only(ReaderChoice matched);

}  // namespace softloop::introspect
