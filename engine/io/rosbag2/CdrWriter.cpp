#include "io/rosbag2/CdrWriter.hpp"

#include <cstring>

namespace traverse::rosbag2 {

static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE floats expected");

CdrWriter::CdrWriter() : bytes_{0x00, 0x01, 0x00, 0x00} {}

void CdrWriter::put(const void* v, std::size_t n) {
  const std::size_t align = n < 8 ? n : 8;
  while ((bytes_.size() - 4) % align != 0) bytes_.push_back(0);
  const auto* p = static_cast<const std::uint8_t*>(v);
  bytes_.insert(bytes_.end(), p, p + n);
}

void CdrWriter::string(const std::string& s) {
  u32(static_cast<std::uint32_t>(s.size() + 1));
  bytes(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  u8(0);
}

void CdrWriter::byteSequence(const std::vector<std::uint8_t>& b) {
  u32(static_cast<std::uint32_t>(b.size()));
  bytes(b.data(), b.size());
}

namespace {

void time(CdrWriter& w, const msg::Time& t) {
  w.i32(static_cast<std::int32_t>(t.sec));
  w.u32(t.nsec);
}

void header(CdrWriter& w, const msg::Header& h) {
  time(w, h.stamp);
  w.string(h.frameId);
}

void vector3(CdrWriter& w, const msg::Vector3& v) {
  w.f64(v.x);
  w.f64(v.y);
  w.f64(v.z);
}

const char* kHeaderDef =
    "builtin_interfaces/Time stamp\n"
    "string frame_id\n";
const char* kTimeDef =
    "int32 sec\n"
    "uint32 nanosec\n";

std::string dependency(const std::string& type, const std::string& text) {
  return "\n================================================================================\n"
         "MSG: " + type + "\n" + text;
}

std::string withHeader(const std::string& body, const std::string& more = {}) {
  return body + more + dependency("std_msgs/Header", kHeaderDef) +
         dependency("builtin_interfaces/Time", kTimeDef);
}

}  // namespace

std::vector<std::uint8_t> encodeVelodyneScan(const msg::VelodyneScan& m) {
  CdrWriter w;
  header(w, m.header);
  w.u32(static_cast<std::uint32_t>(m.packets.size()));
  for (const auto& p : m.packets) {
    time(w, p.stamp);
    w.bytes(p.data.data(), p.data.size());
  }
  return w.take();
}

std::vector<std::uint8_t> encodePointCloud2(const msg::PointCloud2& m) {
  CdrWriter w;
  header(w, m.header);
  w.u32(m.height);
  w.u32(m.width);
  w.u32(static_cast<std::uint32_t>(m.fields.size()));
  for (const auto& f : m.fields) {
    w.string(f.name);
    w.u32(f.offset);
    w.u8(f.datatype);
    w.u32(f.count);
  }
  w.boolean(m.isBigendian);
  w.u32(m.pointStep);
  w.u32(m.rowStep);
  w.byteSequence(m.data);
  w.boolean(m.isDense);
  return w.take();
}

std::vector<std::uint8_t> encodeImu(const msg::Imu& m) {
  CdrWriter w;
  header(w, m.header);
  w.f64(m.orientation.x);
  w.f64(m.orientation.y);
  w.f64(m.orientation.z);
  w.f64(m.orientation.w);
  for (double d : m.orientationCovariance) w.f64(d);
  vector3(w, m.angularVelocity);
  for (double d : m.angularVelocityCovariance) w.f64(d);
  vector3(w, m.linearAcceleration);
  for (double d : m.linearAccelerationCovariance) w.f64(d);
  return w.take();
}

std::vector<std::uint8_t> encodeLaserScan(const msg::LaserScan& m) {
  CdrWriter w;
  header(w, m.header);
  for (float f : {m.angleMin, m.angleMax, m.angleIncrement, m.timeIncrement, m.scanTime,
                  m.rangeMin, m.rangeMax}) {
    w.f32(f);
  }
  for (const auto* v : {&m.ranges, &m.intensities}) {
    w.u32(static_cast<std::uint32_t>(v->size()));
    for (float f : *v) w.f32(f);
  }
  return w.take();
}

std::vector<std::uint8_t> encodeString(const std::string& data) {
  CdrWriter w;
  w.string(data);
  return w.take();
}

std::string ros2TypeName(const std::string& type) {
  const auto slash = type.find('/');
  if (slash == std::string::npos || type.find("/msg/") != std::string::npos) return type;
  return type.substr(0, slash) + "/msg" + type.substr(slash);
}

std::string ros2Definition(const std::string& type) {
  if (type == "sensor_msgs/msg/PointCloud2") {
    return withHeader(
        "std_msgs/Header header\n"
        "uint32 height\n"
        "uint32 width\n"
        "PointField[] fields\n"
        "bool is_bigendian\n"
        "uint32 point_step\n"
        "uint32 row_step\n"
        "uint8[] data\n"
        "bool is_dense\n",
        dependency("sensor_msgs/PointField",
                   "uint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\nuint8 UINT16=4\n"
                   "uint8 INT32=5\nuint8 UINT32=6\nuint8 FLOAT32=7\nuint8 FLOAT64=8\n"
                   "string name\nuint32 offset\nuint8 datatype\nuint32 count\n"));
  }
  if (type == "velodyne_msgs/msg/VelodyneScan") {
    return withHeader("std_msgs/Header header\nVelodynePacket[] packets\n",
                      dependency("velodyne_msgs/VelodynePacket",
                                 "builtin_interfaces/Time stamp\nuint8[1206] data\n"));
  }
  if (type == "sensor_msgs/msg/LaserScan") {
    return withHeader(
        "std_msgs/Header header\n"
        "float32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
        "float32 time_increment\nfloat32 scan_time\n"
        "float32 range_min\nfloat32 range_max\n"
        "float32[] ranges\nfloat32[] intensities\n",
        "");
  }
  if (type == "std_msgs/msg/String") return "string data\n";
  if (type == "sensor_msgs/msg/Imu") {
    return withHeader(
        "std_msgs/Header header\n"
        "geometry_msgs/Quaternion orientation\n"
        "float64[9] orientation_covariance\n"
        "geometry_msgs/Vector3 angular_velocity\n"
        "float64[9] angular_velocity_covariance\n"
        "geometry_msgs/Vector3 linear_acceleration\n"
        "float64[9] linear_acceleration_covariance\n",
        dependency("geometry_msgs/Quaternion",
                   "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n") +
            dependency("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"));
  }
  return {};
}

}  // namespace traverse::rosbag2
