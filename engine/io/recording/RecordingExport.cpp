#include "io/recording/RecordingExport.hpp"

#include <map>
#include <optional>

#include "io/bag/BagReader.hpp"
#include "io/mcap/McapWriter.hpp"
#include "io/messages/RosSerialization.hpp"
#include "io/rosbag2/CdrWriter.hpp"
#include "io/rosbag2/Rosbag2Writer.hpp"
#include "sensors/PcapWriter.hpp"

namespace traverse {
namespace {

constexpr const char* kScan = "velodyne_msgs/VelodyneScan";
constexpr const char* kCloud = "sensor_msgs/PointCloud2";
constexpr const char* kImu = "sensor_msgs/Imu";
constexpr const char* kLaser = "sensor_msgs/LaserScan";
constexpr const char* kString = "std_msgs/String";  // the recorder's /traverse/events

// The CDR bytes of a ROS 1 message of a carried type.
Result<std::vector<std::uint8_t>> toCdr(const std::string& type, const BagMessageView& m) {
  if (type == kScan) {
    auto v = ros::decode<msg::VelodyneScan>(m.data, m.size);
    if (!v) return v.error();
    return rosbag2::encodeVelodyneScan(*v);
  }
  if (type == kCloud) {
    auto v = ros::decode<msg::PointCloud2>(m.data, m.size);
    if (!v) return v.error();
    return rosbag2::encodePointCloud2(*v);
  }
  if (type == kLaser) {
    auto v = ros::decode<msg::LaserScan>(m.data, m.size);
    if (!v) return v.error();
    return rosbag2::encodeLaserScan(*v);
  }
  if (type == kString) {
    auto text = ros::decodeString(m.data, m.size);
    if (!text) return text.error();
    return rosbag2::encodeString(*text);
  }
  auto v = ros::decode<msg::Imu>(m.data, m.size);
  if (!v) return v.error();
  return rosbag2::encodeImu(*v);
}

bool carried(const std::string& type, const std::string& format) {
  if (format == "pcap") return type == kScan;
  return type == kScan || type == kCloud || type == kImu || type == kLaser || type == kString;
}

// Loopback on both ends: readers (ours, VeloView) pick the packets by UDP port, and a file we
// write names no network the packets never crossed.
constexpr std::uint32_t kLoopback = 0x7F000001u;  // 127.0.0.1

}  // namespace

Result<ExportReport> exportRecording(const std::string& bagPath, const std::string& outPath,
                                     const ExportSettings& settings, const Progress& progress) {
  const auto& f = settings.format;
  if (f != "mcap" && f != "rosbag2" && f != "pcap") {
    return Error::invalid("unknown recording format '" + f + "' (mcap, rosbag2 or pcap)");
  }
  auto bag = BagReader::open(bagPath, progress.child(0, 0.02));
  if (!bag) return bag.error();
  ExportReport report;
  report.path = outPath;
  BagQuery query;
  for (const auto& t : bag->info().topics) {
    if (carried(t.type, f)) {
      query.topics.insert(t.topic);
      report.topics.push_back(t.topic);
    } else {
      report.leftOut.push_back(t.topic + " (" + t.type + ")");
    }
  }
  if (query.topics.empty()) {
    return Error::unsupported(bagPath + ": holds no topic a " + f + " recording carries (" +
                              (f == "pcap" ? std::string("the raw ") + kScan + " packets"
                                           : std::string(kCloud) + ", " + kImu + ", " + kScan) +
                              ")");
  }
  std::optional<mcap::McapWriter> mcapOut;
  std::optional<rosbag2::Rosbag2Writer> sqliteOut;
  std::optional<sensors::PcapWriter> pcapOut;
  if (f == "mcap") {
    mcap::McapWriterSettings ms;
    ms.compression = settings.compression;
    auto w = mcap::McapWriter::open(outPath, ms);
    if (!w) return w.error();
    mcapOut.emplace(std::move(*w));
  } else if (f == "rosbag2") {
    auto w = rosbag2::Rosbag2Writer::open(outPath);
    if (!w) return w.error();
    sqliteOut.emplace(std::move(*w));
  } else {
    auto w = sensors::PcapWriter::open(outPath);
    if (!w) return w.error();
    pcapOut.emplace(std::move(*w));
  }
  std::map<std::string, std::int64_t> ids;  // topic -> channel / topic id
  auto idOf = [&](const BagConnection& c) -> Result<std::int64_t> {
    auto it = ids.find(c.topic);
    if (it != ids.end()) return it->second;
    const std::string type = rosbag2::ros2TypeName(c.type);
    std::int64_t id = 0;
    if (mcapOut) {
      auto schema = mcapOut->addSchema(type, "ros2msg", rosbag2::ros2Definition(type));
      if (!schema) return schema.error();
      auto channel = mcapOut->addChannel(c.topic, *schema, "cdr",
                                         {{"offered_qos_profiles", ""}});
      if (!channel) return channel.error();
      id = *channel;
    } else {
      auto topic = sqliteOut->addTopic(c.topic, type);
      if (!topic) return topic.error();
      id = *topic;
    }
    ids[c.topic] = id;
    return id;
  };
  const double total = static_cast<double>(std::max<std::uint64_t>(1, bag->count(query)));
  std::size_t done = 0;
  const Status written = bag->read(query, [&](const BagMessageView& m) -> Status {
    if (progress.cancelled()) return Error::cancelled();
    progress.report(0.02 + 0.98 * static_cast<double>(done++) / total, "writing the " + f);
    const std::string& type = m.connection->type;
    if (pcapOut) {
      auto scan = ros::decode<msg::VelodyneScan>(m.data, m.size);
      if (!scan) return scan.error();
      for (const auto& p : scan->packets) {
        TRAVERSE_TRY(pcapOut->writeUdp(p.stamp.toSec(), kLoopback, 2368, kLoopback, 2368,
                                       p.data.data(), p.data.size()));
        ++report.messages;
      }
      return {};
    }
    auto cdr = toCdr(type, m);
    if (!cdr) return cdr.error();
    auto id = idOf(*m.connection);
    if (!id) return id.error();
    const std::uint64_t ns = m.time.toNsec();
    ++report.messages;
    if (mcapOut) {
      return mcapOut->write(static_cast<std::uint16_t>(*id), ns, ns, cdr->data(), cdr->size());
    }
    return sqliteOut->write(*id, static_cast<std::int64_t>(ns), cdr->data(), cdr->size());
  });
  if (!written) return written.error();
  if (mcapOut) TRAVERSE_TRY(mcapOut->close());
  if (sqliteOut) TRAVERSE_TRY(sqliteOut->close());
  if (pcapOut) TRAVERSE_TRY(pcapOut->close());
  return report;
}

}  // namespace traverse
