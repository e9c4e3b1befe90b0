#include "io/recording/Recording.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include "io/bag/BagReader.hpp"
#include "io/mcap/McapReader.hpp"
#include "io/messages/RosSerialization.hpp"
#include "io/rosbag2/CdrMessages.hpp"
#include "io/rosbag2/Rosbag2Reader.hpp"
#include "sensors/PcapReader.hpp"
#include "sensors/VelodynePcap.hpp"
#include "core/TextFile.hpp"

namespace traverse {
namespace {

namespace fs = std::filesystem;

std::string fileName(const std::string& path) {
  const auto name = fs::path(path).filename().string();
  return name.empty() ? path : name;
}

// "sensor_msgs/msg/PointCloud2" -> "sensor_msgs/PointCloud2"
std::string ros1Type(const std::string& type) {
  const auto at = type.find("/msg/");
  return at == std::string::npos ? type : type.substr(0, at) + type.substr(at + 4);
}

void sortTopics(RecordingInfo& info) {
  std::sort(info.topics.begin(), info.topics.end(),
            [](const RecordingTopic& a, const RecordingTopic& b) { return a.topic < b.topic; });
}

// ---- ROS 1 bag ----
class Bag1Recording : public Recording {
 public:
  explicit Bag1Recording(BagReader bag) : bag_(std::move(bag)) {
    const auto& bi = bag_.info();
    info_.kind = RecordingKind::RosBag1;
    info_.path = bi.path;
    info_.start = bi.start.toSec();
    info_.end = bi.end.toSec();
    info_.messages = bi.messages;
    info_.warnings = bi.warnings;
    for (const auto& t : bi.topics) info_.topics.push_back({t.topic, t.type, t.messages});
    sortTopics(info_);
  }
  Status read(const std::set<std::string>& topics, const RecordingMessageFn& sink,
              const Progress& progress) const override {
    BagQuery q;
    q.topics = topics;
    std::unordered_map<std::uint32_t, const RecordingTopic*> byConnection;
    RecordingMessage out;
    out.encoding = MessageEncoding::Ros1;
    return bag_.read(q, [&](const BagMessageView& m) -> Status {
      const std::uint32_t id = m.connection ? m.connection->id : 0;
      auto it = byConnection.find(id);
      if (it == byConnection.end()) {
        it = byConnection.emplace(id, m.connection ? topic(m.connection->topic) : nullptr).first;
      }
      if (!it->second) return {};
      out.topic = it->second;
      out.time = m.time.toSec();
      out.data = m.data;
      out.size = m.size;
      return sink(out);
    }, progress);
  }
  const BagReader* rosBag1() const override { return &bag_; }

 private:
  BagReader bag_;
};

// ---- rosbag2 sqlite3 ----
class SqliteRecording : public Recording {
 public:
  SqliteRecording(rosbag2::Rosbag2Reader bag, const std::string& path) : bag_(std::move(bag)) {
    const auto& s = bag_.summary();
    info_.kind = RecordingKind::Rosbag2Sqlite;
    info_.path = path;
    info_.start = static_cast<double>(s.startNs) * 1e-9;
    info_.end = static_cast<double>(s.endNs) * 1e-9;
    info_.messages = s.messageCount;
    for (const auto& t : s.topics) info_.topics.push_back({t.name, ros1Type(t.type), t.messageCount});
    sortTopics(info_);
  }
  Status read(const std::set<std::string>& topics, const RecordingMessageFn& sink,
              const Progress& progress) const override {
    const std::vector<std::string> wanted(topics.begin(), topics.end());
    RecordingMessage out;
    out.encoding = MessageEncoding::Cdr;
    return bag_.forEachMessage(wanted, [&](const rosbag2::BagMessage& m) -> Status {
      out.topic = topic(m.topic);
      if (!out.topic) return {};
      out.time = static_cast<double>(m.timestampNs) * 1e-9;
      out.data = m.data.data();
      out.size = m.data.size();
      return sink(out);
    }, progress);
  }

