#include "compare/Distances.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <tuple>
#include <utility>

#include "compare/internal/Nearest.hpp"
#include "compare/internal/Sampling.hpp"
#include "core/Parallel.hpp"
#include "spatial/PlaneFit.hpp"
#include "spatial/PointGrid.hpp"

namespace traverse::compare {
namespace {

using Neighbours = std::vector<std::pair<float, std::uint32_t>>;

// Two unit vectors spanning the plane of `normal`.
std::pair<Eigen::Vector3d, Eigen::Vector3d> planeAxes(const Eigen::Vector3d& normal) {
  const Eigen::Vector3d seed =
      std::abs(normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = normal.cross(seed).normalized();
  return {u, normal.cross(u)};
}

spatial::PlaneFit fitNeighbours(const spatial::PointGrid& grid, const Neighbours& nb) {
  spatial::PlaneMoments m;
  for (const auto& [d2, j] : nb) m.add(grid.point(j));
  return m.fit();
}

// Distance from q to the height field h = c0 u^2 + c1 uv + c2 v^2 + c3 u + c4 v + c5 fitted
// to the neighbours in their plane's frame (measured along the plane's normal, as a local
// quadric model is); negative when the fit is ill-conditioned.
double quadricDistance(const spatial::PointGrid& grid, const Neighbours& nb,
                       const spatial::PlaneFit& plane, const Eigen::Vector3d& q) {
  const auto [u, v] = planeAxes(plane.normal);
  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
  double scale2 = 0.0;
  for (const auto& [d2, j] : nb) {
    scale2 = std::max(scale2, (grid.point(j).cast<double>() - plane.centroid).squaredNorm());
  }
  const double s = 1.0 / std::sqrt(std::max(scale2, 1e-18));  // unit-size coordinates
  const auto row = [&](const Eigen::Vector3d& p, double& h) {
    const Eigen::Vector3d r = (p - plane.centroid) * s;
    const double x = r.dot(u), y = r.dot(v);
    h = r.dot(plane.normal);
    Eigen::Matrix<double, 6, 1> a;
    a << x * x, x * y, y * y, x, y, 1.0;
    return a;
  };
  for (const auto& [d2, j] : nb) {
    double h = 0.0;
    const Eigen::Matrix<double, 6, 1> a = row(grid.point(j).cast<double>(), h);
    ata += a * a.transpose();
    atb += a * h;
  }
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(ata);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-9)) return -1.0;
  const Eigen::Matrix<double, 6, 1> c = ldlt.solve(atb);
  double h = 0.0;
  const Eigen::Matrix<double, 6, 1> a = row(q, h);
  return std::abs(h - a.dot(c)) / s;
}

struct PointDistance {
  float distance;
  bool fallback;
};

class Measurer {
 public:
  // `coarse`: the same points in cells 6x larger, for B's points far from A (strays): their
  // search would visit many small empty cells.
  Measurer(const spatial::PointGrid& grid, const spatial::PointGrid& coarse,
           const DistanceSettings& s)
      : grid_(grid), coarse_(coarse), s_(s) {}

  PointDistance operator()(const Eigen::Vector3f& q, Neighbours& nb) const {
    const float maxD = static_cast<float>(std::min(s_.maxDistance, 3.0e38));
    if (s_.model == DistanceModel::Nearest) {
      const auto [d2, j] = internal::nearestPoint(grid_, q, maxD, nb, &coarse_);
      if (j < 0) return {std::numeric_limits<float>::quiet_NaN(), false};
      return {std::sqrt(d2), false};
    }
    // A point far from A (a stray) searches the coarse cells: the same points, fewer cells.
    const float nearby = 4.0f * grid_.cell();
    const bool far = internal::nearestPoint(grid_, q, std::min(maxD, nearby), nb).second < 0;
    const spatial::PointGrid& g = far ? coarse_ : grid_;
    g.kNearest(q, static_cast<std::size_t>(s_.neighbours), maxD, nb);
    if (nb.empty()) return {std::numeric_limits<float>::quiet_NaN(), false};
    const float nearest = std::sqrt(nb.front().first);
    if (s_.modelRadius > 0.0) {
      const float r2 = static_cast<float>(s_.modelRadius * s_.modelRadius);
      while (!nb.empty() && nb.back().first > r2) nb.pop_back();
    }
    const std::size_t need = s_.model == DistanceModel::Plane ? 3 : 6;
    if (nb.size() < need) return {nearest, true};
    const spatial::PlaneFit plane = fitNeighbours(g, nb);
    if (!plane.valid()) return {nearest, true};
    const Eigen::Vector3d qd = q.cast<double>();
    double d = std::abs(plane.distance(qd));
    if (s_.model == DistanceModel::Quadric) {
      d = quadricDistance(g, nb, plane, qd);
      if (d < 0.0) return {nearest, true};
    }
    return {std::min(nearest, static_cast<float>(d)), false};
  }

