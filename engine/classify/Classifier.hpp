#pragma once
// Learned semantic labels (issue 13, seed 002 Table 1): a random forest over geometric
// features, trained on a labelled cloud (the simulator's gt_cloud.ply) and applied to any
// levelled indoor cloud (z up: a SLAM result's cloud.ply):
//
//   auto model = classify::train(reference, {}, progress);          // labelled cloud in
//   classify::saveModel("lab.model", *model);
//   auto p = classify::predict(*model, cloud.positions, {}, progress);
//   // p->label[i]: a class code per point (Classes.hpp), the `label` field of PointCloud
//
// Features: CGAL's Point_set_feature_generator (CGAL::Classification) at `scales` scales,
// the finest a grid of `voxelSize`, each next one twice as coarse; at each scale 8 values:
// the three normalised eigenvalues of the 12 nearest points' covariance (the finest scale)
// or of the scale's voxel centres, the vertical dispersion in the grid column, the point's
// height in its column (relative, and below / above clipped at 1 m: the same in rooms of
// any height), and the verticality of the local plane (computed here: CGAL 5.5's own is
// wrong for walls). The voxel size is fixed (not estimated from the cloud's spacing), so a
// model trained on a dense reference means the same on a sparser SLAM cloud.
// Training points are jittered by `jitter` (the simulated VLP-16's range noise is 1.5 cm).
// Learner: CGAL's ETHZ random forest (Gini splits, `trees` trees of at most `maxDepth`),
// trained on at most `maxPerClass` points per class (evenly spread over the class's points,
// so a small class such as column weighs as much as wall).
// Regularisation (optional): each point's class probabilities averaged over the points
// within `smoothRadius` before taking the most probable class.
//
// Units: metres, the points' frame (z up). Cost: features O(n log n) per scale; training
// O(trees * samples * log samples); prediction O(n * trees * depth).
// Threads: features and training run on the calling thread (CGAL's sequential path);
// prediction and smoothing use `threads` workers. Deterministic prediction: the same cloud,
// settings and model give the same labels whatever the thread count. Training is NOT
// bit-reproducible: two trainings on the same cloud and settings gave forests differing in
// 46 of 101,265 bytes (and a few labels), although CGAL seeds each tree by its index; the
// cause was not found. Keep the model file to reproduce a figure.
// Progress: report() between steps and through prediction; cancelled() is checked between
// steps and prediction chunks (training the forest itself is one CGAL call that cannot be
// interrupted); a cancel returns Error::cancelled().
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "classify/Classes.hpp"
#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::classify {

struct FeatureSettings {
  double voxelSize = 0.05;  // [m] in [0.01, 2], the finest scale's grid cell
  int scales = 4;           // in [1, 8], each twice as coarse as the one before
  Status validate() const;
};

struct TrainSettings {
  FeatureSettings features;
  int trees = 25;                    // in [1, 500]
  int maxDepth = 20;                 // in [1, 60]
  std::size_t maxPerClass = 20000;   // in [10, 10^7], training points per class at most
  // [m] in [0, 0.2]: 1-sigma Gaussian noise added to each training coordinate (seeded, so
  // deterministic). A noise-free reference puts a floor exactly at its column's bottom;
  // a forest trained on it splits there and calls a SLAM cloud's noisy floor wall.
  double jitter = 0.015;
  Status validate() const;
};

struct PredictSettings {
  double smoothRadius = 0.0;  // [m] in [0, 1]; 0: no smoothing
  int threads = 2;            // in [1, 64]
  Status validate() const;
};

// A trained model. Equal models predict equally; saveModel / loadModel keep every member.
struct Model {
  FeatureSettings features;             // the features it was trained on
  std::size_t featureCount = 0;         // values per point (8 per scale)
  std::vector<std::uint16_t> classes;   // class codes, in the forest's label order
  std::vector<std::size_t> trainedOn;   // training points per class (classes' order)
  std::string forest;                   // CGAL's ETHZ save_configuration bytes
};

// `labelled`'s label field holds SurfaceClass codes (gt_cloud.ply) or class codes (the same
// codes where both exist): classOfSurface maps them; points of no class are not used.
// Error::invalid for bad settings, no label field, too few points, a non-finite point, a
// cloud too wide for the voxel size, or fewer than two classes with 10 points each.
Result<Model> train(const PointCloud& labelled, const TrainSettings& settings = {},
                    const Progress& progress = Progress::none());

struct Prediction {
  std::vector<std::uint16_t> label;  // per point: a class code of the model (never 0)
  std::vector<std::size_t> counts;   // points per class, model.classes' order
};

// Error::invalid for bad settings, too few points (fewer than 20), a non-finite point (named)
// or a cloud too wide for the model's voxel size; Error::format for a damaged model.
Result<Prediction> predict(const Model& model, const std::vector<Eigen::Vector3f>& points,
                           const PredictSettings& settings = {},
                           const Progress& progress = Progress::none());

// The model file (docs/classify.md): a text header, then CGAL's forest bytes.
//   traverse-classify-model 1
//   voxel 0.05
//   scales 4
//   features 32
//   classes 2 1 3 4 6 5 8
//   trained 20000 20000 20000 4113 3008 2230 20000
//   forest BYTES FNV1A64HEX
//   <BYTES bytes: Random_forest_classifier::save_configuration>
std::string modelBytes(const Model& model);
Result<Model> modelFromBytes(const std::string& bytes);  // Error::format when damaged
Status saveModel(const std::string& path, const Model& model);  // atomic
Result<Model> loadModel(const std::string& path);  // Error::io, or format when damaged

}  // namespace traverse::classify