 private:
  rosbag2::Rosbag2Reader bag_;
};

// ---- MCAP (one file, or a rosbag2 folder's files in order) ----
class McapRecording : public Recording {
 public:
  McapRecording(std::vector<mcap::McapReader> files, const std::string& path, bool folder)
      : files_(std::move(files)) {
    info_.kind = folder ? RecordingKind::Rosbag2Mcap : RecordingKind::Mcap;
    info_.path = path;
    std::map<std::string, RecordingTopic> topics;
    bool any = false;
    for (const auto& f : files_) {
      const auto& s = f.summary();
      for (const auto& w : s.warnings) info_.warnings.push_back(w);
      info_.messages += s.messageCount;
      if (s.messageCount > 0) {
        const double a = static_cast<double>(s.startNs) * 1e-9;
        const double b = static_cast<double>(s.endNs) * 1e-9;
        info_.start = any ? std::min(info_.start, a) : a;
        info_.end = any ? std::max(info_.end, b) : b;
        any = true;
      }
      for (const auto& c : s.channels) {
        const auto* schema = s.schema(c.schemaId);
        auto& t = topics[c.topic];
        t.topic = c.topic;
        if (schema) t.type = ros1Type(schema->name);
        t.messages += c.messageCount;
      }
    }
    for (auto& [name, t] : topics) info_.topics.push_back(std::move(t));
  }
  Status read(const std::set<std::string>& topics, const RecordingMessageFn& sink,
              const Progress& progress) const override {
    RecordingMessage out;
    for (std::size_t i = 0; i < files_.size(); ++i) {
      const auto child = progress.child(static_cast<double>(i) / files_.size(),
                                        static_cast<double>(i + 1) / files_.size());
      TRAVERSE_TRY(files_[i].forEachMessage(topics, [&](const mcap::McapMessageView& m) -> Status {
        out.topic = topic(m.channel->topic);
        if (!out.topic) return {};
        if (m.channel->messageEncoding != "cdr") {
          return Error::unsupported(info_.path + ": topic " + m.channel->topic +
                                    " is encoded as '" + m.channel->messageEncoding +
                                    "', only cdr (ROS 2) is read");
        }
        out.encoding = MessageEncoding::Cdr;
        out.time = static_cast<double>(m.logTimeNs) * 1e-9;
        out.data = m.data;
        out.size = m.size;
        return sink(out);
      }, child));
    }
    return {};
  }

 private:
  std::vector<mcap::McapReader> files_;
};

// ---- VeloView pcap ----
std::uint16_t blockAzimuth(const std::uint8_t* packet, int block) {
  const std::uint8_t* b = packet + block * 100;
  return static_cast<std::uint16_t>(b[2] | b[3] << 8);
}

class PcapRecording : public Recording {
 public:
  static Result<std::unique_ptr<Recording>> open(const std::string& path,
                                                 const Progress& progress) {
    auto reader = sensors::PcapReader::open(path);
    if (!reader) return reader.error();
    auto rec = std::make_unique<PcapRecording>();
    auto& info = rec->info_;
    info.kind = RecordingKind::Pcap;
    info.path = path;
    std::size_t other = 0, n = 0;
    int lastAzimuth = -1;
    while (auto d = reader->next()) {
      if (progress.cancelled()) return Error::cancelled();
      if (++n % 4096 == 0) progress.report(reader->progress(), "reading the pcap capture");
      if (d->dstPort == sensors::kVelodynePositionPort && d->size == 512) {
        ++info.positionPackets;
        continue;
      }
      if (d->dstPort != sensors::kVelodyneDataPort || d->size != 1206 || d->truncated ||
          d->data[0] != 0xFF || d->data[1] != 0xEE) {
        ++other;
        continue;
      }
      const int azimuth = blockAzimuth(d->data, 0);
      if (rec->sweeps_.empty() || azimuth < lastAzimuth) rec->sweeps_.emplace_back();
      lastAzimuth = azimuth;
      auto& scan = rec->sweeps_.back();
      msg::VelodynePacket p;
      p.stamp = msg::Time::fromSec(d->timeSec);
      std::copy(d->data, d->data + 1206, p.data.begin());
      scan.packets.push_back(p);
    }
    for (auto& w : reader->warnings()) info.warnings.push_back(w);
    if (rec->sweeps_.empty()) {
      return Error::format(fileName(path) + ": holds no Velodyne data packet (UDP port 2368, " +
                           "1206 bytes)");
    }
    for (auto& s : rec->sweeps_) {
      s.header.stamp = s.packets.back().stamp;  // as the ROS driver stamps a scan
      s.header.frameId = "velodyne";
    }
    info.start = rec->sweeps_.front().packets.front().stamp.toSec();
    info.end = rec->sweeps_.back().packets.back().stamp.toSec();
    info.messages = rec->sweeps_.size();
    info.topics.push_back({kPacketsTopic, "velodyne_msgs/VelodyneScan", rec->sweeps_.size()});
    if (other > 0) {
      info.warnings.push_back(fileName(path) + ": " + std::to_string(other) +
                              " datagram(s) that are no Velodyne data or position packet " +
                              "were ignored");
    }
    for (const auto& w : info.warnings) progress.warn(w);
    return std::unique_ptr<Recording>(std::move(rec));
  }
  Status read(const std::set<std::string>& topics, const RecordingMessageFn& sink,
              const Progress& progress) const override {
    if (!topics.empty() && !topics.count(kPacketsTopic)) return {};
    RecordingMessage out;
    out.topic = &info_.topics.front();
    out.encoding = MessageEncoding::Native;
    for (std::size_t i = 0; i < sweeps_.size(); ++i) {
      if (progress.cancelled()) return Error::cancelled();
      out.scan = &sweeps_[i];
      out.time = sweeps_[i].header.stamp.toSec();
      TRAVERSE_TRY(sink(out));
    }
    return {};
  }
  static constexpr const char* kPacketsTopic = "/velodyne_packets";

