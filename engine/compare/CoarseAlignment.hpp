#pragma once
// Coarse alignment of B onto A with no initial guess, from the dominant planes of both
// clouds (a building's floor, ceiling and walls; segment::extractPlanes on a 5 cm thinning).
//
// Hypotheses: every pair of A's largest planes at an angle of 30-150 degrees matched with a
// pair of B's at the same angle (within `angleTolDeg`, either sign of each normal) gives a
// rotation; a third pair of parallel planes across the first two fixes the translation
// (each parallel pair: n_a . t = d_a - d_b). Each hypothesis is scored by the planes of B it
// lays onto a plane of A (normal within `angleTolDeg`, offset within `offsetTol`, weighted
// by area), and the best few by the share of B's sample points that land within `offsetTol`
// of A's points. The best wins; ties go to the first found (deterministic).
//
// Good for buildings (at least three planes in independent directions seen by both
// clouds); symmetric rooms can be ambiguous (a 180 degree turn scores alike), then the one
// with more points on A wins. Cost: a plane extraction per cloud plus O(planes^4) cheap
// scores. Error::invalid when a cloud has fewer than three usable planes.
#include <Eigen/Geometry>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::compare {

struct CoarseSettings {
  int planes = 8;             // >= 3, each cloud's largest planes used (<= 3 parallel)
  double angleTolDeg = 3.0;   // [deg] > 0
  double offsetTol = 0.15;    // [m] > 0
  double thinning = 0.05;     // [m] > 0, voxel of the clouds the planes are found on
  Status validate() const;
};

struct CoarseAlignment {
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();  // B's world -> A's world
  double inlierShare = 0.0;  // of B's sample within offsetTol of A
  int hypotheses = 0;
  int planesA = 0, planesB = 0;
};

Result<CoarseAlignment> coarseAlignment(const PointCloud& a, const PointCloud& b,
                                        const CoarseSettings& settings = {},
                                        const Progress& progress = Progress::none());

}  // namespace traverse::compare
