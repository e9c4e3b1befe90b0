#pragma once
// Writes a ROS1 bag of RoomScan sweeps as sensor_msgs/PointCloud2 on /velodyne_points, with
// the engine's BagWriter and PointCloud2 encoder: the sensor walks 0.5 m along the room per
// sweep, one sweep every 0.1 s. Returns the clouds written (in the sensor frame).
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"

namespace traverse::gui::test {

Result<std::vector<PointCloud>> writeScanBag(const std::string& path, int sweeps);

}  // namespace traverse::gui::test
