#pragma once
// The one CGAL translation unit of engine/classify: the point features and the ETHZ random
// forest (CGAL::Classification). Callers have validated the settings and the points (finite,
// at least kMinPoints, grid small enough).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "classify/Classifier.hpp"

namespace traverse::classify::internal {

constexpr std::size_t kMinPoints = 20;  // more than the 12 neighbours of the finest scale

// The features' value count per point for these settings.
std::size_t featureCount(const FeatureSettings& s);

struct Trained {
  std::string forest;          // save_configuration bytes
  std::size_t featureCount = 0;
};

// `truth[i]`: the index of point i's class in 0..classes-1, or -1 (not trained on).
Result<Trained> trainForest(const std::vector<Eigen::Vector3f>& points,
                            const std::vector<int>& truth, std::size_t classes,
                            const TrainSettings& settings, const Progress& progress);

// Per point the index of its most probable class (after smoothing).
Result<std::vector<int>> predictForest(const std::vector<Eigen::Vector3f>& points,
                                       const Model& model, const PredictSettings& settings,
                                       const Progress& progress);

}  // namespace traverse::classify::internal
