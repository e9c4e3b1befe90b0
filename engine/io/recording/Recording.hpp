#pragma once
// One reader for every kind of recording the SLAM and `traverse info` take:
//   - a ROS 1 bag (io/bag BagReader; messages in ROS 1 serialisation),
//   - a ROS 2 bag folder (metadata.yaml + .db3 files, or + .mcap files), or one .db3 file,
//   - an MCAP file alone (io/mcap McapReader; CDR messages),
//   - a VeloView pcap capture (sensors/PcapReader): its VLP-16 data packets grouped into
//     sweeps, a new sweep where the azimuth wraps (as a VelodyneScan of the ROS driver
//     holds one revolution), presented as topic /velodyne_packets of type
//     velodyne_msgs/VelodyneScan; position packets are counted (no topic). A pcap has no IMU.
// Topic types use the ROS 1 spelling ("sensor_msgs/PointCloud2") whatever the recording, so
// callers compare one name; decodeMessage<T>() decodes a message in its own encoding.
//
// Threading: a Recording is immutable after open(); read() may run from several threads.
#include <cstdint>
#include <memory>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "io/messages/Messages.hpp"

namespace traverse {

class BagReader;

enum class RecordingKind { RosBag1, Rosbag2Sqlite, Rosbag2Mcap, Mcap, Pcap };
const char* recordingKindName(RecordingKind kind);  // "ROS 1 bag", "ROS 2 bag (sqlite3)", ...

enum class MessageEncoding {
  Ros1,    // ROS 1 serialisation
  Cdr,     // ROS 2 CDR
  Native,  // an in-memory msg:: struct (pcap sweeps): RecordingMessage::scan
};

struct RecordingTopic {
  std::string topic;
  std::string type;  // ROS 1 spelling
  std::uint64_t messages = 0;
};

struct RecordingInfo {
  std::string path;
  RecordingKind kind = RecordingKind::RosBag1;
  double start = 0.0, end = 0.0;  // [s since 1970] first / last message (receive time)
  double duration() const { return end - start; }
  std::uint64_t messages = 0;
  std::vector<RecordingTopic> topics;  // by name
  std::size_t positionPackets = 0;     // pcap: Velodyne position packets seen
  std::vector<std::string> warnings;   // what open() found damaged or cut
};

struct RecordingMessage {
  const RecordingTopic* topic = nullptr;
  double time = 0.0;  // [s] receive (log) time
  MessageEncoding encoding = MessageEncoding::Ros1;
  const std::uint8_t* data = nullptr;  // Ros1 / Cdr bytes, valid during the callback
  std::size_t size = 0;
  const msg::VelodyneScan* scan = nullptr;  // Native
};

using RecordingMessageFn = std::function<Status(const RecordingMessage&)>;

class Recording {
 public:
  // Decides the kind from the bytes (a folder: its metadata.yaml or its files).
  static Result<std::unique_ptr<Recording>> open(const std::string& path,
                                                 const Progress& progress = Progress::none());
  virtual ~Recording() = default;

  const RecordingInfo& info() const { return info_; }
  const RecordingTopic* topic(const std::string& name) const;
  std::uint64_t count(const std::set<std::string>& topics) const;  // messages read() gives

  // Messages of the topics (all when empty), in time order for one topic; sink errors stop.
  virtual Status read(const std::set<std::string>& topics, const RecordingMessageFn& sink,
                      const Progress& progress = Progress::none()) const = 0;

  // The ROS 1 bag underneath (profiles that read ROS 1 bags only), else nullptr.
  virtual const BagReader* rosBag1() const { return nullptr; }

 protected:
  RecordingInfo info_;
};

// Decodes a message of these types in its encoding (Format errors name `what`).
Result<msg::PointCloud2> decodePointCloud2(const RecordingMessage& m);
Result<msg::VelodyneScan> decodeVelodyneScan(const RecordingMessage& m);
Result<msg::Imu> decodeImu(const RecordingMessage& m);

}  // namespace traverse
