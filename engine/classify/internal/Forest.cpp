#include "classify/internal/Forest.hpp"

#include <CGAL/Classification.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/Parallel.hpp"

namespace traverse::classify::internal {
namespace {

namespace Cls = CGAL::Classification;
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Points = std::vector<Point>;
using PointMap = CGAL::Identity_property_map<Point>;
// Sequential: CGAL is not linked with TBB here, and the sequential path is deterministic.
using Generator = Cls::Point_set_feature_generator<Kernel, Points, PointMap, CGAL::Sequential_tag>;
using Forest = Cls::ETHZ::Random_forest_classifier;

constexpr std::size_t kPerScale = 8;  // values per scale (makeFeatures)
constexpr float kClip = 1.0f;         // [m] the column heights' clip (ColumnHeight)

// 1 - |n_z| of the scale's local plane normal. CGAL 5.5 keeps only the normal's x and y and
// rebuilds z as 1 - (x + y) (Local_eigen_analysis::normal_vector), which is right for a floor
// (x = y = 0) and wrong for a wall (mean verticality 0.45 instead of 1 on lab-13m's walls,
// so its own Verticality and Distance_to_plane features are not used): |n_z| is
// sqrt(1 - x^2 - y^2) for the unit eigenvector.
class Verticality : public Cls::Feature_base {
 public:
  explicit Verticality(const Cls::Local_eigen_analysis& eigen) : eigen_(eigen) {
    set_name("verticality");
  }
  float value(std::size_t i) override {
    const auto n = eigen_.normal_vector<Kernel>(i);
    const double xy = n.x() * n.x() + n.y() * n.y();
    return static_cast<float>(1.0 - std::sqrt(std::max(0.0, 1.0 - xy)));
  }

 private:
  const Cls::Local_eigen_analysis& eigen_;
};

// A point's height in its grid column, from CGAL's Height_below (z - the column's lowest z)
// and Height_above (its highest z - z), in forms that mean the same in rooms of any height:
// relative (0 at the column's bottom, 1 at its top) or clipped at kClip (a floor is 0 below
// and kClip above in a 2.3 m lab as in a 3.8 m corridor). The raw heights, CGAL's
// Elevation and Vertical_range are not used: a forest trained in one room height splits on
// them and calls the lower half of a taller room's walls floor (wall IoU 0.58 on
// corridor-37m with a lab-13m model).
class ColumnHeight : public Cls::Feature_base {
 public:
  enum class Kind { Relative, BelowClipped, AboveClipped };
  using Ptr = std::shared_ptr<Cls::Feature_base>;
  ColumnHeight(Ptr below, Ptr above, Kind kind, const char* name)
      : below_(std::move(below)), above_(std::move(above)), kind_(kind) {
    set_name(name);
  }
  float value(std::size_t i) override {
    const float b = below_->value(i), a = above_->value(i);
    switch (kind_) {
      case Kind::Relative:
        return a + b > 1e-3f ? b / (a + b) : 0.5f;
      case Kind::BelowClipped:
        return std::min(b, kClip);
      default:
        return std::min(a, kClip);
    }
  }

