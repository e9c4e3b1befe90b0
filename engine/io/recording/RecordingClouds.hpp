#pragma once
// The sweeps of any recording (Recording.hpp) as point clouds for viewing, like
// readBagClouds for ROS 1 bags: every sensor_msgs/PointCloud2 message (any encoding), or,
// when the recording has none, every velodyne_msgs/VelodyneScan (a pcap's sweeps included)
// decoded with the VLP-16 table of sensors/Vlp16Decoder. Each cloud is in its sensor frame,
// stamped with its header stamp (a VelodyneScan: its first packet's).
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "io/bag/BagClouds.hpp"

namespace traverse {

// `maxClouds` 0: no limit.
Result<std::vector<StampedCloud>> readRecordingClouds(const std::string& path,
                                                      std::size_t maxClouds = 0,
                                                      const Progress& progress = Progress::none());

}  // namespace traverse
