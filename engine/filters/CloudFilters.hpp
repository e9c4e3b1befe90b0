#pragma once
// The everyday cloud filters of a surveyor, each a pure function of a cloud (and, for the
// range filter, where the sensor stood):
//
//   range        keep points whose distance from the sensor is within [min, max] (seed 001's
//                LiDAR-Lite: 0.025-30 m)
//   box          keep points inside an axis-aligned box (world coordinates, inclusive)
//   voxel        one point per cubic cell: the centroid of the cell's points, or the real point
//                nearest that centroid; cells counted from a stated grid origin so counts are
//                reproducible whatever the cloud's local origin; output in cell order (x, y, z)
//   statistical  (SOR) drop points whose mean distance to their k nearest neighbours is more
//                than sigma standard deviations above the cloud's mean of that figure
//   radius       drop points with fewer than `minNeighbours` others within `radius`
//   mls          moving least squares: each point projected onto the plane (or quadric) fitted
//                by Gaussian-weighted least squares to its neighbours within `radius`
//   spacing      keep a point only when no kept point lies within `spacing` (in point order)
//   random       keep `count` points drawn uniformly (seeded, in point order)
//
// Every filter keeps all of a point's fields (intensity, ring, time, pose id, labels, ...);
// voxel and mls change positions, the others only select. Filters run on both cores where the
// work is per point, and give the same result on any number of threads. Non-finite points are
// dropped by runFilters before the first step (with a warning).
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::filters {

// Where the sensor stood for each pose id (world coordinates), for clouds whose points carry
// the pose that measured them (a SLAM result). Empty: every point was measured from the world
// origin (a sweep in its sensor frame).
struct SensorOrigins {
  std::map<std::uint32_t, Eigen::Vector3d> byPose;
};

enum class VoxelPoint { kCentroid, kNearestReal };

struct FilterStep {
  enum class Kind { kRange, kBox, kVoxel, kStatistical, kRadius, kMls, kSpacing, kRandom };
  Kind kind = Kind::kVoxel;
  // range: min, max [m]; box: x0 y0 z0 x1 y1 z1 [m, world]; voxel: size [m];
  // statistical: k, sigma; radius: radius [m], minimum neighbours; mls: radius [m];
  // spacing: minimum distance [m]; random: count (or fraction of the input when < 1).
  std::vector<double> values;
  VoxelPoint voxelPoint = VoxelPoint::kCentroid;
  Eigen::Vector3d gridOrigin = Eigen::Vector3d::Zero();  // voxel: world position of a corner
  bool quadric = false;                                  // mls: fit a quadric, not a plane
  std::uint64_t seed = 1;                                // random

  std::string describe() const;  // "voxel 0.05 m (centroid)": for reports
  Status validate() const;       // one sentence when a value is absurd (k = 0, radius < 0)
};

struct StepReport {
  std::string step;  // describe() of the step
  std::size_t in = 0, kept = 0;
};

// Each filter alone. Preconditions: finite positions; settings validated; for a range filter
// with sensors, every point's pose id is in `sensors` (runFilters checks).
PointCloud rangeFilter(const PointCloud& cloud, double minRange, double maxRange,
                       const SensorOrigins& sensors = {});
PointCloud boxFilter(const PointCloud& cloud, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
PointCloud voxelFilter(const PointCloud& cloud, double size, VoxelPoint point = VoxelPoint::kCentroid,
                       const Eigen::Vector3d& gridOrigin = Eigen::Vector3d::Zero());
PointCloud statisticalOutlierFilter(const PointCloud& cloud, int k, double sigma);
PointCloud radiusOutlierFilter(const PointCloud& cloud, double radius, int minNeighbours);
PointCloud mlsFilter(const PointCloud& cloud, double radius, bool quadric = false);
PointCloud spacingFilter(const PointCloud& cloud, double spacing);
PointCloud randomFilter(const PointCloud& cloud, std::size_t count, std::uint64_t seed = 1);

// The steps in order, each on the previous one's output; `report` gets a line per step
// (a first "finite" line when non-finite points were dropped). Cancellable between steps.
Result<PointCloud> runFilters(PointCloud cloud, const std::vector<FilterStep>& steps,
                              const SensorOrigins& sensors, std::vector<StepReport>* report,
                              const Progress& progress = Progress::none());

}  // namespace traverse::filters
