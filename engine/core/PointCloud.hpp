#pragma once
// The point cloud every module passes around.
//
// Structure of arrays: `positions` is always present; every other field is either empty
// (absent) or exactly positions.size() long. Positions are float offsets in metres from the
// double-precision `origin`, so georeferenced coordinates (LAS state-plane, UTM) keep
// millimetre precision: a float keeps ~0.1 mm up to ±1 km from the origin, so pick an origin
// inside the data (readers of large-coordinate files do).
//
// Fields follow a velodyne PointCloud2 (x y z intensity ring time) plus what world clouds add.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

// Bit set of optional fields; positions are implied.
enum CloudField : std::uint32_t {
  kIntensity = 1u << 0,  // float, sensor units (VLP-16: calibrated reflectivity 0..255)
  kRing = 1u << 1,       // uint16, laser id (0 = lowest beam)
  kTime = 1u << 2,       // float, seconds from the start of the sweep
  kPoseId = 1u << 3,     // uint32, pose-tree node that measured the point
  kLabel = 1u << 4,      // uint16, semantic class (see segment/ for the table)
  kPlaneId = 1u << 5,    // int32, plane the point belongs to, -1 for none
  kScalar = 1u << 6,     // float, a named per-point value (e.g. C2C distance)
  kColor = 1u << 7,      // Rgb, 8 bit per channel
};

const char* cloudFieldName(CloudField field);  // "intensity", "ring", ...

struct Bounds {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-1e300);
  bool empty() const { return min.x() > max.x(); }
};

struct PointCloud {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // world position of local (0,0,0) [m]
  std::vector<Eigen::Vector3f> positions;             // [m], relative to origin
  std::vector<float> intensity;
  std::vector<std::uint16_t> ring;
  std::vector<float> time;  // [s] from sweep start
  std::vector<std::uint32_t> poseId;
  std::vector<std::uint16_t> label;
  std::vector<std::int32_t> planeId;
  std::vector<float> scalar;
  std::string scalarName;  // what `scalar` holds, e.g. "distance"
  std::vector<Rgb> color;

  std::size_t size() const { return positions.size(); }
  bool empty() const { return positions.empty(); }

  std::uint32_t fields() const;  // CloudField bits of the fields present
  bool has(CloudField f) const { return (fields() & f) != 0; }

  // Makes the listed fields present (zero-filled) and the others absent.
  void setFields(std::uint32_t fieldBits);
  void reserve(std::size_t n);  // reserves positions and every present field
  void resize(std::size_t n);   // resizes positions and every present field
  void clear();  // drops the points (and so every field: presence is length); keeps origin

  // Appends `other`, re-expressed relative to this origin. Fields present in only one of
  // the two clouds are zero-filled where missing.
  void append(const PointCloud& other);

  // Copies point `i` of `src` to the end. Into an empty cloud it takes src's fields; later
  // it keeps this cloud's fields (zero where src lacks one).
  void pushFrom(const PointCloud& src, std::size_t i);

  // Empty when consistent; otherwise which field has the wrong length.
  Status validate() const;

  Bounds bounds() const;  // in world coordinates (origin added)
  Eigen::Vector3d world(std::size_t i) const {
    return origin + positions[i].cast<double>();
  }
};

// The points `indices` of src (in that order) with all of src's fields and its origin.
PointCloud selectPoints(const PointCloud& src, const std::vector<std::uint32_t>& indices);

// A cloud arriving in pieces (streaming readers hand out chunks of at most a few MB so that
// reading 30 M points never needs the whole file in memory twice). Return an error to stop.
using CloudChunkSink = std::function<Status(const PointCloud& chunk)>;

}  // namespace traverse
