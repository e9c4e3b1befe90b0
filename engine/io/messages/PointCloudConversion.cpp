// PointCloud2 field access is by (offset, datatype) per point; each field is converted to a
// double with one switch per value, which is plenty fast for sensor-sized clouds (~1 µs per
// 50 points) and handles every datatype and endianness uniformly.
#include "io/messages/PointCloudConversion.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

namespace traverse::ros {
namespace {

std::size_t typeSize(std::uint8_t t) {
  switch (t) {
    case msg::kInt8: case msg::kUint8: return 1;
    case msg::kInt16: case msg::kUint16: return 2;
    case msg::kInt32: case msg::kUint32: case msg::kFloat32: return 4;
    case msg::kFloat64: return 8;
    default: return 0;
  }
}

struct FieldAccess {
  std::uint32_t offset = 0;
  std::uint8_t type = 0;
  bool swap = false;

  template <class T>
  T load(const std::uint8_t* p) const {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, p + offset, sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  double read(const std::uint8_t* p) const {
    switch (type) {
      case msg::kInt8: return load<std::int8_t>(p);
      case msg::kUint8: return load<std::uint8_t>(p);
      case msg::kInt16: return load<std::int16_t>(p);
      case msg::kUint16: return load<std::uint16_t>(p);
      case msg::kInt32: return load<std::int32_t>(p);
      case msg::kUint32: return load<std::uint32_t>(p);
      case msg::kFloat32: return load<float>(p);
      default: return load<double>(p);
    }
  }
};

bool isInteger(std::uint8_t t) { return t >= msg::kInt8 && t <= msg::kUint32; }

Result<std::optional<FieldAccess>> findField(const msg::PointCloud2& m, const std::string& name) {
  for (const auto& f : m.fields) {
    if (f.name != name) continue;
    const std::size_t size = typeSize(f.datatype);
    if (size == 0) {
      return Error::format("PointCloud2 field '" + name + "' has unknown datatype " +
                           std::to_string(f.datatype));
    }
    if (static_cast<std::uint64_t>(f.offset) + size > m.pointStep) {
      return Error::format("PointCloud2 field '" + name + "' lies outside point_step " +
                           std::to_string(m.pointStep));
    }
    return std::optional<FieldAccess>(FieldAccess{f.offset, f.datatype, m.isBigendian});
  }
  return std::optional<FieldAccess>();
}

Status checkLayout(const msg::PointCloud2& m) {
  const std::uint64_t rowBytes = static_cast<std::uint64_t>(m.width) * m.pointStep;
  if (m.height > 0 && m.width > 0 && m.rowStep < rowBytes) {
    return Error::format("PointCloud2 row_step " + std::to_string(m.rowStep) +
                         " is smaller than width x point_step");
  }
  if (m.height == 0 || m.width == 0) return {};
  const std::uint64_t need = static_cast<std::uint64_t>(m.height - 1) * m.rowStep + rowBytes;
  if (need > m.data.size()) {
    return Error::format("PointCloud2 data holds " + std::to_string(m.data.size()) +
                         " bytes but its layout needs " + std::to_string(need));
  }
  return {};
}

struct Accessors {
  FieldAccess x, y, z;
  std::optional<FieldAccess> intensity, ring, time;
  double timeScale = 1.0;
};

Result<Accessors> makeAccessors(const msg::PointCloud2& m) {
  Accessors a;
  FieldAccess* xyz[3] = {&a.x, &a.y, &a.z};
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    auto f = findField(m, names[i]);
    if (!f.ok()) return f.error();
    if (!*f) return Error::format(std::string("PointCloud2 has no '") + names[i] + "' field");
    *xyz[i] = **f;
  }
  auto intensity = findField(m, "intensity");
  auto ring = findField(m, "ring");
  auto time = findField(m, "time");
  auto t = findField(m, "t");
  for (auto* r : {&intensity, &ring, &time, &t}) {
    if (!r->ok()) return r->error();
  }
  a.intensity = *intensity;
  if (*ring && isInteger((*ring)->type)) a.ring = *ring;
  if (*time) {
    a.time = *time;
  } else if (*t && isInteger((*t)->type)) {
    a.time = *t;  // Ouster: nanoseconds from the start of the scan
    a.timeScale = 1e-9;
  }
  return a;
}

}  // namespace

Result<PointCloud> toPointCloud(const msg::PointCloud2& m) {
  TRAVERSE_TRY(checkLayout(m));
  auto acc = makeAccessors(m);
  if (!acc.ok()) return acc.error();
  const Accessors& a = *acc;
  PointCloud cloud;
  std::uint32_t bits = 0;
  if (a.intensity) bits |= kIntensity;
  if (a.ring) bits |= kRing;
  if (a.time) bits |= kTime;
  cloud.setFields(bits);
  cloud.reserve(static_cast<std::size_t>(m.width) * m.height);
  bool originSet = false;
  for (std::uint32_t row = 0; row < m.height; ++row) {
    const std::uint8_t* rowPtr = m.data.data() + static_cast<std::size_t>(row) * m.rowStep;
    for (std::uint32_t col = 0; col < m.width; ++col) {
      const std::uint8_t* p = rowPtr + static_cast<std::size_t>(col) * m.pointStep;
      const Eigen::Vector3d w(a.x.read(p), a.y.read(p), a.z.read(p));
      if (!w.allFinite()) continue;
      if (!originSet) {
        originSet = true;
        if (w.cwiseAbs().maxCoeff() > 1e4) cloud.origin = w.array().round().matrix();
      }
      cloud.positions.push_back((w - cloud.origin).cast<float>());
      if (a.intensity) cloud.intensity.push_back(static_cast<float>(a.intensity->read(p)));
      if (a.ring) cloud.ring.push_back(static_cast<std::uint16_t>(a.ring->read(p)));
      if (a.time) cloud.time.push_back(static_cast<float>(a.time->read(p) * a.timeScale));
    }
  }
  return cloud;
}

msg::PointCloud2 toPointCloud2(const PointCloud& cloud, const msg::Header& header) {
  msg::PointCloud2 m;
  m.header = header;
  std::uint32_t offset = 0;
  auto add = [&](const char* name, std::uint8_t type) {
    m.fields.push_back({name, offset, type, 1});
    offset += static_cast<std::uint32_t>(typeSize(type));
  };
  add("x", msg::kFloat32);
  add("y", msg::kFloat32);
  add("z", msg::kFloat32);
  const bool hasI = cloud.has(kIntensity), hasR = cloud.has(kRing), hasT = cloud.has(kTime);
  if (hasI) add("intensity", msg::kFloat32);
  if (hasR) add("ring", msg::kUint16);
  if (hasT) add("time", msg::kFloat32);
  m.pointStep = offset;
  m.height = 1;
  m.width = static_cast<std::uint32_t>(cloud.size());
  m.rowStep = m.pointStep * m.width;
  m.isDense = true;
  m.data.resize(static_cast<std::size_t>(m.rowStep));
  std::uint8_t* p = m.data.data();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f w = (cloud.origin + cloud.positions[i].cast<double>()).cast<float>();
    std::memcpy(p, w.data(), 12);
    p += 12;
    if (hasI) { std::memcpy(p, &cloud.intensity[i], 4); p += 4; }
    if (hasR) { std::memcpy(p, &cloud.ring[i], 2); p += 2; }
    if (hasT) { std::memcpy(p, &cloud.time[i], 4); p += 4; }
  }
  return m;
}

}  // namespace traverse::ros
