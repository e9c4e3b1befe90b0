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

struct Edge {
  Eigen::Vector2i a, b;
};

}  // namespace

std::uint64_t planeCellKey(const Eigen::Vector2d& q, double cell) {
  return packCell(static_cast<std::int64_t>(std::floor(q.x() / cell)),
                  static_cast<std::int64_t>(std::floor(q.y() / cell)));
}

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
                               const std::vector<std::uint32_t>& indices, const PlaneBasis& basis,
                               double cell) {
  // Cells in order of first appearance, so the labelling follows the index order.
  std::unordered_map<std::uint64_t, std::uint32_t> cellOf;
  std::vector<Eigen::Vector2i> coords;
  std::vector<std::uint32_t> pointCell(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const Eigen::Vector2d q = basis.project(points[indices[k]].cast<double>());
    const auto a = static_cast<std::int64_t>(std::floor(q.x() / cell));
    const auto b = static_cast<std::int64_t>(std::floor(q.y() / cell));
    const auto [it, added] = cellOf.emplace(planeCellKey(q, cell), coords.size());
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
  std::vector<std::vector<Eigen::Vector2i>> cellsIn(cellsOf.size());
  for (std::uint32_t c = 0; c < coords.size(); ++c) cellsIn[component[c]].push_back(coords[c]);
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    pieces[p].cells = cellsOf[p];
    pieces[p].outline = cellOutline(cellsIn[p], cell);
  }
  for (std::size_t k = 0; k < indices.size(); ++k) {
    pieces[component[pointCell[k]]].points.push_back(indices[k]);
  }
  std::stable_sort(pieces.begin(), pieces.end(),
                   [](const Piece& a, const Piece& b) { return a.cells > b.cells; });
  return pieces;
}

std::vector<Eigen::Vector2d> cellOutline(const std::vector<Eigen::Vector2i>& cells, double cell) {
  std::unordered_map<std::uint64_t, char> occupied;
  for (const auto& c : cells) occupied[packCell(c.x(), c.y())] = 1;
  const auto empty = [&](int a, int b) { return occupied.count(packCell(a, b)) == 0; };
  // Directed boundary edges, interior on the left, keyed by their start vertex.
  std::vector<Edge> edges;
  for (const auto& c : cells) {
    const int a = c.x(), b = c.y();
    if (empty(a, b - 1)) edges.push_back({{a, b}, {a + 1, b}});
    if (empty(a + 1, b)) edges.push_back({{a + 1, b}, {a + 1, b + 1}});
    if (empty(a, b + 1)) edges.push_back({{a + 1, b + 1}, {a, b + 1}});
    if (empty(a - 1, b)) edges.push_back({{a, b + 1}, {a, b}});
  }
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> out;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    out[packCell(edges[e].a.x(), edges[e].a.y())].push_back(e);
  }
  std::vector<char> used(edges.size(), 0);
  std::vector<Eigen::Vector2i> best;
  double bestArea = 0;
  for (std::size_t first = 0; first < edges.size(); ++first) {
    if (used[first]) continue;
    std::vector<Eigen::Vector2i> loop;
    std::size_t e = first;
    while (!used[e]) {
      used[e] = 1;
      loop.push_back(edges[e].a);
      const Eigen::Vector2i dir = edges[e].b - edges[e].a;
      // Where two cells touch at a corner, turn left first: each cell keeps its own corner.
      std::size_t next = e;
      int bestTurn = -2;
      for (const std::size_t f : out[packCell(edges[e].b.x(), edges[e].b.y())]) {
        if (used[f]) continue;
        const Eigen::Vector2i d = edges[f].b - edges[f].a;
        const int turn = dir.x() * d.y() - dir.y() * d.x();  // +1 left, 0 straight, -1 right
        if (turn > bestTurn) {
          bestTurn = turn;
          next = f;
        }
      }
      e = next;
    }
    double area = 0;
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const auto& p = loop[k];
      const auto& q = loop[(k + 1) % loop.size()];
      area += double(p.x()) * q.y() - double(q.x()) * p.y();
    }
    if (area > bestArea) {
      bestArea = area;
      best = std::move(loop);
    }
  }
  std::vector<Eigen::Vector2d> corners;
  for (std::size_t k = 0; k < best.size(); ++k) {
    const auto& prev = best[(k + best.size() - 1) % best.size()];
    const auto& next = best[(k + 1) % best.size()];
    const Eigen::Vector2i d0 = best[k] - prev, d1 = next - best[k];
    if (d0.x() * d1.y() - d0.y() * d1.x() != 0) corners.emplace_back(best[k].cast<double>() * cell);
  }
  return corners;
}

}  // namespace traverse::segment::internal
