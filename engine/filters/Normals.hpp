#pragma once
// Surface normals that hold on real noise: each point's neighbourhood is chosen per point
// from the local density and noise instead of a fixed k. Moments (count, sum, outer products)
// are pooled in voxel pyramids of 2 cm, 4 cm, ... 32 cm by default; at each scale a point's
// neighbourhood is the 27 voxels around its own, and its plane is the PCA of their pooled
// moments. The smallest scale whose neighbourhood is plane-like (the spread along the normal
// below `flatness` of the smaller spread along the plane) and whose normal is certain (its
// standard error sqrt(l0 / (l1 n)) below `angleError`) wins: wide enough to average the noise
// out, no wider (so corners and edges keep their faces). Where none is certain enough, the
// most certain plane-like scale; where none is plane-like, the thinnest.
//
// Orientation: towards the sensor (the pose that measured each point, for a SLAM result's
// cloud with pose ids), else away from the centre of the cloud's bounding box.
//
// Cost: O(n * scales); both cores. Deterministic, the same on any number of threads.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::filters {

struct NormalSettings {
  double finestVoxel = 0.02;  // [m] the first scale's voxel
  int scales = 5;             // voxels finestVoxel * 2^0 .. 2^(scales-1)
  double flatness = 0.35;     // plane-like: sqrt(normal spread / smaller in-plane spread)
  double angleError = 0.04;   // [rad] the normal's standard error to stop at
  int minPoints = 12;
};

struct NormalReport {
  std::vector<std::size_t> pointsPerScale;  // how many points took each scale's plane
  std::size_t unflat = 0;                   // points where no scale was certain enough
  bool towardsSensors = false;
};

// Fills cloud.normal (unit vectors). `sensorsByPose` (world positions by pose id; empty for
// none) orients towards the sensor; it needs cloud.poseId for every point.
Result<NormalReport> estimateNormals(PointCloud& cloud,
                                     const std::map<std::uint32_t, Eigen::Vector3d>& sensorsByPose,
                                     const NormalSettings& settings = {},
                                     const Progress& progress = Progress::none());

}  // namespace traverse::filters
