#pragma once
// Sections of a point cloud: the 2D drawings a surveyor measures on (seed 000, Tables 6-9:
// a horizontal slice at z = 1.5 +- 0.1 m).
//
// Horizontal: the points with z0 - dz <= z <= z0 + dz, projected to world (x, y).
// Vertical: along a polyline (x, y) drawn on the plan, the points within `halfWidth` of the
// vertical plane through a segment (and between its ends), projected to (along, z) where
// `along` is the distance from the polyline's start along it [m]. A point near a vertex
// that falls in two segments' bands is kept once, for the first segment.
//
// All coordinates are world metres (the cloud's origin added) in double precision.
// Deterministic; single-threaded; O(cloud size).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::measure {

enum class SectionKind { Horizontal, Vertical };

struct HorizontalSectionSettings {
  double z = 1.5;   // [m] world height of the cutting plane
  double dz = 0.1;  // [m] half thickness of the slice (> 0)
  Status validate() const;
};

struct VerticalSectionSettings {
  std::vector<Eigen::Vector2d> polyline;  // [m] world (x, y), at least two distinct points
  double halfWidth = 0.1;                 // [m] distance kept on each side of the plane (> 0)
  Status validate() const;
};

struct Section {
  SectionKind kind = SectionKind::Horizontal;
  double z = 0.0, dz = 0.0;                  // horizontal: the slice
  std::vector<Eigen::Vector2d> polyline;     // vertical: the cutting line (world x, y)
  double halfWidth = 0.0;                    // vertical
  std::vector<Eigen::Vector2d> points;       // [m] (x, y) or (along, z)
  std::vector<std::size_t> sourceIndex;      // index of each point in the source cloud
  std::vector<std::size_t> segment;          // vertical: polyline segment of each point
  PointCloud cloud;                          // the selected 3D points with all their fields

  std::size_t size() const { return points.size(); }
  // The world 3D position of a section (u, v) on the cutting surface: horizontal (u, v, z),
  // vertical the point `u` along the polyline at height v.
  Eigen::Vector3d toWorld(const Eigen::Vector2d& uv) const;
};

Result<Section> horizontalSection(const PointCloud& cloud, const HorizontalSectionSettings& s,
                                  const Progress& progress = Progress::none());
Result<Section> verticalSection(const PointCloud& cloud, const VerticalSectionSettings& s,
                                const Progress& progress = Progress::none());

double polylineLength2d(const std::vector<Eigen::Vector2d>& polyline);

}  // namespace traverse::measure
