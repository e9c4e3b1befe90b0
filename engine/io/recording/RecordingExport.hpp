#pragma once
// Writes a ROS 1 bag's recording in another format, message for message, with the same
// receive times:
//   "mcap"    an MCAP file (io/mcap McapWriter: profile ros2, CDR messages, ros2msg schemas),
//   "rosbag2" a ROS 2 bag folder with sqlite3 storage (io/rosbag2 Rosbag2Writer),
//   "pcap"    a VeloView-style pcap of the VelodyneScan packets (each packet at its own
//             stamp, UDP 127.0.0.1:2368 to 127.0.0.1:2368: readers pick them by port).
// ROS 2 formats carry the types with a CDR encoder (sensor_msgs/PointCloud2, sensor_msgs/Imu,
// sensor_msgs/LaserScan, std_msgs/String (the recorder's events),
// velodyne_msgs/VelodyneScan); other topics are left out and listed in the report, as are
// all but the packets in a pcap. Deterministic; reads the bag once.
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse {

struct ExportSettings {
  std::string format = "mcap";       // mcap, rosbag2, pcap
  std::string compression = "zstd";  // mcap chunks: zstd, lz4, none
};

struct ExportReport {
  std::string path;
  std::size_t messages = 0;              // written (pcap: packets)
  std::vector<std::string> topics;       // written
  std::vector<std::string> leftOut;      // "TOPIC (TYPE)" not carried by the format
};

Result<ExportReport> exportRecording(const std::string& bagPath, const std::string& outPath,
                                     const ExportSettings& settings,
                                     const Progress& progress = Progress::none());

}  // namespace traverse
