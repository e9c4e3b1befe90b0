#pragma once
// Distances a surveyor takes: between two 3D points, along a polyline, height differences,
// and wall-to-wall on a section (how seed 000 measures corridor widths and lengths: the
// perpendicular distance between the fitted lines of two opposite walls).
//
// Units: metres, world frame (section coordinates for the 2D functions).
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "core/Result.hpp"
#include "measure/WallLines.hpp"

namespace traverse::measure {

double distance3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
double polylineLength(const std::vector<Eigen::Vector3d>& points);
// b.z - a.z [m]: positive when b is higher.
double heightDifference(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// The wall line whose segment passes closest to `pick`, if within `maxDistance` [m].
std::optional<std::size_t> nearestWallLine(const std::vector<WallLine>& lines,
                                           const Eigen::Vector2d& pick, double maxDistance);

struct WallDistance {
  std::size_t lineA = 0, lineB = 0;  // indices in the lines given
  Eigen::Vector2d footA = Eigen::Vector2d::Zero();  // the picks projected on their lines
  Eigen::Vector2d footB = Eigen::Vector2d::Zero();
  // [m] perpendicular distance between the lines at the picks: the mean of footA's distance
  // from line B and footB's distance from line A (equal for parallel walls).
  double distance = 0.0;
  double angleDeg = 0.0;  // [deg] between the two lines (0: parallel)
};

// Wall-to-wall: each pick selects its nearest wall line (within maxPickDistance [m]).
// Fails with a readable reason when a pick has no wall near it or both pick the same wall.
Result<WallDistance> wallToWall(const std::vector<WallLine>& lines, const Eigen::Vector2d& pickA,
                                const Eigen::Vector2d& pickB, double maxPickDistance = 0.25);

// Perpendicular distance from a point to a wall line (the infinite fitted line) [m].
double pointToWall(const WallLine& line, const Eigen::Vector2d& point);

}  // namespace traverse::measure
