#include "io/rosbag2/Rosbag2Reader.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "core/TextFile.hpp"

namespace traverse::rosbag2 {
namespace {

namespace fs = std::filesystem;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n\"'");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n\"'");
  return s.substr(b, e - b + 1);
}

// sqlite URI for an immutable read-only open; escapes the characters URIs reserve.
std::string sqliteUri(const std::string& path) {
  std::string uri = "file:";
  for (const char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", static_cast<unsigned char>(c));
      uri += buf;
    } else {
      uri += c;
    }
  }
  return uri + "?immutable=1";
}

struct DbCloser {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct StmtFinalizer {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Db = std::unique_ptr<sqlite3, DbCloser>;
using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalizer>;

Result<Db> openDb(const std::string& path) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(sqliteUri(path).c_str(), &raw,
                                 SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
  Db db(raw);
  if (rc != SQLITE_OK) return Error::io(path + ": cannot open the sqlite database");
  return db;
}

Result<Stmt> prepare(sqlite3* db, const std::string& sql, const std::string& file) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &raw, nullptr) != SQLITE_OK) {
    return Error::format(file + ": is not a rosbag2 sqlite3 database (" + sqlite3_errmsg(db) +
                         ")");
  }
  return Stmt(raw);
}

std::string columnText(sqlite3_stmt* s, int i) {
  const unsigned char* t = sqlite3_column_text(s, i);
  return t ? reinterpret_cast<const char*>(t) : std::string();
}

struct FileTopics {
  std::map<std::int64_t, TopicInfo> byId;
};

Result<FileTopics> readTopics(sqlite3* db, const std::string& file) {
  auto st = prepare(db, "SELECT id, name, type, serialization_format, offered_qos_profiles "
                        "FROM topics", file);
  if (!st) {
    // Older bags (before Foxy) have no offered_qos_profiles column.
    st = prepare(db, "SELECT id, name, type, serialization_format, '' FROM topics", file);
    if (!st) return st.error();
  }
  FileTopics t;
  int rc;
  while ((rc = sqlite3_step(st->get())) == SQLITE_ROW) {
    TopicInfo info;
    info.name = columnText(st->get(), 1);
    info.type = columnText(st->get(), 2);
    info.serializationFormat = columnText(st->get(), 3);
    info.offeredQosProfiles = columnText(st->get(), 4);
    t.byId[sqlite3_column_int64(st->get(), 0)] = std::move(info);
  }
  if (rc != SQLITE_DONE) return Error::format(file + ": the topics table is corrupt");
  return t;
}

struct Metadata {
  int version = 0;
  std::string storageId = "sqlite3";
  std::string compression;
  std::vector<std::string> files;
};

Metadata parseMetadata(const std::string& text) {
  Metadata m;
  std::istringstream in(text);
  std::string line;
  bool inPaths = false;
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    if (inPaths) {
      if (t.rfind("- ", 0) == 0) {
        m.files.push_back(trim(t.substr(2)));
        continue;
      }
      inPaths = false;
    }
    auto value = [&](const char* key) -> std::optional<std::string> {
      const std::string k = std::string(key) + ":";
      if (t.rfind(k, 0) != 0) return std::nullopt;
      return trim(t.substr(k.size()));
    };
    if (auto v = value("version")) m.version = std::atoi(v->c_str());
    if (auto v = value("storage_identifier")) m.storageId = *v;
    if (auto v = value("compression_format")) m.compression = *v;
    if (t == "relative_file_paths:") inPaths = true;
  }
  return m;
}

Result<Metadata> locateFiles(const std::string& path) {
  std::error_code ec;
  fs::path p(path);
  if (fs::is_regular_file(p, ec) && p.filename() == "metadata.yaml") p = p.parent_path();
  if (fs::is_regular_file(p, ec)) {
    Metadata m;
    m.files.push_back(p.string());
    return m;
  }
  if (!fs::is_directory(p, ec)) return Error::io(path + ": no such bag file or folder");
  Metadata m;
  const fs::path meta = p / "metadata.yaml";
  if (fs::is_regular_file(meta, ec)) {
    auto text = readTextFile(meta.string());
    if (!text) return text.error();
    m = parseMetadata(*text);
    for (auto& f2 : m.files) f2 = (p / f2).string();
  }
  if (m.files.empty()) {
    for (const auto& e : fs::directory_iterator(p, ec)) {
      if (e.path().extension() == ".db3") m.files.push_back(e.path().string());
    }
    std::sort(m.files.begin(), m.files.end());
  }
  if (m.files.empty()) return Error::format(path + ": the bag folder holds no .db3 file");
  if (m.storageId != "sqlite3") {
    return Error::unsupported(path + ": storage '" + m.storageId + "' is not read (sqlite3 is)");
  }
  if (!m.compression.empty()) {
    return Error::unsupported(path + ": " + m.compression + "-compressed bags are not read");
  }
  return m;
}

}  // namespace

