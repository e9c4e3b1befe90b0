#include "slam/RecoveryFilter.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace traverse::slam {
namespace {

// Points hashed into cubic cells of `cell` metres; neighbours come from the 27 cells around.
class CellGrid {
 public:
  CellGrid(const std::vector<Eigen::Vector3f>& points, double cell)
      : points_(points), inv_(1.0 / cell) {
    for (std::size_t i = 0; i < points.size(); ++i) cells_[keyOf(points[i])].push_back(i);
  }

  template <typename Visit>
  void forNeighbours(const Eigen::Vector3f& q, Visit&& visit) const {
    const int x = coord(q.x()), y = coord(q.y()), z = coord(q.z());
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(packVoxel(x + dx, y + dy, z + dz));
          if (it == cells_.end()) continue;
          for (std::size_t j : it->second) visit(j, points_[j]);
        }
      }
    }
  }

 private:
  int coord(float v) const { return static_cast<int>(std::floor(v * inv_)); }
  std::uint64_t keyOf(const Eigen::Vector3f& p) const {
    return packVoxel(coord(p.x()), coord(p.y()), coord(p.z()));
  }
  const std::vector<Eigen::Vector3f>& points_;
  double inv_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

SweepPoints passthrough(const SweepPoints& in, double maxRange) {
  SweepPoints out;
  const float max2 = static_cast<float>(maxRange * maxRange);
  const bool times = in.time.size() == in.size(), normals = in.normals.size() == in.size();
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in.points[i].squaredNorm() > max2) continue;
    out.points.push_back(in.points[i]);
    if (times) out.time.push_back(in.time[i]);
    if (normals) out.normals.push_back(in.normals[i]);
  }
  return out;
}

// Mean distance of each point to its k nearest neighbours; a point with fewer than k within
// the searched cells counts the missing ones at `far`.
std::vector<float> meanNeighbourDistance(const SweepPoints& s, const CellGrid& grid, int k,
                                         float far) {
  std::vector<float> mean(s.size());
  std::vector<float> d;
  for (std::size_t i = 0; i < s.size(); ++i) {
    d.clear();
    grid.forNeighbours(s.points[i], [&](std::size_t j, const Eigen::Vector3f& p) {
      if (j != i) d.push_back((p - s.points[i]).norm());
    });
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(k), d.size());
    std::partial_sort(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(n), d.end());
    float sum = 0;
    for (std::size_t m = 0; m < n; ++m) sum += std::min(d[m], far);
    sum += far * static_cast<float>(static_cast<std::size_t>(k) - n);
    mean[i] = sum / static_cast<float>(k);
  }
  return mean;
}

SweepPoints removeOutliers(const SweepPoints& s, int k, double stdDevs, double cell) {
  if (s.size() < 2 || k <= 0) return s;
  const CellGrid grid(s.points, cell);
  const auto mean = meanNeighbourDistance(s, grid, k, static_cast<float>(1.5 * cell));
  double sum = 0, sum2 = 0;
  for (float m : mean) {
    sum += m;
    sum2 += static_cast<double>(m) * m;
  }
  const double n = static_cast<double>(mean.size());
  const double mu = sum / n, sigma = std::sqrt(std::max(0.0, sum2 / n - mu * mu));
  const double limit = mu + stdDevs * sigma;
  SweepPoints out;
  const bool times = s.time.size() == s.size(), normals = s.normals.size() == s.size();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (mean[i] > limit) continue;
    out.points.push_back(s.points[i]);
    if (times) out.time.push_back(s.time[i]);
    if (normals) out.normals.push_back(s.normals[i]);
  }
  return out;
}

// Projects every point whose neighbourhood is planar onto the neighbours' plane.
std::size_t projectOntoPlanes(SweepPoints& s, double radius) {
  const std::vector<Eigen::Vector3f> original = s.points;
  const CellGrid grid(original, radius);
  const float r2 = static_cast<float>(radius * radius);
  const bool normals = s.normals.size() == s.size();
  std::size_t projected = 0;
  for (std::size_t i = 0; i < original.size(); ++i) {
    const Eigen::Vector3f& q = original[i];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int count = 0;
    grid.forNeighbours(q, [&](std::size_t, const Eigen::Vector3f& p) {
      if ((p - q).squaredNorm() > r2) return;
      const Eigen::Vector3d v = p.cast<double>();
      sum += v;
      outer += v * v.transpose();
      ++count;
    });
    if (count < 6) continue;
    const Eigen::Vector3d centre = sum / count;
    const Eigen::Matrix3d cov = outer / count - centre * centre.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d l = eig.eigenvalues();  // ascending
    // Planar: flat across, spread in two directions (a single ring's line is not a plane).
    if (!(l(0) < 0.05 * l(1)) || !(l(1) > 0.1 * l(2))) continue;
    const Eigen::Vector3d n = eig.eigenvectors().col(0);
    const Eigen::Vector3d p = q.cast<double>();
    s.points[i] = (p - n * n.dot(p - centre)).cast<float>();
    if (normals) s.normals[i] = n.cast<float>();
    ++projected;
  }
  return projected;
}

}  // namespace

SweepPoints filterForRecovery(const SweepPoints& in, const RecoveryFilterSettings& settings,
                              RecoveryFilterStats* stats) {
  SweepPoints near = passthrough(in, settings.maxRange);
  const double cell = std::max(settings.mlsRadius, 0.1);
  SweepPoints kept = removeOutliers(near, settings.sorNeighbours, settings.sorStdDev, cell);
  const std::size_t projected = projectOntoPlanes(kept, settings.mlsRadius);
  if (stats != nullptr) *stats = {in.size(), near.size(), kept.size(), projected};
  return kept;
}

}  // namespace traverse::slam
