#pragma once
// Registration of cloud B onto cloud A (seed 000 Table 10: registration RMSE): a coarse
// alignment from the dominant planes of both clouds when there is no initial guess, then
// point-to-plane ICP with a trimmed, robust (Geman-McClure) kernel.
//
//   auto r = compare::registerClouds(a, b, Eigen::Isometry3d::Identity(), settings, progress);
//   // r->T_a_b maps B's world coordinates into A's: x_a = T_a_b * x_b
//   auto c = compare::registerClouds(a, b, settings, progress);  // coarse, then ICP
//
// ICP: B is thinned to at most `maxSamples` points (one per voxel, the voxel grown to fit).
// Each iteration pairs every sample, moved by the current transform, with its nearest point
// of A within the correspondence distance; the residual is the distance along A's normal
// there (A's own normals when it has them, else the least-squares plane of its `neighbours`
// nearest points, computed once per point of A that is paired). The `trim` share of the
// pairs with the smallest residuals is kept, each weighted by Geman-McClure
// w = 1 / (1 + (r / s)^2)^2 with s = `kernelScale` x the robust sigma (1.4826 x median |r|,
// at least `minKernel`), and one Gauss-Newton step of the six parameters is taken. The
// correspondence distance starts at `maxCorrespondence` and shrinks to max(`minCorrespondence`,
// 3 x the last pairs' point-to-point rms): far wrong pairs go first, close walls are not
// mixed up later. Converged when a step moves less than `stopRotation` and `stopTranslation`.
// Two stages: the iterations run on at most `coarseSamples` of B's points (a coarser voxel)
// until a step moves less than ten times those thresholds, then on all samples until it
// moves less than them (most iterations are spent far from the answer, where fewer pairs
// steer as well; the last ones see every sample).
// Reported: rmse = the root mean square of the point-to-point distances of the samples
// paired within the final correspondence distance, overlap = their share of the samples.
//
// Frames: world coordinates of both clouds (each cloud's origin added), metres, radians.
// Threads: the pairing runs on `threads` workers in fixed blocks whose sums are added in
// block order: the same answer on any number of threads. Progress: report()/cancelled()
// per iteration; a cancel returns Error::cancelled().
#include <Eigen/Geometry>
#include <cstddef>
#include <string>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::compare {

struct RegistrationSettings {
  double maxCorrespondence = 0.5;   // [m] > 0, pairs farther apart are not used (at first)
  double minCorrespondence = 0.05;  // [m] (0, maxCorrespondence], the shrinking stops here
  double trim = 0.9;                // (0, 1], share of the pairs kept (the smallest residuals)
  int maxIterations = 60;           // >= 1
  double kernelScale = 3.0;         // > 0, Geman-McClure scale in robust sigmas
  double minKernel = 0.002;         // [m] > 0, the kernel scale's floor (noise-free clouds)
  std::size_t maxSamples = 100000;  // >= 10, B's points used
  std::size_t coarseSamples = 10000;  // the first stage's points; 0 (or >= the samples): one stage
  int neighbours = 10;              // >= 3, A's points of a normal's plane
  double stopRotation = 1e-6;       // [rad] > 0, converged below this step...
  double stopTranslation = 1e-5;    // [m] > 0, ...and this one
  int threads = 2;                  // >= 1
  // No initial guess, and the coarse alignment finds nothing (Error::invalid): ICP from the
  // identity (B as it lies) instead of the error, the reason in Registration::warning.
  bool icpWhenNoCoarse = false;
  Status validate() const;
};

struct Registration {
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();  // B's world -> A's world
  double rmse = 0.0;     // [m] point-to-point, samples paired within the final distance
  double overlap = 0.0;  // [0, 1] share of B's samples paired
  int iterations = 0;
  bool converged = false;
  std::size_t samples = 0;  // B's points used
  bool coarse = false;      // the initial transform came from the coarse alignment
  std::string warning;      // icpWhenNoCoarse used: why the coarse alignment was left out
};

// ICP from `initial` (T_a_b's first guess). Error::invalid for bad settings, an empty or
// non-finite cloud, or when no sample of B lies within maxCorrespondence of A.
Result<Registration> registerClouds(const PointCloud& a, const PointCloud& b,
                                    const Eigen::Isometry3d& initial,
                                    const RegistrationSettings& settings,
                                    const Progress& progress = Progress::none());

// No initial guess: coarseAlignment (CoarseAlignment.hpp), then ICP from it; when it finds
// nothing, its error, or with icpWhenNoCoarse ICP from the identity (coarse false, warning).
Result<Registration> registerClouds(const PointCloud& a, const PointCloud& b,
                                    const RegistrationSettings& settings,
                                    const Progress& progress = Progress::none());

}  // namespace traverse::compare
