#include "record/store.hpp"

#include <filesystem>
#include <stdexcept>

#include <sqlite3.h>

namespace softloop::record {

namespace {

const char* kSchema = R"sql(
CREATE TABLE metadata(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE topics(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  type_name TEXT NOT NULL,
  type_description TEXT NOT NULL,
  qos TEXT NOT NULL,
  serialization_format TEXT NOT NULL DEFAULT 'cdr');
CREATE TABLE messages(
  id INTEGER PRIMARY KEY,
  topic_id INTEGER NOT NULL REFERENCES topics(id),
  robot_id TEXT,
  writer_guid TEXT NOT NULL,
  sequence_number INTEGER NOT NULL,
  source_timestamp INTEGER NOT NULL,
  reception_timestamp INTEGER NOT NULL,
  sim_time INTEGER,
  data BLOB NOT NULL);
CREATE INDEX messages_by_topic ON messages(topic_id, id);
CREATE TABLE gaps(
  id INTEGER PRIMARY KEY,
  topic_id INTEGER NOT NULL REFERENCES topics(id),
  writer_guid TEXT NOT NULL,
  first_missing INTEGER NOT NULL,
  last_missing INTEGER NOT NULL,
  reception_timestamp INTEGER NOT NULL);
INSERT INTO metadata(key, value) VALUES('format', 'softloop-record 1');
)sql";

struct Statement {
  sqlite3_stmt* s;
  ~Statement() { sqlite3_finalize(s); }
};

std::string text_column(sqlite3_stmt* s, int i) {
  const auto* p = sqlite3_column_text(s, i);
  return p ? reinterpret_cast<const char*>(p) : "";
}

}  // namespace

Store::Store(const std::string& path, Mode mode) : path_(path) {
  if (mode == Mode::create && std::filesystem::exists(path)) {
    throw std::runtime_error(path + ": exists already; a recording never overwrites a file");
  }
  if (mode == Mode::read && !std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  const int flags = mode == Mode::create ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READONLY;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error(path + ": cannot open: " + msg);
  }
  try {
    open_as(mode);
  } catch (...) {  // the destructor does not run for a constructor that throws: close what is open
    sqlite3_finalize(insert_message_);
    sqlite3_finalize(insert_gap_);
    sqlite3_close(db_);
    throw;
  }
}

void Store::open_as(Mode mode) {
  const std::string& path = path_;
  sqlite3_busy_timeout(db_, 2000);
  if (mode == Mode::create) {
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");  // WAL + NORMAL: a committed transaction survives a process crash
    exec(std::string("BEGIN;") + kSchema + "COMMIT;");
    insert_message_ = prepare(
        "INSERT INTO messages(topic_id, robot_id, writer_guid, sequence_number, source_timestamp, "
        "reception_timestamp, sim_time, data) VALUES(?,?,?,?,?,?,?,?)");
    insert_gap_ = prepare(
        "INSERT INTO gaps(topic_id, writer_guid, first_missing, last_missing, reception_timestamp) VALUES(?,?,?,?,?)");
  } else {
    const auto format = metadata("format");
    if (!format || format->rfind("softloop-record", 0) != 0) {
      throw std::runtime_error(path + ": not a softloop recording (metadata format = " + format.value_or("(none)") + ")");
    }
  }
}

Store::~Store() {
  if (in_transaction_) sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_finalize(insert_message_);
  sqlite3_finalize(insert_gap_);
  sqlite3_close(db_);
}

void Store::fail(const std::string& what) const { throw std::runtime_error(path_ + ": " + what + ": " + sqlite3_errmsg(db_)); }

void Store::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error(path_ + ": " + sql.substr(0, 40) + ": " + msg);
  }
}

sqlite3_stmt* Store::prepare(const std::string& sql) const {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) fail("cannot prepare " + sql.substr(0, 40));
  return s;
}

void Store::set_metadata(const std::string& key, const std::string& value) {
  Statement s{prepare("INSERT OR REPLACE INTO metadata(key, value) VALUES(?, ?)")};
  sqlite3_bind_text(s.s, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s.s, 2, value.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(s.s) != SQLITE_DONE) fail("metadata " + key);
}

std::optional<std::string> Store::metadata(const std::string& key) const {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT value FROM metadata WHERE key = ?", -1, &raw, nullptr) != SQLITE_OK) return std::nullopt;
  Statement s{raw};
  sqlite3_bind_text(s.s, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(s.s) != SQLITE_ROW) return std::nullopt;
  return text_column(s.s, 0);
}

std::int64_t Store::add_topic(const TopicRow& t) {
  Statement s{prepare("INSERT INTO topics(name, type_name, type_description, qos) VALUES(?,?,?,?)")};
  sqlite3_bind_text(s.s, 1, t.name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s.s, 2, t.type_name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s.s, 3, t.type_description.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s.s, 4, t.qos.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(s.s) != SQLITE_DONE) fail("topic " + t.name);
  return sqlite3_last_insert_rowid(db_);
}

void Store::begin() {
  if (in_transaction_) return;
  exec("BEGIN");
  in_transaction_ = true;
}

void Store::commit() {
  if (!in_transaction_) return;
  exec("COMMIT");
  in_transaction_ = false;
}