 private:
  std::vector<msg::VelodyneScan> sweeps_;
};

// ---- rosbag2 folders ----
std::string yamlValue(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto at = line.find(key + ":");
    if (at == std::string::npos || line.find_first_not_of(" \t") != at) continue;
    std::string v = line.substr(at + key.size() + 1);
    const auto b = v.find_first_not_of(" \t\"'");
    const auto e = v.find_last_not_of(" \t\r\"'");
    return b == std::string::npos ? std::string() : v.substr(b, e - b + 1);
  }
  return {};
}

// The .mcap files of a folder: metadata.yaml's relative_file_paths, else all, sorted.
std::vector<std::string> mcapFiles(const fs::path& dir, const std::string& meta) {
  std::vector<std::string> files;
  std::istringstream in(meta);
  std::string line;
  bool inPaths = false;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t");
    const std::string t = b == std::string::npos ? std::string() : line.substr(b);
    if (inPaths && t.rfind("- ", 0) == 0) {
      std::string f = t.substr(2);
      f.erase(std::remove(f.begin(), f.end(), '"'), f.end());
      f.erase(std::remove(f.begin(), f.end(), '\r'), f.end());
      files.push_back((dir / f).string());
      continue;
    }
    inPaths = t == "relative_file_paths:";
  }
  if (files.empty()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.path().extension() == ".mcap") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
  }
  return files;
}

Result<std::unique_ptr<Recording>> openMcaps(const std::vector<std::string>& files,
                                             const std::string& path, bool folder,
                                             const Progress& progress) {
  if (files.empty()) return Error::format(fileName(path) + ": the bag folder holds no .mcap file");
  std::vector<mcap::McapReader> readers;
  for (std::size_t i = 0; i < files.size(); ++i) {
    auto r = mcap::McapReader::open(files[i], progress.child(static_cast<double>(i) / files.size(),
                                                             static_cast<double>(i + 1) / files.size()));
    if (!r) return r.error();
    readers.push_back(std::move(*r));
  }
  return std::unique_ptr<Recording>(std::make_unique<McapRecording>(std::move(readers), path, folder));
}

bool startsWith(const std::string& path, const char* magic, std::size_t n) {
  std::ifstream f(path, std::ios::binary);
  std::string head(n, '\0');
  f.read(head.data(), static_cast<std::streamsize>(n));
  return static_cast<std::size_t>(f.gcount()) == n && head.compare(0, n, magic, n) == 0;
}

}  // namespace

const char* recordingKindName(RecordingKind kind) {
  switch (kind) {
    case RecordingKind::RosBag1: return "ROS 1 bag";
    case RecordingKind::Rosbag2Sqlite: return "ROS 2 bag (sqlite3)";
    case RecordingKind::Rosbag2Mcap: return "ROS 2 bag (mcap)";
    case RecordingKind::Mcap: return "MCAP file";
    case RecordingKind::Pcap: return "pcap capture";
  }
  return "recording";
}

const RecordingTopic* Recording::topic(const std::string& name) const {
  auto it = std::lower_bound(info_.topics.begin(), info_.topics.end(), name,
                             [](const RecordingTopic& t, const std::string& n) { return t.topic < n; });
  return it != info_.topics.end() && it->topic == name ? &*it : nullptr;
}

