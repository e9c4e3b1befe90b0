#pragma once
// M3C2 (Lague, Brodu and Leroux 2013, "Accurate 3D comparison of complex topography with
// terrestrial laser scanner"): distances between two clouds measured along the local surface
// normal, averaged in a cylinder, with a level of detection for each.
//
// For each core point (A's points, thinned to one per `coreSpacing` voxel when > 0):
// 1. normal: the least-squares plane (spatial::PlaneFit) of A's points within `normalRadius`
//    of the core (the paper's normal scale D is a diameter: D = 2 x normalRadius), oriented
//    with its largest component positive (opposite walls share a direction, as in
//    segment::extractPlanes);
// 2. projection: A's and B's points in the cylinder of radius `projectionRadius` (the paper's
//    d = 2 x projectionRadius) around the normal through the core, at most `maxDepth` along
//    it either way; each cloud's mean position along the normal (i1, i2) and its spread
//    (sigma1, sigma2, sample standard deviations) and counts n1, n2;
// 3. distance = i2 - i1 (signed along the normal: B in front of A is positive);
//    LoD95 = 1.96 x sqrt(sigma1^2 / n1 + sigma2^2 / n2) + registrationError (the paper's
//    eq. 1-2); significant when |distance| > LoD95.
// Cores whose normal cannot be fitted or with fewer than `minPoints` points of either cloud
// in the cylinder get NaN distance and LoD.
//
// Frames: world coordinates (each cloud's origin added), metres. Threads: cores on
// `threads` workers, each result in its own slot: the same on any number of threads.
// Cost: per core a ball query of radius normalRadius in A and of sqrt(r^2 + depth^2) in A
// and B. Progress: report()/cancelled() between blocks; a cancel returns Error::cancelled().
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::compare {

struct M3c2Settings {
  double normalRadius = 0.25;      // [m] > 0, radius of the normal's neighbourhood (D / 2)
  double projectionRadius = 0.10;  // [m] > 0, radius of the projection cylinder (d / 2)
  double maxDepth = 0.5;           // [m] > 0, the cylinder's half length along the normal
  double coreSpacing = 0.0;        // [m] >= 0, core points: A thinned to one a voxel; 0 all
  std::size_t minPoints = 5;       // >= 2 points of each cloud in a cylinder
  double registrationError = 0.0;  // [m] >= 0, added to every level of detection
  int threads = 2;                 // >= 1
  Status validate() const;
};

struct M3c2Result {
  PointCloud cores;                    // world frame of A (A's origin), scalar "m3c2_distance"
  std::vector<Eigen::Vector3f> normal; // per core, unit
  std::vector<float> lod;              // [m] per core, LoD95, NaN where not measured
  std::vector<std::uint32_t> countA, countB;
  std::vector<float> sigmaA, sigmaB;   // [m]
  std::vector<std::uint8_t> significant;
  std::size_t measured = 0, significantCount = 0;
};

Result<M3c2Result> m3c2(const PointCloud& a, const PointCloud& b,
                        const M3c2Settings& settings = {},
                        const Progress& progress = Progress::none());

}  // namespace traverse::compare
