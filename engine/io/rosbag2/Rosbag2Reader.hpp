#pragma once
// Reads ROS 2 bags stored with the sqlite3 storage plugin: a bag folder (metadata.yaml plus
// one or more .db3 files) or a single .db3 file. Tables used: topics(id, name, type,
// serialization_format, offered_qos_profiles) and messages(id, topic_id, timestamp, data).
// Message payloads are returned as raw bytes; CdrMessages.hpp decodes them.
//
// The database is opened read-only and immutable (no journal files are created, so bags on
// read-only media work). Compressed bags (zstd) are reported as Unsupported.
// A reader may be used from one thread at a time; each call opens the files it reads.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::rosbag2 {

struct TopicInfo {
  std::string name;
  std::string type;                 // "velodyne_msgs/msg/VelodyneScan"
  std::string serializationFormat;  // "cdr"
  std::string offeredQosProfiles;
  std::uint64_t messageCount = 0;
};

struct BagMessage {
  std::string topic;
  std::int64_t timestampNs = 0;  // receive time [ns since 1970]
  std::vector<std::uint8_t> data;  // CDR bytes
};

struct Rosbag2Summary {
  std::vector<std::string> files;  // absolute or as given
  std::uint64_t bagSize = 0;       // [bytes] of the .db3 files
  std::string storageId = "sqlite3";
  int version = 0;                 // metadata.yaml version, 0 when read without it
  std::int64_t startNs = 0, endNs = 0;
  std::uint64_t messageCount = 0;
  std::vector<TopicInfo> topics;   // by name
};

class Rosbag2Reader {
 public:
  static Result<Rosbag2Reader> open(const std::string& path);

  const Rosbag2Summary& summary() const { return summary_; }

  // Calls `sink` for each message (in timestamp order within each file; files in order) of
  // the listed topics (all when empty). A sink error stops the read and is returned.
  using MessageSink = std::function<Status(const BagMessage&)>;
  Status forEachMessage(const std::vector<std::string>& topics, const MessageSink& sink,
                        const Progress& progress = Progress::none()) const;
  Result<std::vector<BagMessage>> readTopic(const std::string& topic) const;

 private:
  Rosbag2Summary summary_;
};

}  // namespace traverse::rosbag2