Result<Rosbag2Reader> Rosbag2Reader::open(const std::string& path) {
  auto meta = locateFiles(path);
  if (!meta) return meta.error();
  Rosbag2Reader r;
  r.summary_.version = meta->version;
  r.summary_.storageId = meta->storageId;
  std::map<std::string, TopicInfo> topics;
  bool any = false;
  for (const auto& file : meta->files) {
    std::error_code ec;
    const auto sz = fs::file_size(file, ec);
    if (ec) return Error::io(file + ": cannot read the bag file");
    r.summary_.bagSize += sz;
    r.summary_.files.push_back(file);
    auto db = openDb(file);
    if (!db) return db.error();
    auto ft = readTopics(db->get(), file);
    if (!ft) return ft.error();
    auto st = prepare(db->get(), "SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) "
                                 "FROM messages GROUP BY topic_id", file);
    if (!st) return st.error();
    int rc;
    while ((rc = sqlite3_step(st->get())) == SQLITE_ROW) {
      const auto id = sqlite3_column_int64(st->get(), 0);
      const auto count = static_cast<std::uint64_t>(sqlite3_column_int64(st->get(), 1));
      const std::int64_t lo = sqlite3_column_int64(st->get(), 2);
      const std::int64_t hi = sqlite3_column_int64(st->get(), 3);
      r.summary_.startNs = any ? std::min(r.summary_.startNs, lo) : lo;
      r.summary_.endNs = any ? std::max(r.summary_.endNs, hi) : hi;
      any = true;
      r.summary_.messageCount += count;
      auto it = ft->byId.find(id);
      if (it != ft->byId.end()) it->second.messageCount += count;
    }
    if (rc != SQLITE_DONE) return Error::format(file + ": the messages table is corrupt");
    for (auto& [id, info] : ft->byId) {
      auto& merged = topics[info.name];
      const auto count = merged.messageCount + info.messageCount;
      merged = info;
      merged.messageCount = count;
    }
  }
  for (auto& [name, info] : topics) r.summary_.topics.push_back(std::move(info));
  return r;
}

Status Rosbag2Reader::forEachMessage(const std::vector<std::string>& wanted,
                                     const MessageSink& sink, const Progress& progress) const {
  std::uint64_t done = 0;
  for (const auto& file : summary_.files) {
    auto db = openDb(file);
    if (!db) return db.error();
    auto ft = readTopics(db->get(), file);
    if (!ft) return ft.error();
    auto st = prepare(db->get(), "SELECT topic_id, timestamp, data FROM messages "
                                 "ORDER BY timestamp, id", file);
    if (!st) return st.error();
    int rc;
    BagMessage m;
    while ((rc = sqlite3_step(st->get())) == SQLITE_ROW) {
      ++done;
      if (progress.cancelled()) return Error::cancelled();
      if (done % 64 == 0 && summary_.messageCount > 0) {
        progress.report(static_cast<double>(done) / static_cast<double>(summary_.messageCount),
                        "reading messages");
      }
      const auto it = ft->byId.find(sqlite3_column_int64(st->get(), 0));
      if (it == ft->byId.end()) continue;  // message of an undeclared topic
      if (!wanted.empty() &&
          std::find(wanted.begin(), wanted.end(), it->second.name) == wanted.end()) {
        continue;
      }
      m.topic = it->second.name;
      m.timestampNs = sqlite3_column_int64(st->get(), 1);
      const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(st->get(), 2));
      const int n = sqlite3_column_bytes(st->get(), 2);
      m.data.assign(blob, blob + (blob ? n : 0));
      TRAVERSE_TRY(sink(m));
    }
    if (rc != SQLITE_DONE) {
      return Error::format(file + ": the messages table is corrupt after message " +
                           std::to_string(done));
    }
  }
  progress.report(1.0, "reading messages");
  return {};
}

Result<std::vector<BagMessage>> Rosbag2Reader::readTopic(const std::string& topic) const {
  std::vector<BagMessage> out;
  TRAVERSE_TRY(forEachMessage({topic}, [&](const BagMessage& m) {
    out.push_back(m);
    return Status::success();
  }));
  return out;
}

}  // namespace traverse::rosbag2
