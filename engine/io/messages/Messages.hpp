#pragma once
// ROS message types Traverse reads and writes, as plain structs (field names as in the
// .msg files, in camelCase). Serialisation lives beside this header: ROS1 (bag v2.0) in
// RosSerialization.hpp, ROS 2 CDR in engine/io/rosbag2.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace traverse::msg {

struct Time {
  std::uint32_t sec = 0;
  std::uint32_t nsec = 0;
  double toSec() const { return sec + nsec * 1e-9; }
  std::uint64_t toNsec() const { return sec * 1000000000ull + nsec; }
  static Time fromNsec(std::uint64_t ns) {
    return {static_cast<std::uint32_t>(ns / 1000000000ull),
            static_cast<std::uint32_t>(ns % 1000000000ull)};
  }
  // `seconds` (since 1970, or a simulation's clock) rounded to the nanosecond; before 0: 0.
  static Time fromSec(double seconds) {
    return fromNsec(static_cast<std::uint64_t>(std::llround(std::max(0.0, seconds) * 1e9)));
  }
  bool operator==(const Time& o) const { return sec == o.sec && nsec == o.nsec; }
  bool operator<(const Time& o) const { return toNsec() < o.toNsec(); }
};

struct Header {
  std::uint32_t seq = 0;  // ROS1 only; ROS 2 has no seq
  Time stamp;
  std::string frameId;
};

// sensor_msgs/PointField datatypes
enum PointFieldType : std::uint8_t {
  kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6, kFloat32 = 7,
  kFloat64 = 8
};

struct PointField {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = kFloat32;
  std::uint32_t count = 1;
};

struct PointCloud2 {
  Header header;
  std::uint32_t height = 1;
  std::uint32_t width = 0;
  std::vector<PointField> fields;
  bool isBigendian = false;
  std::uint32_t pointStep = 0;
  std::uint32_t rowStep = 0;
  std::vector<std::uint8_t> data;
  bool isDense = true;
};

struct LaserScan {
  Header header;
  float angleMin = 0, angleMax = 0, angleIncrement = 0;  // [rad]
  float timeIncrement = 0, scanTime = 0;                 // [s]
  float rangeMin = 0, rangeMax = 0;                      // [m]
  std::vector<float> ranges;
  std::vector<float> intensities;
};

struct Image {
  Header header;
  std::uint32_t height = 0, width = 0;
  std::string encoding;  // "rgb8", "bgr8", "mono8", ...
  std::uint8_t isBigendian = 0;
  std::uint32_t step = 0;
  std::vector<std::uint8_t> data;
};

struct CompressedImage {
  Header header;
  std::string format;  // "jpeg", "png"
  std::vector<std::uint8_t> data;
};

struct Vector3 {
  double x = 0, y = 0, z = 0;
};
struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
};

struct Imu {
  Header header;
  Quaternion orientation;
  std::array<double, 9> orientationCovariance{};
  Vector3 angularVelocity;  // [rad/s]
  std::array<double, 9> angularVelocityCovariance{};
  Vector3 linearAcceleration;  // [m/s^2]
  std::array<double, 9> linearAccelerationCovariance{};
};

struct Odometry {
  Header header;
  std::string childFrameId;
  Vector3 position;
  Quaternion orientation;
  std::array<double, 36> poseCovariance{};
  Vector3 linearVelocity;
  Vector3 angularVelocity;
  std::array<double, 36> twistCovariance{};
};

// geometry_msgs/Transform: a rigid transform, translation [m] then unit quaternion (x y z w).
struct Transform {
  Vector3 translation;
  Quaternion rotation;
};

// geometry_msgs/TransformStamped: T_parent_child with parent = header.frameId and child =
// childFrameId (a point in the child frame, mapped into the parent frame).
struct TransformStamped {
  Header header;
  std::string childFrameId;
  Transform transform;
};

// tf2_msgs/TFMessage: what /tf and /tf_static carry (tf/tfMessage has the same layout).
struct TFMessage {
  std::vector<TransformStamped> transforms;
};

// velodyne_msgs/VelodynePacket: one 1206-byte UDP payload with its receive time.
struct VelodynePacket {
  Time stamp;
  std::array<std::uint8_t, 1206> data{};
};

struct VelodyneScan {
  Header header;
  std::vector<VelodynePacket> packets;
};

}  // namespace traverse::msg
