#pragma once
// The recording file: SQLite 3 in WAL mode, a rosbag2-like schema (no DDS here):
//   metadata(key, value)                              format version, start/end times, the recorder's command
//   topics(id, name, type_name, type_description, qos, serialization_format)
//       type_description: the discovered type as JSON (introspect::TypeDescription), qos: the recorder's reader QoS
//   messages(id, topic_id, robot_id, writer_guid, sequence_number, source_timestamp, reception_timestamp,
//            sim_time, data)
//       timestamps [ns] since the Unix epoch; sim_time [ns] of simulation time when the message has one (NULL
//       otherwise); data: the serialized sample exactly as received (CDR with its encapsulation header)
//   gaps(id, topic_id, writer_guid, first_missing, last_missing, reception_timestamp)
// Samples are written in transactions (begin() ... commit()); a process killed between them loses only the open
// transaction: SQLite's WAL keeps every committed one. Errors throw std::runtime_error "FILE: what: sqlite's
// message".

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace softloop::record {

struct TopicRow {
  std::int64_t id = 0;
  std::string name;
  std::string type_name;
  std::string type_description;  // JSON
  std::string qos;
};

struct MessageRow {
  std::int64_t topic_id = 0;
  std::string robot_id;          // "" stored as NULL
  std::string writer_guid;
  std::int64_t sequence_number = 0;
  std::int64_t source_timestamp = 0;     // [ns]
  std::int64_t reception_timestamp = 0;  // [ns]
  std::optional<std::int64_t> sim_time;  // [ns]
  std::vector<std::uint8_t> data;
};

struct GapRow {
  std::int64_t topic_id = 0;
  std::string writer_guid;
  std::int64_t first_missing = 0, last_missing = 0;
  std::int64_t reception_timestamp = 0;  // [ns] when it was noticed
};

struct TopicCount {
  std::string name;
  std::int64_t messages = 0;
  std::int64_t bytes = 0;
  std::int64_t writers = 0;
  std::int64_t first_reception = 0, last_reception = 0;  // [ns]
};

class Store {
 public:
  enum class Mode { create, read };
  // create: a new file (an existing one is refused); read: an existing recording, read only.
  Store(const std::string& path, Mode mode);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::string& path() const { return path_; }

  void set_metadata(const std::string& key, const std::string& value);
  std::optional<std::string> metadata(const std::string& key) const;

  std::int64_t add_topic(const TopicRow& topic);  // returns its id
  void begin();
  void add(const MessageRow& message);
  void add(const GapRow& gap);
  void commit();

  std::vector<TopicRow> topics() const;
  std::optional<TopicRow> topic(const std::string& name) const;
  std::vector<TopicCount> counts() const;
  std::vector<GapRow> gaps() const;
  // Every message of `topic_id` in recording order.
  void for_each(std::int64_t topic_id, const std::function<void(const MessageRow&)>& f) const;
  // Every message of the topics `topic_ids` in recording order (all topics interleaved as received).
  void for_each(const std::vector<std::int64_t>& topic_ids, const std::function<void(const MessageRow&)>& f) const;

 private:
  void open_as(Mode mode);  // the constructor's work once the file is open: schema (create) or format check (read)
  void exec(const std::string& sql) const;
  [[noreturn]] void fail(const std::string& what) const;
  sqlite3_stmt* prepare(const std::string& sql) const;

  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_message_ = nullptr;
  sqlite3_stmt* insert_gap_ = nullptr;
  bool in_transaction_ = false;
};

}  // namespace softloop::record
