#include "io/recording/RecordingClouds.hpp"

#include <filesystem>

#include "io/messages/PointCloudConversion.hpp"
#include "io/recording/Recording.hpp"
#include "sensors/Vlp16Decoder.hpp"

namespace traverse {

Result<std::vector<StampedCloud>> readRecordingClouds(const std::string& path,
                                                      std::size_t maxClouds,
                                                      const Progress& progress) {
  auto opened = Recording::open(path, progress.child(0, 0.05));
  if (!opened) return opened.error();
  const Recording& r = **opened;
  std::set<std::string> clouds, scans;
  for (const auto& t : r.info().topics) {
    if (t.type == "sensor_msgs/PointCloud2") clouds.insert(t.topic);
    if (t.type == "velodyne_msgs/VelodyneScan") scans.insert(t.topic);
  }
  const bool packets = clouds.empty();
  const auto& topics = packets ? scans : clouds;
  const std::string name = std::filesystem::path(path).filename().string();
  if (topics.empty()) {
    return Error::format(name + " holds no sensor_msgs/PointCloud2 or velodyne_msgs/VelodyneScan "
                         "messages");
  }
  std::vector<StampedCloud> out;
  const double total = static_cast<double>(std::max<std::uint64_t>(1, r.count(topics)));
  sensors::Vlp16DecoderConfig config;
  config.model = sensors::VelodyneModel::Vlp16;
  sensors::Vlp16Decoder decoder(config);
  const Status st = r.read(topics, [&](const RecordingMessage& m) -> Status {
    if (maxClouds != 0 && out.size() >= maxClouds) return Error::cancelled();  // stop early
    progress.report(0.05 + 0.95 * static_cast<double>(out.size()) / total, "reading sweeps");
    StampedCloud c;
    c.topic = m.topic->topic;
    if (!packets) {
      auto msg = decodePointCloud2(m);
      if (!msg) return msg.error();
      auto cloud = ros::toPointCloud(*msg);
      if (!cloud) return cloud.error();
      c.frameId = msg->header.frameId;
      c.stamp = msg->header.stamp.toSec();
      c.cloud = std::move(*cloud);
    } else {
      auto scan = decodeVelodyneScan(m);
      if (!scan) return scan.error();
      c.frameId = scan->header.frameId;
      c.stamp = scan->packets.empty() ? scan->header.stamp.toSec() : scan->packets[0].stamp.toSec();
      c.cloud.setFields(kIntensity | kRing);
      for (const auto& p : scan->packets) {
        auto returns = decoder.decodePacket(p.data.data(), p.data.size());
        if (!returns) continue;  // a damaged packet: the rest of the sweep still shows
        for (std::size_t i = 0; i < returns->size(); ++i) {
          c.cloud.positions.push_back(returns->xyz[i]);
          c.cloud.intensity.push_back(returns->intensity[i]);
          c.cloud.ring.push_back(returns->ring[i]);
        }
      }
    }
    out.push_back(std::move(c));
    return {};
  }, progress.child(0.05, 1.0));
  if (!st && !(maxClouds != 0 && out.size() >= maxClouds && !progress.cancelled())) {
    return st.error();
  }
  return out;
}

}  // namespace traverse
