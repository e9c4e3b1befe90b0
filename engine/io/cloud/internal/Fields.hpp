#pragma once
// What the binary and text readers share: the file's scalar types, the mapping from a file's
// field names to our fields, and ChunkBuilder, which turns decoded per-point values into
// bounded chunks (choosing the double origin from the first point) for a CloudChunkSink.
#include <array>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"

namespace traverse::cloudio {

enum class Scalar { I8, U8, I16, U16, I32, U32, F32, F64, Invalid };

// "char", "uchar", "int8", ..., "float64" (PLY names, both spellings); Invalid if unknown.
Scalar plyScalar(const std::string& name);
std::size_t scalarSize(Scalar s);
const char* plyScalarName(Scalar s);

inline bool hostIsLittleEndian() {
  const std::uint16_t one = 1;
  std::uint8_t b = 0;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

// Reads one value of type `s` at p (file byte order swapped when `swap`).
inline double loadScalar(const std::uint8_t* p, Scalar s, bool swap) {
  std::uint8_t b[8];
  const std::size_t n = scalarSize(s);
  if (swap) {
    for (std::size_t i = 0; i < n; ++i) b[i] = p[n - 1 - i];
  } else {
    std::memcpy(b, p, n);
  }
  switch (s) {
    case Scalar::I8: return static_cast<std::int8_t>(b[0]);
    case Scalar::U8: return b[0];
    case Scalar::I16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
    case Scalar::U16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
    case Scalar::I32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
    case Scalar::U32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
    case Scalar::F32: { float v; std::memcpy(&v, b, 4); return v; }
    case Scalar::F64: { double v; std::memcpy(&v, b, 8); return v; }
    default: return 0.0;
  }
}

// Where a file field goes. RgbPacked carries PCD's packed 0x00RRGGBB bits as a number.
enum Target : int {
  kX, kY, kZ, kTIntensity, kTRing, kTTime, kTPoseId, kTLabel, kTPlaneId, kTScalar,
  kR, kG, kB, kRgbPacked, kNx, kNy, kNz, kTargetCount, kNone = -1
};

// Our fields for a file field name; kNone for names we do not know (candidates for `scalar`).
Target targetForName(const std::string& name);

// CloudField bits implied by a set of targets.
std::uint32_t fieldsForTargets(const std::array<bool, kTargetCount>& present);

using PointValues = std::array<double, kTargetCount>;

class ChunkBuilder {
 public:
  // `present` lists the targets the file provides; points with a NaN coordinate are skipped
  // (organized PCD clouds mark missing returns that way).
  ChunkBuilder(const std::array<bool, kTargetCount>& present, std::string scalarName,
               const CloudChunkSink& sink, std::size_t chunkPoints);

  Status add(const PointValues& v);
  Status flush();  // hands out the pending points, if any
  std::size_t added() const { return added_; }
  std::size_t skipped() const { return skipped_; }
  std::uint32_t fields() const { return fields_; }

 private:
  const CloudChunkSink& sink_;
  std::size_t chunkPoints_;
  std::uint32_t fields_ = 0;
  bool rgb_ = false, rgbPacked_ = false, originSet_ = false;
  PointCloud chunk_;
  std::size_t added_ = 0, skipped_ = 0;
};

// The origin readers choose from the first point: zero when every coordinate is within
// 1 km (floats keep 0.1 mm there), else the point rounded to whole metres.
Eigen::Vector3d originFor(double x, double y, double z);

// Parses a decimal number (std::from_chars; accepts "nan", "inf"); false if not a number.
bool parseNumber(const char* begin, const char* end, double& out);

}  // namespace traverse::cloudio
