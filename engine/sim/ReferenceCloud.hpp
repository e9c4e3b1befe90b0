#pragma once
// The dense ground-truth reference (the role the FARO scan plays in seed 000): the scene's
// surfaces sampled on a regular grid, keeping the samples a sensor on the trajectory could
// see: within `maxRange` of a viewpoint, inside its vertical field of view (|elevation| <=
// `maxElevationDeg`), on the surface's front side and with a clear line of sight. Each
// point carries its SurfaceClass as `label`.
//
// Threading: uses `threads` workers; the result does not depend on their number.
#include <Eigen/Core>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "sim/RayCaster.hpp"

namespace traverse::sim {

struct ReferenceSettings {
  double spacing = 0.02;          // [m] grid step on every surface
  double maxRange = 100.0;        // [m] from a viewpoint
  double maxElevationDeg = 20.0;  // [deg] the VLP-16's +-15 plus the gait's tilt
  double viewpointStep = 0.25;    // [m] between viewpoints taken along the trajectory
  int candidates = 8;             // nearest viewpoints tried for the line of sight
  int threads = 2;
  Status validate() const;
};

// Viewpoints every `step` metres (and at the ends) along the trajectory's positions.
std::vector<Eigen::Vector3d> viewpointsAlong(const std::vector<Eigen::Vector3d>& positions,
                                             double step);

Result<PointCloud> sampleReferenceCloud(const RayCaster& caster,
                                        const std::vector<Eigen::Vector3d>& viewpoints,
                                        const ReferenceSettings& settings,
                                        const Progress& progress = Progress::none());

}  // namespace traverse::sim
