#pragma once
// The live view's cloud of one recorded message: a velodyne_msgs/VelodyneScan
// (/velodyne_packets: one revolution, decoded as the SLAM decodes it) or a
// sensor_msgs/LaserScan (a Hokuyo's or an RPLidar's scan as points at z = 0, intensity where
// the scan has it), in the sensor's frame [m]. Pure: bytes in, points out (any thread).
#include <cstdint>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"

namespace traverse::gui {

// `topic` "/velodyne_packets" holds VelodyneScans; any other a LaserScan. Format error for
// bytes that are no such message.
Result<PointCloud> liveScanCloud(const std::string& topic, const std::vector<std::uint8_t>& bytes);

}  // namespace traverse::gui
