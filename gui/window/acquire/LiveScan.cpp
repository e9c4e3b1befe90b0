#include "LiveScan.hpp"

#include <cmath>

#include "io/messages/Messages.hpp"
#include "io/messages/RosSerialization.hpp"
#include "slam/PacketSweeps.hpp"

namespace traverse::gui {

Result<PointCloud> liveScanCloud(const std::string& topic, const std::vector<std::uint8_t>& bytes) {
  if (topic == "/velodyne_packets") {
    auto sweep = slam::packetSweep(bytes.data(), bytes.size());
    if (!sweep) return sweep.error();
    return std::move(sweep->cloud);
  }
  auto scan = ros::decode<msg::LaserScan>(bytes);
  if (!scan) return scan.error();
  PointCloud cloud;
  const bool intensity = scan->intensities.size() == scan->ranges.size();
  if (intensity) cloud.setFields(kIntensity);
  for (std::size_t i = 0; i < scan->ranges.size(); ++i) {
    const float r = scan->ranges[i];
    if (!std::isfinite(r) || r < scan->rangeMin || r > scan->rangeMax) continue;
    const float a = scan->angleMin + static_cast<float>(i) * scan->angleIncrement;
    cloud.positions.emplace_back(r * std::cos(a), r * std::sin(a), 0.0f);
    if (intensity) cloud.intensity.push_back(scan->intensities[i]);
  }
  return cloud;
}

}  // namespace traverse::gui