 private:
  Ptr below_, above_;
  Kind kind_;
};

// The features of one cloud; the generator owns what the features read, so both live here.
struct Features {
  Points points;
  std::unique_ptr<Generator> generator;
  Cls::Feature_set set;
  Cls::Label_set labels;
};

std::unique_ptr<Features> makeFeatures(const std::vector<Eigen::Vector3f>& points,
                                       const FeatureSettings& s, std::size_t classes) {
  auto f = std::make_unique<Features>();
  f->points.reserve(points.size());
  for (const auto& p : points) f->points.emplace_back(p.x(), p.y(), p.z());
  f->generator = std::make_unique<Generator>(f->points, PointMap(), std::size_t(s.scales),
                                             static_cast<float>(s.voxelSize));
  // Per scale: the three normalised eigenvalues, the vertical dispersion, the column
  // heights (relative, below and above clipped), the verticality.
  const Generator& g = *f->generator;
  using H = ColumnHeight::Kind;
  for (std::size_t k = 0; k < g.number_of_scales(); ++k) {
    for (unsigned j = 0; j < 3; ++j) {
      f->set.add_with_scale_id<Generator::Eigenvalue>(k, f->points, g.eigen(k), j);
    }
    f->set.add_with_scale_id<Generator::Dispersion>(k, f->points, PointMap(), g.grid(k),
                                                    g.radius_neighbors(k));
    const ColumnHeight::Ptr below =
        std::make_shared<Generator::Height_below>(f->points, PointMap(), g.grid(k));
    const ColumnHeight::Ptr above =
        std::make_shared<Generator::Height_above>(f->points, PointMap(), g.grid(k));
    f->set.add_with_scale_id<ColumnHeight>(k, below, above, H::Relative, "relative_height");
    f->set.add_with_scale_id<ColumnHeight>(k, below, above, H::BelowClipped, "height_below");
    f->set.add_with_scale_id<ColumnHeight>(k, below, above, H::AboveClipped, "height_above");
    f->set.add_with_scale_id<Verticality>(k, g.eigen(k));
  }
  // The forest only needs as many labels as classes; their names are the indices (the codes
  // live in the Model).
  for (std::size_t k = 0; k < classes; ++k) f->labels.add(std::to_string(k).c_str());
  return f;
}

}  // namespace

std::size_t featureCount(const FeatureSettings& s) {
  return kPerScale * static_cast<std::size_t>(s.scales);
}

Result<Trained> trainForest(const std::vector<Eigen::Vector3f>& points,
                            const std::vector<int>& truth, std::size_t classes,
                            const TrainSettings& settings, const Progress& progress) {
  progress.report(0.0, "features");
  auto f = makeFeatures(points, settings.features, classes);
  if (f->set.size() != featureCount(settings.features)) {
    return Error::unsupported("CGAL gave " + std::to_string(f->set.size()) +
                              " features per point, not the " +
                              std::to_string(featureCount(settings.features)) + " expected");
  }
  if (progress.cancelled()) return Error::cancelled();
  progress.report(0.4, "training the random forest");
  Forest forest(f->labels, f->set);
  forest.train<CGAL::Sequential_tag>(truth, true, std::size_t(settings.trees),
                                     std::size_t(settings.maxDepth));
  std::ostringstream out;
  forest.save_configuration(out);
  progress.report(1.0, "trained");
  return Trained{out.str(), f->set.size()};
}

Result<std::vector<int>> predictForest(const std::vector<Eigen::Vector3f>& points,
                                       const Model& model, const PredictSettings& settings,
                                       const Progress& progress) {
  progress.report(0.0, "features");
  const std::size_t classes = model.classes.size();
  auto f = makeFeatures(points, model.features, classes);
  if (f->set.size() != model.featureCount) {
    return Error::format("the model was trained on " + std::to_string(model.featureCount) +
                         " features per point, this build computes " +
                         std::to_string(f->set.size()));
  }
  if (progress.cancelled()) return Error::cancelled();
  Forest forest(f->labels, f->set);
  std::istringstream in(model.forest);
  forest.load_configuration(in);
  if (!in) return Error::format("the model's forest could not be read");

  // Probabilities per point in chunks (each chunk's rows written by one worker).
  const std::size_t n = points.size();
  constexpr std::size_t kChunk = 4096;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<float> prob(n * classes, 0.f);
  progress.report(0.4, "predicting");
  parallelFor(
      chunks,
      [&](std::size_t c) {
        if (progress.cancelled()) return;
        std::vector<float> out;
        for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) {
          forest(i, out);
          std::copy(out.begin(), out.end(), prob.begin() + std::ptrdiff_t(i * classes));
        }
      },
      settings.threads);
  if (progress.cancelled()) return Error::cancelled();

  std::vector<float> smooth;
  const std::vector<float>* use = &prob;
  if (settings.smoothRadius > 0) {
    progress.report(0.75, "smoothing");
    // The sphere query on the finest scale's tree (the raw points); neighbours come in the
    // tree's order, the same in every run, so the sums are too.
    const auto query = f->generator->neighborhood(0).sphere_neighbor_query(
        static_cast<float>(settings.smoothRadius));
    smooth.assign(n * classes, 0.f);
    parallelFor(
        chunks,
        [&](std::size_t c) {
          if (progress.cancelled()) return;
          std::vector<std::uint32_t> near;
          for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) {
            near.clear();
            query(f->points[i], std::back_inserter(near));
            float* row = &smooth[i * classes];
            for (const std::uint32_t j : near) {
              for (std::size_t k = 0; k < classes; ++k) row[k] += prob[j * classes + k];
            }
          }
        },
        settings.threads);
    if (progress.cancelled()) return Error::cancelled();
    use = &smooth;
  }
  std::vector<int> best(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const float* row = &(*use)[i * classes];
    best[i] = static_cast<int>(std::max_element(row, row + classes) - row);
  }
  progress.report(1.0, "predicted");
  return best;
}

}  // namespace traverse::classify::internal

