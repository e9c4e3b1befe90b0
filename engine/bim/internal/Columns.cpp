// Columns: free-standing or wall-side solids from floor to ceiling, found from the points.
// segment's planes miss most faces of a 0.4 m column (under its least area once split), so
// the points themselves are used: cells of a 5 cm grid (in the walls' main direction) that
// hold points both at mid height (0.9-1.3 m) and just under the ceiling (0.1-0.4 m below
// it), away from the walls: tables, cabinets and people stop below the upper band, walls are
// left out. Connected cells no larger than a column (<= 1.2 m each way, >= 0.1 m) are one,
// its rectangle the bounds of their points.
#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "bim/internal/PlanParts.hpp"

namespace traverse::bim::internal {

std::vector<Column> findColumns(const std::vector<Eigen::Vector3f>& points,
                                const std::vector<WallDraft>& walls, const Storey& storey) {
  std::vector<Column> out;
  if (walls.empty()) return out;
  const Eigen::Vector2d u = walls.front().u, v(-u.y(), u.x());
  const double cell = 0.05;
  auto nearWall = [&](const Eigen::Vector2d& p) {
    for (const auto& w : walls) {
      const double s = w.u.dot(p - w.p0), e = w.n().dot(p - w.p0);
      if (s > w.s0 - w.thickness && s < w.s1 + w.thickness && std::abs(e) < w.thickness / 2 + 0.15) {
        return true;
      }
    }
    return false;
  };
  struct Cell {
    bool mid = false, high = false;
  };
  std::map<std::pair<int, int>, Cell> cells;
  const double midLo = storey.floor + 0.9, midHi = storey.floor + 1.3;
  const double highLo = storey.ceiling - 0.4, highHi = storey.ceiling - 0.1;
  for (const auto& p : points) {
    const double z = p.z();
    const bool mid = z > midLo && z < midHi, high = z > highLo && z < highHi;
    if (!mid && !high) continue;
    const Eigen::Vector2d xy = p.head<2>().cast<double>();
    const std::pair<int, int> key{static_cast<int>(std::floor(u.dot(xy) / cell)),
                                  static_cast<int>(std::floor(v.dot(xy) / cell))};
    auto& c = cells[key];
    c.mid = c.mid || mid;
    c.high = c.high || high;
  }
  std::map<std::pair<int, int>, int> label;
  for (const auto& [key, c] : cells) {
    if (!c.mid || !c.high) continue;
    const Eigen::Vector2d centre = u * ((key.first + 0.5) * cell) + v * ((key.second + 0.5) * cell);
    if (!nearWall(centre)) label[key] = -1;
  }
  int next = 0;
  std::vector<std::pair<int, int>> stack;
  for (auto& [key, l] : label) {
    if (l >= 0) continue;
    const int id = next++;
    int i0 = key.first, i1 = key.first, j0 = key.second, j1 = key.second;
    std::size_t count = 0;
    l = id;
    stack.assign(1, key);
    while (!stack.empty()) {
      const auto k = stack.back();
      stack.pop_back();
      ++count;
      i0 = std::min(i0, k.first), i1 = std::max(i1, k.first);
      j0 = std::min(j0, k.second), j1 = std::max(j1, k.second);
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          auto it = label.find({k.first + di, k.second + dj});
          if (it != label.end() && it->second < 0) {
            it->second = id;
            stack.push_back(it->first);
          }
        }
      }
    }
    const double du = (i1 - i0 + 1) * cell, dv = (j1 - j0 + 1) * cell;
    if (count < 6 || du > 1.2 || dv > 1.2 || du < 0.15 || dv < 0.15) continue;
    // The rectangle: the bounds of the component's points in the mid band.
    std::vector<double> as, bs;
    for (const auto& p : points) {
      if (p.z() <= midLo || p.z() >= midHi) continue;
      const Eigen::Vector2d xy = p.head<2>().cast<double>();
      const double a = u.dot(xy), b = v.dot(xy);
      if (a < i0 * cell || a >= (i1 + 1) * cell || b < j0 * cell || b >= (j1 + 1) * cell) continue;
      as.push_back(a);
      bs.push_back(b);
    }
    if (as.size() < 50) continue;
    std::sort(as.begin(), as.end());
    std::sort(bs.begin(), bs.end());
    // Each side where its face's points are: the median of those within 5 cm of the
    // extreme (the noise spreads the extreme itself a few centimetres out).
    const auto side = [](const std::vector<double>& x, bool low) {
      const double e = x[static_cast<std::size_t>((low ? 0.02 : 0.98) * double(x.size() - 1))];
      std::vector<double> near;
      for (double a : x) {
        if (low ? (a >= e && a < e + 0.05) : (a <= e && a > e - 0.05)) near.push_back(a);
      }
      return near.empty() ? e : near[near.size() / 2];
    };
    double u0 = side(as, true), u1 = side(as, false), v0 = side(bs, true), v1 = side(bs, false);
    // A side within 20 cm of a parallel wall's face runs to it (the points next to the wall
    // were left out above).
    for (const auto& w : walls) {
      const bool alongU = std::abs(w.u.dot(u)) > 0.99;
      if (!alongU && std::abs(w.u.dot(v)) < 0.99) continue;
      const Eigen::Vector2d mid = u * ((u0 + u1) / 2) + v * ((v0 + v1) / 2);
      const double s = w.u.dot(mid - w.p0);
      if (s < w.s0 || s > w.s1) continue;
      for (double sign : {-1.0, 1.0}) {
        const Eigen::Vector2d facePoint = w.p0 + w.n() * (sign * w.thickness / 2);
        const double at = alongU ? v.dot(facePoint) : u.dot(facePoint);
        double& lo = alongU ? v0 : u0;
        double& hi = alongU ? v1 : u1;
        if (at > hi && at - hi < 0.2) hi = at;
        if (at < lo && lo - at < 0.2) lo = at;
      }
    }
    Column c;
    c.height = storey.height();
    c.polygon = {u * u0 + v * v0, u * u1 + v * v0, u * u1 + v * v1, u * u0 + v * v1};  // u x v = +1
    out.push_back(c);
  }
  return out;
}

}  // namespace traverse::bim::internal
