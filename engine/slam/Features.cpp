#include "slam/Features.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace traverse::slam {
namespace {

constexpr int kSectors = 6;
constexpr float kPlaneTolerance = 0.03f;  // [m] inlier distance of the PCA plane

// Indices of the kept points, grouped by ring in measurement order.
std::vector<std::vector<std::uint32_t>> ringOrder(const PointCloud& sweep,
                                                  const FeatureSettings& s) {
  std::vector<std::vector<std::uint32_t>> rings;
  const float min2 = static_cast<float>(s.minRange * s.minRange);
  const float max2 = static_cast<float>(s.maxRange * s.maxRange);
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const float r2 = sweep.positions[i].squaredNorm();
    if (r2 < min2 || r2 > max2) continue;
    const std::size_t ring = sweep.ring[i];
    if (ring >= rings.size()) rings.resize(ring + 1);
    rings[ring].push_back(static_cast<std::uint32_t>(i));
  }
  return rings;
}

// LOAM-style smoothness: |sum(p_j - p_i)| / (2w |p_i|); negative where the window crosses a
// range discontinuity (occlusion edge, missing returns) and so says nothing.
std::vector<float> ringCurvature(const PointCloud& sweep, const std::vector<std::uint32_t>& ring,
                                 int w) {
  const int n = static_cast<int>(ring.size());
  std::vector<float> c(n, -1.0f);
  std::vector<float> range(n);
  for (int i = 0; i < n; ++i) range[i] = sweep.positions[ring[i]].norm();
  for (int i = w; i + w < n; ++i) {
    const Eigen::Vector3f& p = sweep.positions[ring[i]];
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    bool continuous = true;
    for (int j = i - w; j <= i + w && continuous; ++j) {
      continuous = std::abs(range[j] - range[i]) < 0.1f * range[i] + 0.05f;
      sum += sweep.positions[ring[j]] - p;
    }
    if (continuous) c[i] = sum.norm() / (2.0f * w * range[i]);
  }
  return c;
}

// The points bucketed by cell: one probe of the key index per cell, then the cell's points
// (in their input order) from one array. Its tables live in a GridStorage the caller keeps
// per thread, so a grid built per sweep allocates only when a sweep outgrows the last.
struct GridStorage {
  spatial::KeyIndex index;
  std::vector<std::uint32_t> start;  // per cell, its first entry in order (+ end)
  std::vector<std::uint32_t> order;  // point indices by cell, in input order within one
  std::vector<std::uint32_t> cellOfPoint, count;
};

class Grid {
 public:
  Grid(const std::vector<Eigen::Vector3f>& pts, double cell, GridStorage& storage)
      : pts_(pts), cell_(cell), index_(storage.index), start_(storage.start),
        order_(storage.order) {
    index_.clear();
    index_.reserve(pts.size() / 4 + 1);
    auto& cellOfPoint = storage.cellOfPoint;
    auto& count = storage.count;
    cellOfPoint.resize(pts.size());
    count.clear();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto [c, added] = index_.insert(keyOf(pts[i]));
      if (added) count.push_back(0);
      ++count[c];
      cellOfPoint[i] = c;
    }
    // start_ holds each cell's first entry, then (filling) its next free entry, then the end.
    start_.assign(count.size() + 1, 0);
    for (std::size_t c = 0; c < count.size(); ++c) start_[c + 1] = start_[c] + count[c];
    order_.resize(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      order_[start_[cellOfPoint[i]]++] = static_cast<std::uint32_t>(i);
    }
    for (std::size_t c = count.size(); c > 0; --c) start_[c] = start_[c - 1];
    start_[0] = 0;
  }
  // f(p) for the points of the 27 cells around q's, in cell order, leaving out the cells
  // farther than `radius` (at most one cell) from q: none of their points is within it.
  template <class F>
  void around(const Eigen::Vector3f& q, float radius, F&& f) const {
    const int x = cellOf(q.x()), y = cellOf(q.y()), z = cellOf(q.z());
    float gap2[3][3];  // per axis, squared distance of q from the slab of cell -1, 0, +1
    for (int a = 0; a < 3; ++a) {
      const int c = a == 0 ? x : (a == 1 ? y : z);
      const double low = c * cell_, high = low + cell_;
      gap2[a][0] = static_cast<float>((q[a] - low) * (q[a] - low));
      gap2[a][1] = 0.0f;
      gap2[a][2] = static_cast<float>((high - q[a]) * (high - q[a]));
    }
    // Shrunk so that float rounding never lets a bound exceed a point's distance.
    const float r2 = radius * radius / 0.999f;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const float gxy = gap2[0][dx + 1] + gap2[1][dy + 1];
        if (gxy > r2) continue;
        for (int dz = -1; dz <= 1; ++dz) {
          if (gxy + gap2[2][dz + 1] > r2) continue;
          const std::uint32_t c = index_.find(packVoxel(x + dx, y + dy, z + dz));
          if (c == spatial::KeyIndex::kNone) continue;
          for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) f(pts_[order_[k]]);
        }
      }
  }

 private:
  int cellOf(float v) const { return static_cast<int>(std::floor(v / cell_)); }
  std::uint64_t keyOf(const Eigen::Vector3f& p) const {
    return packVoxel(cellOf(p.x()), cellOf(p.y()), cellOf(p.z()));
  }
  const std::vector<Eigen::Vector3f>& pts_;
  double cell_;
  spatial::KeyIndex& index_;
  std::vector<std::uint32_t>& start_;
  std::vector<std::uint32_t>& order_;
};

