// ROS1 serialisation of the Messages.hpp structs. The field order follows the .msg files;
// nested messages (Header, Pose, Twist, ...) are flattened in place as ROS1 does.
// Assumes a little-endian host (x86-64, arm64), like the ROS1 wire format itself.
#include "io/messages/RosSerialization.hpp"

#include <algorithm>

#include "io/messages/WireFormat.hpp"

namespace traverse::ros {
namespace {

using wire::Reader;
using wire::Writer;

void readTime(Reader& r, msg::Time& t) {
  t.sec = r.u32();
  t.nsec = r.u32();
}
void writeTime(Writer& w, const msg::Time& t) {
  w.u32(t.sec);
  w.u32(t.nsec);
}
void readHeader(Reader& r, msg::Header& h) {
  h.seq = r.u32();
  readTime(r, h.stamp);
  h.frameId = r.string();
}
void writeHeader(Writer& w, const msg::Header& h) {
  w.u32(h.seq);
  writeTime(w, h.stamp);
  w.string(h.frameId);
}
void readVec3(Reader& r, msg::Vector3& v) {
  v.x = r.f64();
  v.y = r.f64();
  v.z = r.f64();
}
void writeVec3(Writer& w, const msg::Vector3& v) {
  w.f64(v.x);
  w.f64(v.y);
  w.f64(v.z);
}
void readQuat(Reader& r, msg::Quaternion& q) {
  q.x = r.f64();
  q.y = r.f64();
  q.z = r.f64();
  q.w = r.f64();
}
void writeQuat(Writer& w, const msg::Quaternion& q) {
  w.f64(q.x);
  w.f64(q.y);
  w.f64(q.z);
  w.f64(q.w);
}
template <std::size_t N>
void readDoubles(Reader& r, std::array<double, N>& a) {
  for (double& d : a) d = r.f64();
}
template <std::size_t N>
void writeDoubles(Writer& w, const std::array<double, N>& a) {
  for (double d : a) w.f64(d);
}

template <class M>
Result<M> finish(Reader& r, M&& m) {
  const TypeInfo& info = typeInfo<std::decay_t<M>>();
  if (!r.ok()) return Error::format(info.type + " message is truncated or has a corrupt length");
  if (!r.atEnd()) {
    return Error::format(info.type + " message has " + std::to_string(r.remaining()) +
                         " unexpected trailing bytes (wrong message type?)");
  }
  return std::forward<M>(m);
}

}  // namespace

Result<msg::Header> decodeHeader(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size);
  msg::Header h;
  readHeader(r, h);
  if (!r.ok()) return Error::format("message is too short for a std_msgs/Header");
  return h;
}

// --- PointCloud2 ---
template <>
std::vector<std::uint8_t> encode(const msg::PointCloud2& m) {
  std::vector<std::uint8_t> out;
  out.reserve(64 + m.data.size() + m.fields.size() * 24);
  Writer w(out);
  writeHeader(w, m.header);
  w.u32(m.height);
  w.u32(m.width);
  w.u32(static_cast<std::uint32_t>(m.fields.size()));
  for (const auto& f : m.fields) {
    w.string(f.name);
    w.u32(f.offset);
    w.u8(f.datatype);
    w.u32(f.count);
  }
  w.u8(m.isBigendian ? 1 : 0);
  w.u32(m.pointStep);
  w.u32(m.rowStep);
  w.podVector(m.data);
  w.u8(m.isDense ? 1 : 0);
  return out;
}
template <>
Result<msg::PointCloud2> decode(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size);
  msg::PointCloud2 m;
  readHeader(r, m.header);
  m.height = r.u32();
  m.width = r.u32();
  const std::uint32_t nFields = r.u32();
  // Each field takes at least 13 bytes, which bounds the reservation by the input size.
  if (nFields > r.remaining() / 13) {
    return Error::format("sensor_msgs/PointCloud2 message declares more fields than it holds");
  }
  m.fields.resize(nFields);
  for (auto& f : m.fields) {
    f.name = r.string();
    f.offset = r.u32();
    f.datatype = r.u8();
    f.count = r.u32();
  }
  m.isBigendian = r.u8() != 0;
  m.pointStep = r.u32();
  m.rowStep = r.u32();
  r.podArray(m.data, r.u32());
  m.isDense = r.u8() != 0;
  return finish(r, std::move(m));
}

