#include "measure/PointSnapper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/Result.hpp"

namespace traverse::measure {

PointSnapper::PointSnapper(const PointCloud& cloud, double cell) : cell_(cell) {
  if (!(cell > 0)) throw PreconditionError("PointSnapper: cell must be > 0");
  positions_.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    positions_.push_back(cloud.world(i));
    const Eigen::Vector3i c = cellOf(positions_.back());
    cells_[keyOf(c.x(), c.y(), c.z())].push_back(i);
  }
}

// 21 bits per axis: unique for clouds within +-100 km of zero at 5 cm cells.
std::int64_t PointSnapper::keyOf(std::int64_t ix, std::int64_t iy, std::int64_t iz) const {
  constexpr std::int64_t mask = (1 << 21) - 1;
  return ((ix & mask) << 42) | ((iy & mask) << 21) | (iz & mask);
}

Eigen::Vector3i PointSnapper::cellOf(const Eigen::Vector3d& p) const {
  return (p / cell_).array().floor().cast<int>();
}

std::optional<SnapResult> PointSnapper::nearest(const Eigen::Vector3d& query,
                                                double maxDistance) const {
  if (positions_.empty() || !query.allFinite()) return std::nullopt;
  const Eigen::Vector3i c = cellOf(query);
  const int maxShell = static_cast<int>(std::ceil(maxDistance / cell_)) + 1;
  std::optional<SnapResult> best;
  double best2 = maxDistance * maxDistance;
  // Shell s holds the cells at Chebyshev distance s; any point in it is at least
  // (s - 1) * cell away, so once that exceeds the best distance the search is done.
  for (int s = 0; s <= maxShell; ++s) {
    if (best && (s - 1) * cell_ > std::sqrt(best2)) break;
    for (int dx = -s; dx <= s; ++dx) {
      for (int dy = -s; dy <= s; ++dy) {
        for (int dz = -s; dz <= s; ++dz) {
          if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != s) continue;
          const auto it = cells_.find(keyOf(c.x() + dx, c.y() + dy, c.z() + dz));
          if (it == cells_.end()) continue;
          for (std::size_t i : it->second) {
            const double d2 = (positions_[i] - query).squaredNorm();
            if (d2 <= best2 && (!best || d2 < best->distance * best->distance)) {
              best2 = d2;
              best = SnapResult{i, positions_[i], std::sqrt(d2)};
            }
          }
        }
      }
    }
  }
  return best;
}

}  // namespace traverse::measure
