#pragma once
// stats.json, what `traverse compare --out` and the window's Compare dock write:
// {"a", "b", "registration": {"rmse", "T_a_b": 4x4 rows, "overlap", "iterations",
// "converged", "samples", "coarse"} or null, "distances": {"model", "points", "beyond",
// "model_fallbacks", "mean", "std", "median", "rms", "min", "max", "mostPopulated",
// "greatest", "significant_count", "histogram": [{"from", "to", "count"}]}}; metres.
// The CLI adds "m3c2" when asked for it.
#include <optional>
#include <string>

#include "compare/DistanceStats.hpp"
#include "compare/Distances.hpp"
#include "compare/Registration.hpp"

namespace traverse::compare {

struct CompareReport {
  std::string a, b;  // what the reference and the compared cloud are (file paths, layer names)
  std::optional<Registration> registration;  // when B was registered to A first
  DistanceModel model = DistanceModel::Nearest;
  std::size_t beyond = 0;          // DistanceResult's
  std::size_t modelFallbacks = 0;  // DistanceResult's
  DistanceStats stats;
};

// The JSON text (ends in a newline).
std::string compareJson(const CompareReport& report);

// B moved into A's frame by a registration (x_a = T_a_b * x_b): the origin moves, the float
// offsets and normals turn, so large coordinates keep their precision.
void moveCloud(PointCloud& b, const Eigen::Isometry3d& T_a_b);

}  // namespace traverse::compare
