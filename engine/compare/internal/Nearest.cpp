#include "compare/internal/Nearest.hpp"

#include <algorithm>
#include <cmath>

namespace traverse::compare::internal {

std::pair<float, std::int64_t> nearestPoint(const spatial::PointGrid& grid,
                                            const Eigen::Vector3f& q, float maxDistance,
                                            std::vector<std::pair<float, std::uint32_t>>& scratch,
                                            const spatial::PointGrid* coarse) {
  const float cell = grid.cell();
  const Eigen::Vector3i c0 = grid.cellOf(q);
  float best2 = maxDistance * maxDistance;
  std::int64_t best = -1;
  const auto scan = [&](std::int64_t c) {
    for (const std::uint32_t* i = grid.cellBegin(c); i != grid.cellEnd(c); ++i) {
      const float d2 = (grid.point(*i) - q).squaredNorm();
      if (d2 < best2 || (d2 == best2 && (best < 0 || *i < best))) {
        best2 = d2;
        best = *i;
      }
    }
  };
  // Distance from q to the box of cell (x, y, z), per axis.
  const auto gap = [&](int v, float p) {
    const float lo = static_cast<float>(v) * cell, hi = lo + cell;
    return p < lo ? lo - p : (p > hi ? p - hi : 0.0f);
  };
  const std::int64_t own = grid.findCell(c0.x(), c0.y(), c0.z());
  if (own >= 0) scan(own);
  constexpr int kShells = 6;  // pruned: far shells cost box tests, rarely a lookup
  for (int s = 1; s <= kShells; ++s) {
    for (int x = c0.x() - s; x <= c0.x() + s; ++x) {
      const float gx = gap(x, q.x());
      const float gx2 = gx * gx;
      if (gx2 > best2) continue;
      for (int y = c0.y() - s; y <= c0.y() + s; ++y) {
        const float gy = gap(y, q.y());
        const float gxy2 = gx2 + gy * gy;
        if (gxy2 > best2) continue;
        const bool side = x == c0.x() - s || x == c0.x() + s || y == c0.y() - s ||
                          y == c0.y() + s;
        for (int z = c0.z() - s; z <= c0.z() + s; ++z) {
          if (!side && z != c0.z() - s && z != c0.z() + s) continue;  // inner: done before
          const float gz = gap(z, q.z());
          if (gxy2 + gz * gz > best2) continue;
          const std::int64_t c = grid.findCell(x, y, z);
          if (c >= 0) scan(c);
        }
      }
    }
    // Every cell beyond shell s lies at least s cells' worth of the query's own cell away.
    const Eigen::Array3f inCell = q.array() - c0.cast<float>().array() * cell;
    const float toFace = std::max(0.0f, std::min(inCell.minCoeff(), (cell - inCell).minCoeff()));
    const float reach = static_cast<float>(s) * cell + toFace;
    if (best >= 0 && best2 <= reach * reach) return {best2, best};
    if (reach >= maxDistance) return {best2, best};
  }
  if (coarse) return nearestPoint(*coarse, q, maxDistance, scratch);
  grid.kNearest(q, 1, maxDistance, scratch);
  if (scratch.empty()) return {0.0f, -1};
  return {scratch.front().first, scratch.front().second};
}

}  // namespace traverse::compare::internal
