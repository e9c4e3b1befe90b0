#pragma once
// Internal: a hash grid over 2D points for radius queries (engine/measure only).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace traverse::measure::internal {

inline std::int64_t cellKey(std::int64_t ix, std::int64_t iy) {
  return (ix << 32) ^ (iy & 0xffffffffLL);
}

class Grid2d {
 public:
  Grid2d(const std::vector<Eigen::Vector2d>& points, const std::vector<std::size_t>& subset,
         double cell)
      : points_(points), cell_(cell) {
    for (std::size_t k : subset) cells_[keyOf(points[k])].push_back(k);
  }
  // Calls f(index) for every stored point within r of p.
  template <class F>
  void forNear(const Eigen::Vector2d& p, double r, F&& f) const {
    const auto x0 = index(p.x() - r), x1 = index(p.x() + r);
    const auto y0 = index(p.y() - r), y1 = index(p.y() + r);
    for (auto ix = x0; ix <= x1; ++ix) {
      for (auto iy = y0; iy <= y1; ++iy) {
        const auto it = cells_.find(cellKey(ix, iy));
        if (it == cells_.end()) continue;
        for (std::size_t k : it->second) {
          if ((points_[k] - p).squaredNorm() <= r * r) f(k);
        }
      }
    }
  }

 private:
  std::int64_t index(double v) const { return static_cast<std::int64_t>(std::floor(v / cell_)); }
  std::int64_t keyOf(const Eigen::Vector2d& p) const { return cellKey(index(p.x()), index(p.y())); }
  const std::vector<Eigen::Vector2d>& points_;
  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

}  // namespace traverse::measure::internal