// --- LaserScan ---
template <>
std::vector<std::uint8_t> encode(const msg::LaserScan& m) {
  std::vector<std::uint8_t> out;
  Writer w(out);
  writeHeader(w, m.header);
  for (float v : {m.angleMin, m.angleMax, m.angleIncrement, m.timeIncrement, m.scanTime,
                  m.rangeMin, m.rangeMax})
    w.f32(v);
  w.podVector(m.ranges);
  w.podVector(m.intensities);
  return out;
}
template <>
Result<msg::LaserScan> decode(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size);
  msg::LaserScan m;
  readHeader(r, m.header);
  for (float* v : {&m.angleMin, &m.angleMax, &m.angleIncrement, &m.timeIncrement, &m.scanTime,
                   &m.rangeMin, &m.rangeMax})
    *v = r.f32();
  m.ranges = r.podVector<float>();
  m.intensities = r.podVector<float>();
  return finish(r, std::move(m));
}

// --- Image ---
template <>
std::vector<std::uint8_t> encode(const msg::Image& m) {
  std::vector<std::uint8_t> out;
  out.reserve(64 + m.encoding.size() + m.data.size());
  Writer w(out);
  writeHeader(w, m.header);
  w.u32(m.height);
  w.u32(m.width);
  w.string(m.encoding);
  w.u8(m.isBigendian);
  w.u32(m.step);
  w.podVector(m.data);
  return out;
}
template <>
Result<msg::Image> decode(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size);
  msg::Image m;
  readHeader(r, m.header);
  m.height = r.u32();
  m.width = r.u32();
  m.encoding = r.string();
  m.isBigendian = r.u8();
  m.step = r.u32();
  r.podArray(m.data, r.u32());
  return finish(r, std::move(m));
}

// --- CompressedImage ---
template <>
std::vector<std::uint8_t> encode(const msg::CompressedImage& m) {
  std::vector<std::uint8_t> out;
  Writer w(out);
  writeHeader(w, m.header);
  w.string(m.format);
  w.podVector(m.data);
  return out;
}
template <>
Result<msg::CompressedImage> decode(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size);
  msg::CompressedImage m;
  readHeader(r, m.header);
  m.format = r.string();
  r.podArray(m.data, r.u32());
  return finish(r, std::move(m));
}

// --- Imu ---
template <>
std::vector<std::uint8_t> encode(const msg::Imu& m) {
  std::vector<std::uint8_t> out;
  Writer w(out);
  writeHeader(w, m.header);
  writeQuat(w, m.orientation);
  writeDoubles(w, m.orientationCovariance);
  writeVec3(w, m.angularVelocity);
  writeDoubles(w, m.angularVelocityCovariance);
  writeVec3(w, m.linearAcceleration);
  writeDoubles(w, m.linearAccelerationCovariance);
  return out;
}
template <>
Result<msg::Imu> decode(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size);
  msg::Imu m;
  readHeader(r, m.header);
  readQuat(r, m.orientation);
  readDoubles(r, m.orientationCovariance);
  readVec3(r, m.angularVelocity);
  readDoubles(r, m.angularVelocityCovariance);
  readVec3(r, m.linearAcceleration);
  readDoubles(r, m.linearAccelerationCovariance);
  return finish(r, std::move(m));
}

// --- Odometry (nav_msgs): header, child_frame_id, PoseWithCovariance, TwistWithCovariance
template <>
std::vector<std::uint8_t> encode(const msg::Odometry& m) {
  std::vector<std::uint8_t> out;
  Writer w(out);
  writeHeader(w, m.header);
  w.string(m.childFrameId);
  writeVec3(w, m.position);
  writeQuat(w, m.orientation);
  writeDoubles(w, m.poseCovariance);
  writeVec3(w, m.linearVelocity);
  writeVec3(w, m.angularVelocity);
  writeDoubles(w, m.twistCovariance);
  return out;
}
template <>
Result<msg::Odometry> decode(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size);
  msg::Odometry m;
  readHeader(r, m.header);
  m.childFrameId = r.string();
  readVec3(r, m.position);
  readQuat(r, m.orientation);
  readDoubles(r, m.poseCovariance);
  readVec3(r, m.linearVelocity);
  readVec3(r, m.angularVelocity);
  readDoubles(r, m.twistCovariance);
  return finish(r, std::move(m));
}