std::uint64_t Recording::count(const std::set<std::string>& topics) const {
  std::uint64_t n = 0;
  for (const auto& t : info_.topics) {
    if (topics.empty() || topics.count(t.topic)) n += t.messages;
  }
  return n;
}

Result<std::unique_ptr<Recording>> Recording::open(const std::string& path,
                                                   const Progress& progress) {
  std::error_code ec;
  fs::path p(path);
  if (!fs::exists(p, ec)) return Error::io(path + ": no such file or folder");
  if (fs::is_regular_file(p, ec) && p.filename() == "metadata.yaml") p = p.parent_path();
  if (fs::is_directory(p, ec)) {
    const fs::path meta = p / "metadata.yaml";
    // An unreadable metadata.yaml reads as none: the folder's files then say what it holds.
    const auto read = fs::is_regular_file(meta, ec) ? readTextFile(meta.string()) : Result<std::string>(std::string());
    const std::string text = read ? *read : std::string();
    const std::string storage = yamlValue(text, "storage_identifier");
    bool hasMcap = storage == "mcap";
    if (storage.empty()) {
      for (const auto& e : fs::directory_iterator(p, ec)) hasMcap = hasMcap || e.path().extension() == ".mcap";
    }
    if (hasMcap) return openMcaps(mcapFiles(p, text), path, true, progress);
    if (text.empty()) {
      bool hasDb3 = false;
      for (const auto& e : fs::directory_iterator(p, ec)) hasDb3 = hasDb3 || e.path().extension() == ".db3";
      if (!hasDb3) {
        return Error::format(fileName(path) + ": is a folder with no metadata.yaml, .db3 or " +
                             ".mcap file (not a ROS 2 bag)");
      }
    }
    auto bag = rosbag2::Rosbag2Reader::open(p.string());
    if (!bag) return bag.error();
    return std::unique_ptr<Recording>(std::make_unique<SqliteRecording>(std::move(*bag), path));
  }
  const std::string file = p.string();
  if (startsWith(file, "#ROSBAG V2.0", 12)) {
    auto bag = BagReader::open(file, progress);
    if (!bag) return bag.error();
    return std::unique_ptr<Recording>(std::make_unique<Bag1Recording>(std::move(*bag)));
  }
  if (startsWith(file, "\x89MCAP0\r\n", 8)) return openMcaps({file}, path, false, progress);
  if (startsWith(file, "SQLite format 3", 15)) {
    auto bag = rosbag2::Rosbag2Reader::open(file);
    if (!bag) return bag.error();
    return std::unique_ptr<Recording>(std::make_unique<SqliteRecording>(std::move(*bag), path));
  }
  {
    std::ifstream f(file, std::ios::binary);
    std::uint32_t magic = 0;
    f.read(reinterpret_cast<char*>(&magic), 4);
    if (f.gcount() == 4 && (magic == 0xa1b2c3d4u || magic == 0xd4c3b2a1u ||
                            magic == 0xa1b23c4du || magic == 0x4d3cb2a1u)) {
      return PcapRecording::open(file, progress);
    }
  }
  return Error::format(fileName(path) + ": is not a recording (a ROS 1 bag, a ROS 2 bag folder, "
                       "a .db3, an .mcap or a pcap capture)");
}

Result<msg::PointCloud2> decodePointCloud2(const RecordingMessage& m) {
  if (m.encoding == MessageEncoding::Cdr) return rosbag2::decodePointCloud2(m.data, m.size);
  if (m.encoding == MessageEncoding::Ros1) return ros::decode<msg::PointCloud2>(m.data, m.size);
  return Error::unsupported("no PointCloud2 in this recording");
}

Result<msg::VelodyneScan> decodeVelodyneScan(const RecordingMessage& m) {
  if (m.encoding == MessageEncoding::Native && m.scan) return *m.scan;
  if (m.encoding == MessageEncoding::Cdr) return rosbag2::decodeVelodyneScan(m.data, m.size);
  return ros::decode<msg::VelodyneScan>(m.data, m.size);
}

Result<msg::Imu> decodeImu(const RecordingMessage& m) {
  if (m.encoding == MessageEncoding::Cdr) return rosbag2::decodeImu(m.data, m.size);
  if (m.encoding == MessageEncoding::Ros1) return ros::decode<msg::Imu>(m.data, m.size);
  return Error::unsupported("no Imu in this recording");
}

}  // namespace traverse
