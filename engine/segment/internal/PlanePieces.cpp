#include "segment/internal/PlanePieces.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace traverse::segment::internal {
namespace {

std::uint64_t packCell(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(a + (1ll << 31)) << 32) |
         static_cast<std::uint64_t>(b + (1ll << 31));
}

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

}  // namespace

PlaneBasis::PlaneBasis(const Eigen::Vector3d& n, const Eigen::Vector3d& pointOnPlane)
    : normal(n.normalized()) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  if (std::abs(normal.z()) < 0.9) {
    u = z.cross(normal).normalized();
  } else {
    u = (Eigen::Vector3d::UnitX() - normal * normal.x()).normalized();
  }
  v = normal.cross(u);
  origin = pointOnPlane;
}

std::vector<Piece> splitPieces(const std::vector<Eigen::Vector3f>& points,
                               const std::vector<std::uint32_t>& indices,
                               const PlaneBasis& basis, double cell) {
  // Cells in order of first appearance, so the labelling follows the index order.
  std::unordered_map<std::uint64_t, std::uint32_t> cellOf;
  std::vector<Eigen::Vector2i> coords;
  std::vector<std::uint32_t> pointCell(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const Eigen::Vector2d q = basis.project(points[indices[k]].cast<double>());
    const std::int64_t a = static_cast<std::int64_t>(std::floor(q.x() / cell));
    const std::int64_t b = static_cast<std::int64_t>(std::floor(q.y() / cell));
    const auto [it, added] = cellOf.emplace(packCell(a, b), coords.size());
    if (added) coords.emplace_back(static_cast<int>(a), static_cast<int>(b));
    pointCell[k] = it->second;
  }
  std::vector<std::int32_t> component(coords.size(), -1);
  std::vector<std::size_t> cellsOf;
  std::vector<std::uint32_t> stack;
  for (std::uint32_t c = 0; c < coords.size(); ++c) {
    if (component[c] >= 0) continue;
    const auto label = static_cast<std::int32_t>(cellsOf.size());
    cellsOf.push_back(0);
    component[c] = label;
    stack.assign(1, c);
    while (!stack.empty()) {
      const std::uint32_t at = stack.back();
      stack.pop_back();
      ++cellsOf[label];
      for (int da = -1; da <= 1; ++da) {
        for (int db = -1; db <= 1; ++db) {
          const auto it = cellOf.find(packCell(coords[at].x() + da, coords[at].y() + db));
          if (it == cellOf.end() || component[it->second] >= 0) continue;
          component[it->second] = label;
          stack.push_back(it->second);
        }
      }
    }
  }
  std::vector<Piece> pieces(cellsOf.size());
  for (std::size_t p = 0; p < pieces.size(); ++p) pieces[p].cells = cellsOf[p];
  for (std::size_t k = 0; k < indices.size(); ++k) {
    pieces[component[pointCell[k]]].points.push_back(indices[k]);
  }
  std::stable_sort(pieces.begin(), pieces.end(),
                   [](const Piece& a, const Piece& b) { return a.cells > b.cells; });
  return pieces;
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (const auto& q : p) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], q) <= 0) --k;
    hull[k++] = q;
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace traverse::segment::internal