Eigen::Vector3f planeNormal(const Grid& grid, const Eigen::Vector3f& q, float radius,
                            int minInliers, int* neighbours = nullptr) {
  const float r2 = radius * radius;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  // The 6 distinct sums of d d^T (xx, xy, xz, yy, yz, zz): the same products as the full
  // matrix's, added in the same order.
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  int n = 0;
  thread_local std::vector<Eigen::Vector3f> near;
  near.clear();
  grid.around(q, radius, [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3f df = p - q;
    if (df.squaredNorm() > r2) return;
    near.push_back(p);
    const Eigen::Vector3d d = df.cast<double>();
    sum += d;
    xx += d.x() * d.x();
    xy += d.x() * d.y();
    xz += d.x() * d.z();
    yy += d.y() * d.y();
    yz += d.y() * d.z();
    zz += d.z() * d.z();
    ++n;
  });
  if (neighbours) *neighbours = n;
  if (n < std::max(minInliers, 5)) return Eigen::Vector3f::Zero();
  Eigen::Matrix3d outer;
  outer << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = outer / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
  // A plane: spread in two directions, thin in the third (a single ring is a line).
  if (ev(1) < 0.1 * ev(2) || ev(0) > 0.1 * ev(1)) return Eigen::Vector3f::Zero();
  const Eigen::Vector3f normal = eig.eigenvectors().col(0).cast<float>();
  const Eigen::Vector3f centre = (q.cast<double>() + mean).cast<float>();
  int inliers = 0;
  for (const auto& p : near) inliers += std::abs(normal.dot(p - centre)) < kPlaneTolerance;
  if (inliers < minInliers || std::abs(normal.dot(q - centre)) > kPlaneTolerance) {
    return Eigen::Vector3f::Zero();
  }
  // Normals face the sensor (the sweep origin) so map normals of one surface agree.
  return normal.dot(q) > 0 ? Eigen::Vector3f(-normal) : normal;
}

}  // namespace

std::vector<Eigen::Vector3f> estimateNormals(const std::vector<Eigen::Vector3f>& queries,
                                             const std::vector<Eigen::Vector3f>& support,
                                             double radius, int minInliers) {
  thread_local GridStorage storage;
  const Grid grid(support, radius, storage);
  std::vector<Eigen::Vector3f> normals(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    normals[i] = planeNormal(grid, queries[i], static_cast<float>(radius), minInliers);
  }
  return normals;
}

SweepFeatures extractFeatures(const PointCloud& sweep, const FeatureSettings& s) {
  SweepFeatures f;
  const auto rings = ringOrder(sweep, s);
  SweepPoints all;
  for (const auto& ring : rings) {
    for (auto i : ring) {
      all.points.push_back(sweep.positions[i]);
      all.time.push_back(sweep.time[i]);
    }
  }
  f.dense = voxelDownsample(all, s.denseVoxel);
  thread_local GridStorage storage;
  const Grid grid(f.dense.points, s.normalRadius, storage);
  const float radius = static_cast<float>(s.normalRadius);
  auto add = [&](SweepPoints& to, std::uint32_t i, const Eigen::Vector3f& n) {
    to.points.push_back(sweep.positions[i]);
    to.time.push_back(sweep.time[i]);
    to.normals.push_back(n);
  };
  for (const auto& ring : rings) {
    const auto c = ringCurvature(sweep, ring, s.halfWindow);
    const int n = static_cast<int>(ring.size());
    std::vector<char> taken(n, 0);
    for (int sector = 0; sector < kSectors; ++sector) {
      const int begin = n * sector / kSectors, end = n * (sector + 1) / kSectors;
      std::vector<int> order;
      for (int i = begin; i < end; ++i)
        if (c[i] >= 0) order.push_back(i);
      std::sort(order.begin(), order.end(), [&](int a, int b) { return c[a] < c[b]; });
      int planar = 0;
      for (int i : order) {  // smoothest first
        if (planar >= s.perSector || c[i] > s.planarCurvature) break;
        if (taken[i]) continue;
        const auto& p = sweep.positions[ring[i]];
        // Far floor and ceiling points have only their own ring around them: smooth along
        // the ring is all one sweep can say, the map's planes judge them later.
        int neighbours = 0;
        const auto normal = planeNormal(grid, p, radius, s.planarNeighbours, &neighbours);
        if (normal.isZero() && neighbours >= 2 * s.planarNeighbours) continue;
        add(f.planar, ring[i], normal);
        ++planar;
        for (int j = std::max(0, i - 2); j <= std::min(n - 1, i + 2); ++j) taken[j] = 1;
      }
      int angular = 0;
      for (auto it = order.rbegin(); it != order.rend(); ++it) {  // sharpest first
        const int i = *it;
        if (angular >= s.perSector / 3 || c[i] < s.angularCurvature) break;
        if (taken[i]) continue;
        const auto& p = sweep.positions[ring[i]];
        if (!planeNormal(grid, p, radius, s.planarNeighbours).isZero()) continue;
        add(f.angular, ring[i], Eigen::Vector3f::Zero());
        ++angular;
        for (int j = std::max(0, i - s.halfWindow); j <= std::min(n - 1, i + s.halfWindow); ++j)
          taken[j] = 1;
      }
    }
  }
  return f;
}

}  // namespace traverse::slam
