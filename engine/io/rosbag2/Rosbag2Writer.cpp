#include "io/rosbag2/Rosbag2Writer.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <vector>

#include "core/AtomicFile.hpp"

namespace traverse::rosbag2 {

namespace fs = std::filesystem;

struct Rosbag2Writer::Impl {
  std::string folder, file, fileName;
  sqlite3* db = nullptr;
  sqlite3_stmt* insert = nullptr;
  struct Topic {
    std::string name, type;
    std::uint64_t count = 0;
  };
  std::map<std::int64_t, Topic> topics;
  std::int64_t first = 0, last = 0;
  std::uint64_t messages = 0;
  bool closed = false;

  ~Impl() {
    if (insert) sqlite3_finalize(insert);
    if (db) sqlite3_close(db);
  }
  Status exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string why = err ? err : "unknown error";
      sqlite3_free(err);
      return Error::io(file + ": sqlite refused to write (" + why + ")");
    }
    return {};
  }
};

Rosbag2Writer::Rosbag2Writer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Rosbag2Writer::Rosbag2Writer(Rosbag2Writer&&) noexcept = default;
Rosbag2Writer& Rosbag2Writer::operator=(Rosbag2Writer&&) noexcept = default;
Rosbag2Writer::~Rosbag2Writer() = default;

Result<Rosbag2Writer> Rosbag2Writer::open(const std::string& folder) {
  std::error_code ec;
  if (fs::exists(fs::path(folder) / "metadata.yaml", ec)) {
    return Error::invalid(folder + ": already holds a bag (metadata.yaml)");
  }
  fs::create_directories(folder, ec);
  if (ec) return Error::io(folder + ": cannot create the bag folder (" + ec.message() + ")");
  auto impl = std::make_unique<Impl>();
  impl->folder = folder;
  std::string stem = fs::path(folder).filename().string();
  if (stem.empty()) stem = fs::path(folder).parent_path().filename().string();
  impl->fileName = stem + "_0.db3";
  impl->file = (fs::path(folder) / impl->fileName).string();
  fs::remove(impl->file, ec);
  if (sqlite3_open(impl->file.c_str(), &impl->db) != SQLITE_OK) {
    return Error::io(impl->file + ": cannot create the sqlite database");
  }
  TRAVERSE_TRY(impl->exec(
      "PRAGMA journal_mode=MEMORY; PRAGMA synchronous=OFF;"
      "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
      "INSERT INTO schema VALUES(3, 'humble');"
      "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
      "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
      "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
      "timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
      "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
      "BEGIN TRANSACTION;"));
  if (sqlite3_prepare_v2(impl->db, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?,?,?)",
                         -1, &impl->insert, nullptr) != SQLITE_OK) {
    return Error::io(impl->file + ": cannot prepare the message insert");
  }
  return Rosbag2Writer(std::move(impl));
}

Result<std::int64_t> Rosbag2Writer::addTopic(const std::string& name, const std::string& type) {
  auto& m = *impl_;
  const std::int64_t id = static_cast<std::int64_t>(m.topics.size()) + 1;
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(m.db, "INSERT INTO topics VALUES(?,?,?,'cdr','')", -1, &st, nullptr) !=
      SQLITE_OK) {
    return Error::io(m.file + ": cannot add topic " + name);
  }
  sqlite3_bind_int64(st, 1, id);
  sqlite3_bind_text(st, 2, name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st, 3, type.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(st);
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE) return Error::io(m.file + ": cannot add topic " + name);
  m.topics[id] = {name, type, 0};
  return id;
}

Status Rosbag2Writer::write(std::int64_t topic, std::int64_t timestampNs,
                            const std::uint8_t* data, std::size_t size) {
  auto& m = *impl_;
  auto it = m.topics.find(topic);
  if (it == m.topics.end()) return Error::invalid("rosbag2 topic " + std::to_string(topic) + " was not added");
  sqlite3_bind_int64(m.insert, 1, topic);
  sqlite3_bind_int64(m.insert, 2, timestampNs);
  sqlite3_bind_blob64(m.insert, 3, data, size, SQLITE_STATIC);
  const int rc = sqlite3_step(m.insert);
  sqlite3_reset(m.insert);
  if (rc != SQLITE_DONE) return Error::io(m.file + ": cannot write a message (disk full?)");
  ++it->second.count;
  m.first = m.messages == 0 ? timestampNs : std::min(m.first, timestampNs);
  m.last = m.messages == 0 ? timestampNs : std::max(m.last, timestampNs);
  ++m.messages;
  return {};
}

Status Rosbag2Writer::close() {
  auto& m = *impl_;
  if (m.closed) return {};
  TRAVERSE_TRY(m.exec("COMMIT;"));
  sqlite3_finalize(m.insert);
  m.insert = nullptr;
  if (sqlite3_close(m.db) != SQLITE_OK) return Error::io(m.file + ": cannot close the database");
  m.db = nullptr;
  std::ostringstream y;
  y << "rosbag2_bagfile_information:\n"
    << "  version: 5\n"
    << "  storage_identifier: sqlite3\n"
    << "  duration:\n    nanoseconds: " << (m.last - m.first) << "\n"
    << "  starting_time:\n    nanoseconds_since_epoch: " << m.first << "\n"
    << "  message_count: " << m.messages << "\n"
    << "  topics_with_message_count:\n";
  for (const auto& [id, t] : m.topics) {
    y << "    - topic_metadata:\n"
      << "        name: " << t.name << "\n"
      << "        type: " << t.type << "\n"
      << "        serialization_format: cdr\n"
      << "        offered_qos_profiles: \"\"\n"
      << "      message_count: " << t.count << "\n";
  }
  y << "  compression_format: \"\"\n"
    << "  compression_mode: \"\"\n"
    << "  relative_file_paths:\n    - " << m.fileName << "\n"
    << "  files:\n    - path: " << m.fileName << "\n"
    << "      starting_time:\n        nanoseconds_since_epoch: " << m.first << "\n"
    << "      duration:\n        nanoseconds: " << (m.last - m.first) << "\n"
    << "      message_count: " << m.messages << "\n";
  TRAVERSE_TRY(writeFileAtomically((fs::path(m.folder) / "metadata.yaml").string(), y.str()));
  m.closed = true;
  return {};
}

}  // namespace traverse::rosbag2
