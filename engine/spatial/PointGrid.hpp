#pragma once
// Neighbour queries on a fixed set of points: points bucketed into cubic cells of `cell`
// metres (sorted by VoxelKey, an open-addressing table from a cell's key to its range). The
// one neighbour grid of the engine: filters, planes, comparison and the reflection filter
// use it. Radius queries visit the cells the query ball touches; a cell size near the usual
// radius is fastest.
//
//   PointGrid grid(points, 0.05f);
//   auto i = grid.nearest(q, 0.05f);            // -1 when none within 5 cm
//   grid.forEachWithin(q, 0.1f, [&](std::uint32_t j, float d2) { ... });
//
// The grid keeps a pointer to the points: they must outlive it and not move. Building is
// O(n log n), single-threaded; queries are const and thread-safe. Deterministic: equal inputs
// give equal answers (ties go to the lower index).
#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "spatial/VoxelKey.hpp"

namespace traverse::spatial {

class PointGrid {
 public:
  PointGrid(const std::vector<Eigen::Vector3f>& points, float cell);
  PointGrid(const Eigen::Vector3f* points, std::size_t count, float cell);

  std::size_t size() const { return count_; }
  float cell() const { return cell_; }
  const Eigen::Vector3f& point(std::uint32_t i) const { return points_[i]; }

  // Index of the nearest point within maxDistance [m] of q, or -1.
  std::int64_t nearest(const Eigen::Vector3f& q, float maxDistance) const;
  // True when some point lies within `radius` of q.
  bool anyWithin(const Eigen::Vector3f& q, float radius) const;
  // How many points lie within `radius` of q, counting up to `limit` (then it stops).
  std::size_t countWithin(const Eigen::Vector3f& q, float radius, std::size_t limit) const {
    std::size_t n = 0;
    visitWithin(q, radius, [&](std::uint32_t, float) { return ++n >= limit; });
    return n;
  }
  // The k nearest points to q within maxDistance as (squared distance, index) pairs, nearest
  // first (ties to the lower index); fewer when fewer lie that close. Cells are visited in
  // shells around q's own, stopping once no unvisited cell can hold a nearer point. `out` is
  // reused so a loop of queries allocates nothing.
  void kNearest(const Eigen::Vector3f& q, std::size_t k, float maxDistance,
                std::vector<std::pair<float, std::uint32_t>>& out) const;
  // fn(index, squaredDistance) for every point within `radius` of q, cell by cell.
  template <class Fn>
  void forEachWithin(const Eigen::Vector3f& q, float radius, Fn&& fn) const;

  // The occupied cells: count, the points of cell c (indices into the points), its key.
  std::size_t cellCount() const { return cellKeys_.size(); }
  const std::uint32_t* cellBegin(std::size_t c) const { return order_.data() + cellStart_[c]; }
  const std::uint32_t* cellEnd(std::size_t c) const { return order_.data() + cellStart_[c + 1]; }
  std::uint64_t cellKey(std::size_t c) const { return cellKeys_[c]; }
  // The cell holding integer coordinates (x, y, z), or -1 when it is empty.
  std::int64_t findCell(int x, int y, int z) const;
  Eigen::Vector3i cellOf(const Eigen::Vector3f& p) const { return voxelOf(p, inverse_); }

  // Copies the points into `sorted` in cell order and points the grid at that copy: then a
  // cell's points sit side by side in memory, and the grid is the one a build over the copy
  // would give (same cells, index j = the j-th point of the copy), without building it again.
  // Returns, per point of the copy, its index in the points the grid was built on. `sorted`
  // must outlive the grid and not be resized.
  std::vector<std::uint32_t> moveToCellOrder(std::vector<Eigen::Vector3f>& sorted);

 private:
  void build();
  // fn(index, squaredDistance) for the points within `radius` of q until fn returns true;
  // true when it did.
  template <class Fn>
  bool visitWithin(const Eigen::Vector3f& q, float radius, Fn&& fn) const;
  const Eigen::Vector3f* points_;
  std::size_t count_;
  float cell_, inverse_;
  std::vector<std::uint32_t> order_;      // point indices, sorted by cell key then index
  std::vector<std::uint32_t> cellStart_;  // per cell, its first entry in order_ (+ end)
  std::vector<std::uint64_t> cellKeys_;   // per cell, ascending
  std::vector<std::uint32_t> table_;      // open addressing: cell index + 1, 0 = empty
  std::uint64_t mask_ = 0;
  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero(), dims_ = Eigen::Vector3i::Zero();
  std::vector<std::uint64_t> occupied_;  // a bit per cell of the box lo_ + dims_, or empty
  Eigen::Vector3i boxLo_ = Eigen::Vector3i::Zero(), boxHi_ = Eigen::Vector3i::Constant(-1);
};

template <class Fn>
bool PointGrid::visitWithin(const Eigen::Vector3f& q, float radius, Fn&& fn) const {
  const Eigen::Vector3i lo = voxelOf(q - Eigen::Vector3f::Constant(radius), inverse_);
  const Eigen::Vector3i hi = voxelOf(q + Eigen::Vector3f::Constant(radius), inverse_);
  const float r2 = radius * radius;
  for (int x = lo.x(); x <= hi.x(); ++x) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int z = lo.z(); z <= hi.z(); ++z) {
        const std::int64_t c = findCell(x, y, z);
        if (c < 0) continue;
        for (const std::uint32_t* i = cellBegin(c); i != cellEnd(c); ++i) {
          const float d2 = (points_[*i] - q).squaredNorm();
          if (d2 <= r2 && fn(*i, d2)) return true;
        }
      }
    }
  }
  return false;
}

template <class Fn>
void PointGrid::forEachWithin(const Eigen::Vector3f& q, float radius, Fn&& fn) const {
  visitWithin(q, radius, [&](std::uint32_t i, float d2) {
    fn(i, d2);
    return false;
  });
}

}  // namespace traverse::spatial
