#include "io/cloud/internal/Fields.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace traverse::cloudio {

Scalar plyScalar(const std::string& n) {
  if (n == "char" || n == "int8") return Scalar::I8;
  if (n == "uchar" || n == "uint8") return Scalar::U8;
  if (n == "short" || n == "int16") return Scalar::I16;
  if (n == "ushort" || n == "uint16") return Scalar::U16;
  if (n == "int" || n == "int32") return Scalar::I32;
  if (n == "uint" || n == "uint32") return Scalar::U32;
  if (n == "float" || n == "float32") return Scalar::F32;
  if (n == "double" || n == "float64") return Scalar::F64;
  return Scalar::Invalid;
}

std::size_t scalarSize(Scalar s) {
  switch (s) {
    case Scalar::I8: case Scalar::U8: return 1;
    case Scalar::I16: case Scalar::U16: return 2;
    case Scalar::I32: case Scalar::U32: case Scalar::F32: return 4;
    case Scalar::F64: return 8;
    default: return 0;
  }
}

const char* plyScalarName(Scalar s) {
  static const char* names[] = {"char", "uchar", "short", "ushort", "int", "uint", "float",
                                "double", "invalid"};
  return names[static_cast<int>(s)];
}

Target targetForName(const std::string& raw) {
  std::string n(raw);
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  if (n == "x") return kX;
  if (n == "y") return kY;
  if (n == "z") return kZ;
  if (n == "intensity" || n == "scalar_intensity" || n == "i" || n == "reflectance")
    return kTIntensity;
  if (n == "ring" || n == "laser_id" || n == "scalar_ring") return kTRing;
  if (n == "time" || n == "t" || n == "timestamp" || n == "gps_time" || n == "scalar_time")
    return kTTime;
  if (n == "pose_id" || n == "poseid") return kTPoseId;
  if (n == "label" || n == "classification" || n == "class" || n == "scalar_label") return kTLabel;
  if (n == "plane_id" || n == "planeid") return kTPlaneId;
  if (n == "red" || n == "r" || n == "diffuse_red") return kR;
  if (n == "green" || n == "g" || n == "diffuse_green") return kG;
  if (n == "blue" || n == "b" || n == "diffuse_blue") return kB;
  if (n == "rgb" || n == "rgba") return kRgbPacked;
  if (n == "nx" || n == "normal_x") return kNx;
  if (n == "ny" || n == "normal_y") return kNy;
  if (n == "nz" || n == "normal_z") return kNz;
  return kNone;
}

std::uint32_t fieldsForTargets(const std::array<bool, kTargetCount>& p) {
  std::uint32_t f = 0;
  if (p[kTIntensity]) f |= kIntensity;
  if (p[kTRing]) f |= kRing;
  if (p[kTTime]) f |= kTime;
  if (p[kTPoseId]) f |= kPoseId;
  if (p[kTLabel]) f |= kLabel;
  if (p[kTPlaneId]) f |= kPlaneId;
  if (p[kTScalar]) f |= kScalar;
  if (p[kRgbPacked] || (p[kR] && p[kG] && p[kB])) f |= kColor;
  if (p[kNx] && p[kNy] && p[kNz]) f |= kNormal;
  return f;
}

Eigen::Vector3d originFor(double x, double y, double z) {
  if (std::max({std::fabs(x), std::fabs(y), std::fabs(z)}) < 1000.0) return Eigen::Vector3d::Zero();
  return {std::round(x), std::round(y), std::round(z)};
}

bool parseNumber(const char* b, const char* e, double& out) {
  if (b < e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

ChunkBuilder::ChunkBuilder(const std::array<bool, kTargetCount>& present, std::string scalarName,
                           const CloudChunkSink& sink, std::size_t chunkPoints)
    : sink_(sink), chunkPoints_(std::max<std::size_t>(1, chunkPoints)) {
  fields_ = fieldsForTargets(present);
  rgbPacked_ = present[kRgbPacked];
  rgb_ = (fields_ & kColor) != 0;
  chunk_.scalarName = std::move(scalarName);
  chunk_.setFields(fields_);
  chunk_.reserve(std::min<std::size_t>(chunkPoints_, 1 << 16));
}

namespace {
template <class T>
T clampTo(double v) {
  if (!(v == v)) return T{};
  const double lo = static_cast<double>(std::numeric_limits<T>::lowest());
  const double hi = static_cast<double>(std::numeric_limits<T>::max());
  return static_cast<T>(std::clamp(std::round(v), lo, hi));
}
std::uint8_t colorByte(double v) { return clampTo<std::uint8_t>(v); }
}  // namespace

Status ChunkBuilder::add(const PointValues& v) {
  if (std::isnan(v[kX]) || std::isnan(v[kY]) || std::isnan(v[kZ])) {
    ++skipped_;
    return {};
  }
  if (!originSet_) {
    chunk_.origin = originFor(v[kX], v[kY], v[kZ]);
    originSet_ = true;
  }
  const Eigen::Vector3d& o = chunk_.origin;
  chunk_.positions.emplace_back(static_cast<float>(v[kX] - o.x()), static_cast<float>(v[kY] - o.y()),
                                static_cast<float>(v[kZ] - o.z()));
  if (fields_ & kIntensity) chunk_.intensity.push_back(static_cast<float>(v[kTIntensity]));
  if (fields_ & kRing) chunk_.ring.push_back(clampTo<std::uint16_t>(v[kTRing]));
  if (fields_ & kTime) chunk_.time.push_back(static_cast<float>(v[kTTime]));
  if (fields_ & kPoseId) chunk_.poseId.push_back(clampTo<std::uint32_t>(v[kTPoseId]));
  if (fields_ & kLabel) chunk_.label.push_back(clampTo<std::uint16_t>(v[kTLabel]));
  if (fields_ & kPlaneId) chunk_.planeId.push_back(clampTo<std::int32_t>(v[kTPlaneId]));
  if (fields_ & kScalar) chunk_.scalar.push_back(static_cast<float>(v[kTScalar]));
  if (fields_ & kNormal) {
    chunk_.normal.emplace_back(static_cast<float>(v[kNx]), static_cast<float>(v[kNy]),
                               static_cast<float>(v[kNz]));
  }
  if (rgb_) {
    if (rgbPacked_) {
      const auto bits = static_cast<std::uint32_t>(v[kRgbPacked]);
      chunk_.color.push_back({static_cast<std::uint8_t>(bits >> 16),
                              static_cast<std::uint8_t>(bits >> 8), static_cast<std::uint8_t>(bits)});
    } else {
      chunk_.color.push_back({colorByte(v[kR]), colorByte(v[kG]), colorByte(v[kB])});
    }
  }
  ++added_;
  if (chunk_.size() >= chunkPoints_) return flush();
  return {};
}

Status ChunkBuilder::flush() {
  if (chunk_.empty()) return {};
  Status s = sink_(chunk_);
  chunk_.clear();
  return s;
}

}  // namespace traverse::cloudio
