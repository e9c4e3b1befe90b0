#pragma once
// Writing OMG CDR (XCDR1, little endian) as ROS 2 serialises messages: the 4-byte
// encapsulation header 00 01 00 00, then each primitive aligned to min(size, 8) relative to
// the end of the header (the mirror of CdrReader). And the encoders of the messages Traverse
// writes to ROS 2 bags, with their ROS 2 definitions for MCAP schemas. Thread-safe (no state
// shared).
#include <cstdint>
#include <string>
#include <vector>

#include "io/messages/Messages.hpp"

namespace traverse::rosbag2 {

class CdrWriter {
 public:
  CdrWriter();
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void boolean(bool v) { u8(v ? 1 : 0); }
  void u32(std::uint32_t v) { put(&v, 4); }
  void i32(std::int32_t v) { put(&v, 4); }
  void f32(float v) { put(&v, 4); }
  void f64(double v) { put(&v, 8); }
  void string(const std::string& s);  // length with the NUL, the bytes, the NUL
  void bytes(const std::uint8_t* p, std::size_t n) { bytes_.insert(bytes_.end(), p, p + n); }
  void byteSequence(const std::vector<std::uint8_t>& b);
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  void put(const void* v, std::size_t n);  // aligned, little endian (the host's: x86/ARM LE)
  std::vector<std::uint8_t> bytes_;
};

std::vector<std::uint8_t> encodeVelodyneScan(const msg::VelodyneScan& m);
std::vector<std::uint8_t> encodePointCloud2(const msg::PointCloud2& m);
std::vector<std::uint8_t> encodeImu(const msg::Imu& m);
std::vector<std::uint8_t> encodeLaserScan(const msg::LaserScan& m);
std::vector<std::uint8_t> encodeString(const std::string& data);  // std_msgs/msg/String

// "sensor_msgs/PointCloud2" -> "sensor_msgs/msg/PointCloud2" (names already in ROS 2 form
// are returned as they are).
std::string ros2TypeName(const std::string& ros1Type);

// The ros2msg definition text (the type's .msg, then each dependency after a line of '='
// and "MSG: pkg/msg/Type", as rosbag2 writes MCAP schemas) of the types above; empty for
// others.
std::string ros2Definition(const std::string& ros2Type);

}  // namespace traverse::rosbag2