void Store::add(const MessageRow& m) {
  sqlite3_stmt* s = insert_message_;
  if (!s) throw std::logic_error(path_ + ": opened read only");
  sqlite3_reset(s);
  sqlite3_bind_int64(s, 1, m.topic_id);
  if (m.robot_id.empty()) sqlite3_bind_null(s, 2); else sqlite3_bind_text(s, 2, m.robot_id.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s, 3, m.writer_guid.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(s, 4, m.sequence_number);
  sqlite3_bind_int64(s, 5, m.source_timestamp);
  sqlite3_bind_int64(s, 6, m.reception_timestamp);
  if (m.sim_time) sqlite3_bind_int64(s, 7, *m.sim_time); else sqlite3_bind_null(s, 7);
  sqlite3_bind_blob(s, 8, m.data.data(), static_cast<int>(m.data.size()), SQLITE_STATIC);
  if (sqlite3_step(s) != SQLITE_DONE) fail("cannot store a message");
}

void Store::add(const GapRow& g) {
  sqlite3_stmt* s = insert_gap_;
  if (!s) throw std::logic_error(path_ + ": opened read only");
  sqlite3_reset(s);
  sqlite3_bind_int64(s, 1, g.topic_id);
  sqlite3_bind_text(s, 2, g.writer_guid.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(s, 3, g.first_missing);
  sqlite3_bind_int64(s, 4, g.last_missing);
  sqlite3_bind_int64(s, 5, g.reception_timestamp);
  if (sqlite3_step(s) != SQLITE_DONE) fail("cannot store a gap");
}

std::vector<TopicRow> Store::topics() const {
  Statement s{prepare("SELECT id, name, type_name, type_description, qos FROM topics ORDER BY id")};
  std::vector<TopicRow> out;
  while (sqlite3_step(s.s) == SQLITE_ROW) {
    out.push_back({sqlite3_column_int64(s.s, 0), text_column(s.s, 1), text_column(s.s, 2), text_column(s.s, 3),
                   text_column(s.s, 4)});
  }
  return out;
}

std::optional<TopicRow> Store::topic(const std::string& name) const {
  for (auto& t : topics()) {
    if (t.name == name) return t;
  }
  return std::nullopt;
}

std::vector<TopicCount> Store::counts() const {
  Statement s{prepare(
      "SELECT t.name, COUNT(m.id), COALESCE(SUM(LENGTH(m.data)), 0), COUNT(DISTINCT m.writer_guid), "
      "COALESCE(MIN(m.reception_timestamp), 0), COALESCE(MAX(m.reception_timestamp), 0) "
      "FROM topics t LEFT JOIN messages m ON m.topic_id = t.id GROUP BY t.id ORDER BY t.id")};
  std::vector<TopicCount> out;
  while (sqlite3_step(s.s) == SQLITE_ROW) {
    out.push_back({text_column(s.s, 0), sqlite3_column_int64(s.s, 1), sqlite3_column_int64(s.s, 2),
                   sqlite3_column_int64(s.s, 3), sqlite3_column_int64(s.s, 4), sqlite3_column_int64(s.s, 5)});
  }
  return out;
}

std::vector<GapRow> Store::gaps() const {
  Statement s{prepare("SELECT topic_id, writer_guid, first_missing, last_missing, reception_timestamp FROM gaps ORDER BY id")};
  std::vector<GapRow> out;
  while (sqlite3_step(s.s) == SQLITE_ROW) {
    out.push_back({sqlite3_column_int64(s.s, 0), text_column(s.s, 1), sqlite3_column_int64(s.s, 2),
                   sqlite3_column_int64(s.s, 3), sqlite3_column_int64(s.s, 4)});
  }
  return out;
}

void Store::for_each(std::int64_t topic_id, const std::function<void(const MessageRow&)>& f) const {
  for_each(std::vector<std::int64_t>{topic_id}, f);
}

void Store::for_each(const std::vector<std::int64_t>& topic_ids, const std::function<void(const MessageRow&)>& f) const {
  std::string in;
  for (const auto id : topic_ids) in += (in.empty() ? "" : ",") + std::to_string(id);
  Statement s{prepare(
      "SELECT topic_id, robot_id, writer_guid, sequence_number, source_timestamp, reception_timestamp, sim_time, data "
      "FROM messages WHERE topic_id IN (" + in + ") ORDER BY id")};
  MessageRow m;
  int rc = SQLITE_ROW;
  while ((rc = sqlite3_step(s.s)) == SQLITE_ROW) {
    m.topic_id = sqlite3_column_int64(s.s, 0);
    m.robot_id = text_column(s.s, 1);
    m.writer_guid = text_column(s.s, 2);
    m.sequence_number = sqlite3_column_int64(s.s, 3);
    m.source_timestamp = sqlite3_column_int64(s.s, 4);
    m.reception_timestamp = sqlite3_column_int64(s.s, 5);
    if (sqlite3_column_type(s.s, 6) == SQLITE_NULL) m.sim_time.reset(); else m.sim_time = sqlite3_column_int64(s.s, 6);
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.s, 7));
    m.data.assign(blob, blob + sqlite3_column_bytes(s.s, 7));
    f(m);
  }
  if (rc != SQLITE_DONE) fail("cannot read messages");
}

}  // namespace softloop::record
