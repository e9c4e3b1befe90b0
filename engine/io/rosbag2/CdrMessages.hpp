#pragma once
// ROS 2 CDR decoding of the messages Traverse reads from rosbag2 files, into the plain
// structs of io/messages/Messages.hpp. Every decoder checks bounds and fails with a Format
// error naming `what` (e.g. "/velodyne_packets message 3") on corrupt or truncated data;
// trailing bytes after the message are ignored (CDR pads to 4). Thread-safe (no state).
//
// ROS 2 differences from ROS 1: Header has no seq (left 0); Time is {int32 sec, uint32
// nanosec} (negative seconds are rejected); Imu covariances are fixed double[9].
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/Result.hpp"
#include "io/messages/Messages.hpp"

namespace traverse::rosbag2 {

// velodyne_msgs/msg/VelodyneScan
Result<msg::VelodyneScan> decodeVelodyneScan(const std::uint8_t* data, std::size_t size,
                                             const std::string& what = "VelodyneScan message");
// sensor_msgs/msg/PointCloud2 (also checks that data holds row_step × height bytes)
Result<msg::PointCloud2> decodePointCloud2(const std::uint8_t* data, std::size_t size,
                                           const std::string& what = "PointCloud2 message");
// sensor_msgs/msg/LaserScan
Result<msg::LaserScan> decodeLaserScan(const std::uint8_t* data, std::size_t size,
                                       const std::string& what = "LaserScan message");
// sensor_msgs/msg/Imu
Result<msg::Imu> decodeImu(const std::uint8_t* data, std::size_t size,
                           const std::string& what = "Imu message");

}  // namespace traverse::rosbag2
