#include "io/rosbag2/CdrMessages.hpp"

#include "io/rosbag2/CdrReader.hpp"

namespace traverse::rosbag2 {
namespace {

msg::Time readTime(CdrReader& r) {
  const std::int32_t sec = r.i32();
  const std::uint32_t nsec = r.u32();
  if (sec < 0) r.fail("has a negative time stamp");
  if (nsec >= 1000000000u) r.fail("has a time stamp with nanosec >= 1e9");
  return {static_cast<std::uint32_t>(sec), nsec};
}

msg::Header readHeader(CdrReader& r) {
  msg::Header h;
  h.stamp = readTime(r);
  h.frameId = r.string();
  return h;
}

msg::Vector3 readVector3(CdrReader& r) {
  msg::Vector3 v;
  v.x = r.f64();
  v.y = r.f64();
  v.z = r.f64();
  return v;
}

template <std::size_t N>
void readDoubles(CdrReader& r, std::array<double, N>& out) {
  for (auto& d : out) d = r.f64();
}

template <class T>
Result<T> finish(const CdrReader& r, T value) {
  if (r.failed()) return r.status().error();
  return value;
}

}  // namespace

Result<msg::VelodyneScan> decodeVelodyneScan(const std::uint8_t* data, std::size_t size,
                                             const std::string& what) {
  CdrReader r(data, size, what);
  msg::VelodyneScan scan;
  scan.header = readHeader(r);
  // Each packet is at least 8 (stamp) + 1206 (data) bytes.
  const std::uint32_t n = r.sequenceLength(8 + 1206);
  scan.packets.resize(n);
  for (std::uint32_t i = 0; i < n && !r.failed(); ++i) {
    scan.packets[i].stamp = readTime(r);
    r.bytes(scan.packets[i].data.data(), scan.packets[i].data.size());
  }
  return finish(r, std::move(scan));
}

Result<msg::PointCloud2> decodePointCloud2(const std::uint8_t* data, std::size_t size,
                                           const std::string& what) {
  CdrReader r(data, size, what);
  msg::PointCloud2 pc;
  pc.header = readHeader(r);
  pc.height = r.u32();
  pc.width = r.u32();
  const std::uint32_t nf = r.sequenceLength(4 + 4 + 1 + 4);  // empty name, offset, type, count
  for (std::uint32_t i = 0; i < nf && !r.failed(); ++i) {
    msg::PointField f;
    f.name = r.string();
    f.offset = r.u32();
    f.datatype = r.u8();
    f.count = r.u32();
    if (f.datatype < msg::kInt8 || f.datatype > msg::kFloat64) {
      r.fail("has field '" + f.name + "' of unknown datatype " + std::to_string(f.datatype));
    }
    pc.fields.push_back(std::move(f));
  }
  pc.isBigendian = r.boolean();
  pc.pointStep = r.u32();
  pc.rowStep = r.u32();
  pc.data = r.byteSequence();
  pc.isDense = r.boolean();
  if (!r.failed() && static_cast<std::uint64_t>(pc.rowStep) * pc.height > pc.data.size()) {
    r.fail("has " + std::to_string(pc.data.size()) + " data bytes, fewer than row_step × height");
  }
  if (!r.failed() && static_cast<std::uint64_t>(pc.pointStep) * pc.width > pc.rowStep) {
    r.fail("has point_step × width larger than row_step");
  }
  return finish(r, std::move(pc));
}

Result<msg::LaserScan> decodeLaserScan(const std::uint8_t* data, std::size_t size,
                                       const std::string& what) {
  CdrReader r(data, size, what);
  msg::LaserScan s;
  s.header = readHeader(r);
  s.angleMin = r.f32();
  s.angleMax = r.f32();
  s.angleIncrement = r.f32();
  s.timeIncrement = r.f32();
  s.scanTime = r.f32();
  s.rangeMin = r.f32();
  s.rangeMax = r.f32();
  s.ranges = r.floatSequence();
  s.intensities = r.floatSequence();
  return finish(r, std::move(s));
}

Result<msg::Imu> decodeImu(const std::uint8_t* data, std::size_t size, const std::string& what) {
  CdrReader r(data, size, what);
  msg::Imu m;
  m.header = readHeader(r);
  m.orientation.x = r.f64();
  m.orientation.y = r.f64();
  m.orientation.z = r.f64();
  m.orientation.w = r.f64();
  readDoubles(r, m.orientationCovariance);
  m.angularVelocity = readVector3(r);
  readDoubles(r, m.angularVelocityCovariance);
  m.linearAcceleration = readVector3(r);
  readDoubles(r, m.linearAccelerationCovariance);
  return finish(r, std::move(m));
}

}  // namespace traverse::rosbag2
