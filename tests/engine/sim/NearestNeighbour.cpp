#include "NearestNeighbour.hpp"

#include <algorithm>
#include <cmath>

namespace traverse::test {

VoxelIndex::VoxelIndex(const std::vector<Eigen::Vector3f>& points, float cell)
    : points_(points), cell_(cell) {
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f c = points[i] / cell;
    cells_[key(static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y())),
               static_cast<int>(std::floor(c.z())))]
        .push_back(i);
  }
}

std::int64_t VoxelIndex::key(int x, int y, int z) const {
  return (static_cast<std::int64_t>(x) & 0x1FFFFF) << 42 |
         (static_cast<std::int64_t>(y) & 0x1FFFFF) << 21 | (static_cast<std::int64_t>(z) & 0x1FFFFF);
}

float VoxelIndex::nearest(const Eigen::Vector3f& q) const {
  const Eigen::Vector3f c = q / cell_;
  const int cx = static_cast<int>(std::floor(c.x())), cy = static_cast<int>(std::floor(c.y())),
            cz = static_cast<int>(std::floor(c.z()));
  float best = cell_ * cell_;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        auto it = cells_.find(key(cx + dx, cy + dy, cz + dz));
        if (it == cells_.end()) continue;
        for (auto i : it->second) best = std::min(best, (points_[i] - q).squaredNorm());
      }
    }
  }
  return std::sqrt(best);
}

NnStats nnStats(const VoxelIndex& index, const std::vector<Eigen::Vector3f>& queries, float cell) {
  NnStats s;
  if (queries.empty()) return s;
  std::vector<float> d;
  d.reserve(queries.size());
  std::size_t far = 0;
  for (const auto& q : queries) {
    d.push_back(index.nearest(q));
    if (d.back() >= cell * 0.999f) ++far;
    s.mean += d.back();
  }
  s.mean /= static_cast<double>(queries.size());
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  s.median = d[d.size() / 2];
  s.farFraction = static_cast<double>(far) / static_cast<double>(queries.size());
  return s;
}

}  // namespace traverse::test
