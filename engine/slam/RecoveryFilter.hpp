#pragma once
// Filtering of a lost sweep before it is re-registered (seed 000 section 2.1: "SOR,
// passthrough and MLS"): the points the recovery search trusts least are removed or smoothed
// so that the wide search does not lock onto noise.
//
//   passthrough  points farther than maxRange from the sensor are dropped (the least accurate
//                and the most likely to alias in a repetitive corridor);
//   SOR          statistical outlier removal: a point whose mean distance to its
//                `sorNeighbours` nearest neighbours exceeds the sweep's mean by more than
//                `sorStdDev` standard deviations is dropped (mixed pixels, glass ghosts,
//                spray from the operator);
//   MLS          moving least squares of order 1: a point whose neighbours within `mlsRadius`
//                lie on a plane is projected onto that plane (the range noise across a wall
//                or floor is removed; edges and thin objects keep their points).
// Times and normals follow their points; normals are recomputed from the MLS planes where one
// was fitted and kept otherwise. Deterministic; no shared state.
#include "slam/VoxelMap.hpp"

namespace traverse::slam {

struct RecoveryFilterSettings {
  double maxRange = 25.0;    // [m]
  int sorNeighbours = 8;
  double sorStdDev = 1.0;
  double mlsRadius = 0.3;    // [m]
};

struct RecoveryFilterStats {
  std::size_t input = 0, afterPassthrough = 0, afterSor = 0, projected = 0;
};

SweepPoints filterForRecovery(const SweepPoints& in, const RecoveryFilterSettings& settings,
                              RecoveryFilterStats* stats = nullptr);

}  // namespace traverse::slam