 private:
  const spatial::PointGrid& grid_;
  const spatial::PointGrid& coarse_;
  const DistanceSettings& s_;
};

}  // namespace

const char* distanceModelName(DistanceModel m) {
  switch (m) {
    case DistanceModel::Nearest: return "nearest";
    case DistanceModel::Plane: return "plane";
    case DistanceModel::Quadric: return "quadric";
  }
  return "nearest";
}

Result<DistanceModel> parseDistanceModel(const std::string& name) {
  for (auto m : {DistanceModel::Nearest, DistanceModel::Plane, DistanceModel::Quadric}) {
    if (name == distanceModelName(m)) return m;
  }
  return Error::invalid("the distance model must be nearest, plane or quadric, not '" + name +
                        "'");
}

Status DistanceSettings::validate() const {
  if (model == DistanceModel::Plane && neighbours < 3) {
    return Error::invalid("a local plane needs at least 3 neighbours");
  }
  if (model == DistanceModel::Quadric && neighbours < 6) {
    return Error::invalid("a local quadric needs at least 6 neighbours");
  }
  if (neighbours > 1000) return Error::invalid("at most 1000 neighbours per local model");
  if (!(modelRadius >= 0.0) || !std::isfinite(modelRadius)) {
    return Error::invalid("the model radius must be a finite number >= 0 m");
  }
  if (!(maxDistance > 0.0)) return Error::invalid("the maximum distance must be > 0 m");
  if (threads < 1) return Error::invalid("threads must be at least 1");
  return {};
}

Status checkCloud(const PointCloud& cloud, const std::string& what) {
  if (cloud.empty()) return Error::invalid(what + " holds no points");
  if (auto st = cloud.validate(); !st) return st;
  if (!cloud.origin.allFinite()) return Error::invalid(what + " has a non-finite origin");
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.positions[i].allFinite()) {
      return Error::invalid(what + " has a NaN or infinite coordinate at point " +
                            std::to_string(i));
    }
  }
  return {};
}

Result<DistanceResult> cloudToCloud(const PointCloud& a, const PointCloud& b,
                                    const DistanceSettings& settings, const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  TRAVERSE_TRY(checkCloud(a, "the reference cloud A"));
  TRAVERSE_TRY(checkCloud(b, "the compared cloud B"));
  DistanceResult r;
  r.cell = internal::gridCell(a.positions);
  progress.report(0.0, "indexing the reference cloud");
  const spatial::PointGrid gridA(a.positions, static_cast<float>(r.cell));
  // B's points in cells of a few of A's: neighbouring queries run one after the other and
  // hit the same cells of A (cache), and the blocks are what the workers share out.
  const spatial::PointGrid gridB(b.positions, static_cast<float>(r.cell) * 4.0f);
  const Eigen::Vector3f offset = (b.origin - a.origin).cast<float>();
  const spatial::PointGrid coarseA(a.positions, static_cast<float>(r.cell) * 6.0f);
  const Measurer measure(gridA, coarseA, settings);
  r.distance.assign(b.size(), 0.0f);
  std::vector<std::uint8_t> fallback(b.size(), 0);
  const std::size_t cells = gridB.cellCount();
  const std::size_t blocks = std::min<std::size_t>(cells, 512);
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  parallelFor(
      blocks,
      [&](std::size_t k) {
        if (cancelled.load() || progress.cancelled()) {
          cancelled = true;
          return;
        }
        Neighbours nb;
        for (std::size_t c = cells * k / blocks; c < cells * (k + 1) / blocks; ++c) {
          for (const std::uint32_t* i = gridB.cellBegin(c); i != gridB.cellEnd(c); ++i) {
            const PointDistance d = measure(b.positions[*i] + offset, nb);
            r.distance[*i] = d.distance;
            fallback[*i] = d.fallback ? 1 : 0;
          }
        }
        progress.report(0.05 + 0.95 * static_cast<double>(++done) / blocks, "distances");
      },
      settings.threads);
  if (cancelled) return Error::cancelled();
  for (std::size_t i = 0; i < b.size(); ++i) {
    r.beyond += std::isnan(r.distance[i]) ? 1 : 0;
    r.modelFallbacks += fallback[i];
  }
  return r;
}

}  // namespace traverse::compare
