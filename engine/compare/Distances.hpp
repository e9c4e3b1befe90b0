#pragma once
// Cloud-to-cloud (C2C) distances: for every point of the compared cloud B, its distance to
// the reference cloud A (seed 000 section 3.3: the nearest neighbour, k = 1), or to a local
// model of A around it: the least-squares plane (spatial::PlaneFit) or quadric height field
// of A's `neighbours` nearest points (within `modelRadius` when it is > 0). A model distance
// is never taken larger than the nearest-neighbour distance (the nearest point is a real
// sample of A's surface); where the model cannot be fitted (too few neighbours, a degenerate
// spread) the nearest-neighbour distance is used and counted in `modelFallbacks`.
//
//   auto d = compare::cloudToCloud(a, b, settings, progress);  // d->distance[i]: B's point i
//   auto s = compare::distanceStatistics(d->distance);          // DistanceStats.hpp
//
// Frames: both clouds' world coordinates (each cloud's origin added), metres. Distances are
// unsigned. B's points with no point of A within `maxDistance` get NaN and are counted in
// `beyond`.
// Cost: A's neighbour grid O(|A| log |A|), then one k-nearest query per point of B. Threads:
// B's points are walked cell by cell on `threads` workers; every distance is written to its
// own slot, so the result is the same on any number of threads. Progress: report() and
// cancelled() between blocks of cells; a cancel returns Error::cancelled().
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::compare {

enum class DistanceModel { Nearest, Plane, Quadric };
const char* distanceModelName(DistanceModel m);  // "nearest", "plane", "quadric"
// "nearest" | "plane" | "quadric"; Error::invalid naming the choices otherwise.
Result<DistanceModel> parseDistanceModel(const std::string& name);

struct DistanceSettings {
  DistanceModel model = DistanceModel::Nearest;
  int neighbours = 12;        // A's points in a local model; >= 3 (plane), >= 6 (quadric)
  double modelRadius = 0.0;   // [m] >= 0; > 0: model neighbours only this close to B's point
  double maxDistance = std::numeric_limits<double>::infinity();  // [m] > 0, farther: NaN
  int threads = 2;            // >= 1
  Status validate() const;
};

struct DistanceResult {
  std::vector<float> distance;     // [m] per point of B, NaN beyond maxDistance
  std::size_t beyond = 0;          // B's points with no A point within maxDistance
  std::size_t modelFallbacks = 0;  // model distances replaced by the nearest neighbour's
  double cell = 0.0;               // [m] A's neighbour grid cell (chosen from its density)
};

// Error::invalid for bad settings, an empty A or B, or non-finite coordinates.
Result<DistanceResult> cloudToCloud(const PointCloud& a, const PointCloud& b,
                                    const DistanceSettings& settings = {},
                                    const Progress& progress = Progress::none());

// Error::invalid naming `what` ("A", "the reference cloud") when the cloud is empty or holds
// a NaN or infinite coordinate (the first such point's index is given).
Status checkCloud(const PointCloud& cloud, const std::string& what);

}  // namespace traverse::compare
