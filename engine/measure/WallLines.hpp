#pragma once
// Wall lines on a section: straight pieces of the 2D point band a wall leaves in a slice.
//
// Region growing with a line model (robust to clutter without random sampling): the points
// are thinned to one per `cell`; seeds are taken in order of how line-like their
// neighbourhood is; a seed's line grows through neighbours closer than `maxGap` that lie
// within `tolerance` of the line, refitted (total least squares) as it grows; pieces
// shorter than `minLength` or with fewer than `minPoints` are dropped. Collinear pieces
// (angle <= mergeAngleDeg, ends within mergeOffset of the other line, gap <= mergeGap) are
// merged. Finally every section point is given to the line of its cell and the lines are
// refitted on all their points. Fits are robust (iteratively reweighted least squares with
// Tukey's biweight, scale from the residuals' median, at least 1 mm): a closed door leaf
// 1 cm behind the face inside the tolerance does not tilt or shift the wall's line.
//
// Deterministic; single-threaded; about O(n log n) for n section points.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "core/Result.hpp"

namespace traverse::measure {

struct WallLineSettings {
  double tolerance = 0.02;        // [m] largest distance of a point from its line
  double neighbourRadius = 0.12;  // [m] neighbourhood of a seed's first line estimate
  double maxGap = 0.10;           // [m] largest hole along a line inside one piece
  double minLength = 0.15;        // [m] shortest piece kept
  std::size_t minPoints = 8;      // fewest (thinned) points in a piece kept
  double mergeAngleDeg = 2.0;     // [deg] collinear pieces closer than this angle merge
  double mergeOffset = 0.03;      // [m] ... whose ends lie this close to the other line
  double mergeGap = 0.10;         // [m] ... and that are at most this far apart along it
  double cell = 0.01;             // [m] thinning cell (> 0)
  Status validate() const;
};

struct WallLine {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  // [m] ends: extreme projections of its points
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();   // [m] a point of the fitted line
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  // unit, from -> to
  Eigen::Vector2d normal = Eigen::Vector2d::UnitY();     // unit, direction turned +90 deg
  std::size_t pointCount = 0;    // section points supporting the line
  double rms = 0.0;              // [m] perpendicular residuals of the fit's inliers
  double spread = 0.0;           // [m] 5th to 95th percentile of the residuals (band width)
  std::vector<std::size_t> points;  // indices into the section's points

  double length() const { return (to - from).norm(); }
  // Signed perpendicular distance of p from the infinite line [m] (positive on `normal`).
  double signedDistance(const Eigen::Vector2d& p) const { return normal.dot(p - centroid); }
  // Distance of p from the segment from..to [m].
  double segmentDistance(const Eigen::Vector2d& p) const;
  Eigen::Vector2d project(const Eigen::Vector2d& p) const {
    return p - normal * signedDistance(p);
  }
};

// Lines ordered by decreasing point count.
Result<std::vector<WallLine>> extractWallLines(const std::vector<Eigen::Vector2d>& points,
                                               const WallLineSettings& settings = {});

}  // namespace traverse::measure