// --- VelodyneScan (velodyne_msgs): header, VelodynePacket[] {time stamp, uint8[1206] data}
template <>
std::vector<std::uint8_t> encode(const msg::VelodyneScan& m) {
  std::vector<std::uint8_t> out;
  out.reserve(64 + m.packets.size() * 1214);
  Writer w(out);
  writeHeader(w, m.header);
  w.u32(static_cast<std::uint32_t>(m.packets.size()));
  for (const auto& p : m.packets) {
    writeTime(w, p.stamp);
    w.bytes(p.data.data(), p.data.size());
  }
  return out;
}
template <>
Result<msg::VelodyneScan> decode(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size);
  msg::VelodyneScan m;
  readHeader(r, m.header);
  const std::uint32_t n = r.u32();
  constexpr std::size_t kPacketBytes = 8 + 1206;
  if (n > r.remaining() / kPacketBytes) {
    return Error::format("velodyne_msgs/VelodyneScan message declares " + std::to_string(n) +
                         " packets but holds fewer");
  }
  m.packets.resize(n);
  for (auto& p : m.packets) {
    readTime(r, p.stamp);
    if (r.take(p.data.size())) {
      std::memcpy(p.data.data(), data + r.offset() - p.data.size(), p.data.size());
    }
  }
  return finish(r, std::move(m));
}

// --- TFMessage (tf2_msgs): geometry_msgs/TransformStamped[] {header, child_frame_id,
// Transform {Vector3 translation, Quaternion rotation}}
template <>
std::vector<std::uint8_t> encode(const msg::TFMessage& m) {
  std::vector<std::uint8_t> out;
  Writer w(out);
  w.u32(static_cast<std::uint32_t>(m.transforms.size()));
  for (const auto& t : m.transforms) {
    writeHeader(w, t.header);
    w.string(t.childFrameId);
    writeVec3(w, t.transform.translation);
    writeQuat(w, t.transform.rotation);
  }
  return out;
}
template <>
Result<msg::TFMessage> decode(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size);
  msg::TFMessage m;
  const std::uint32_t n = r.u32();
  // A transform takes at least 76 bytes (two empty strings), which bounds the reservation.
  constexpr std::size_t kMinTransformBytes = 4 + 8 + 4 + 4 + 7 * 8;
  if (n > r.remaining() / kMinTransformBytes) {
    return Error::format("tf2_msgs/TFMessage message declares " + std::to_string(n) +
                         " transforms but holds fewer");
  }
  m.transforms.resize(n);
  for (auto& t : m.transforms) {
    readHeader(r, t.header);
    t.childFrameId = r.string();
    readVec3(r, t.transform.translation);
    readQuat(r, t.transform.rotation);
  }
  return finish(r, std::move(m));
}

const TypeInfo& stringTypeInfo() {
  static const TypeInfo info{"std_msgs/String", "992ce8a1687cec8c8bd883ec73ca41d1", "string data\n"};
  return info;
}

std::vector<std::uint8_t> encodeString(const std::string& text) {
  std::vector<std::uint8_t> out(4 + text.size());
  const auto n = static_cast<std::uint32_t>(text.size());
  for (std::size_t i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(n >> (8 * i));
  std::copy(text.begin(), text.end(), out.begin() + 4);
  return out;
}

Result<std::string> decodeString(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size);
  std::string text = r.string();
  if (!r.ok()) return Error::format("a std_msgs/String message is cut short");
  if (r.remaining() != 0) return Error::format("a std_msgs/String message runs past its text");
  return text;
}

}  // namespace traverse::ros
