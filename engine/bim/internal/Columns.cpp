// Columns: short faces reaching the ceiling, grouped by nearness, as bounding rectangles.
#include <algorithm>
#include <cmath>

#include "bim/internal/PlanParts.hpp"

namespace traverse::bim::internal {

std::vector<Column> findColumns(const FaceSet& faces, const Storey& storey) {
  const auto& f = faces.pillars;
  const std::size_t n = f.size();
  auto centre = [&](std::size_t i) { return f[i].n * f[i].c + f[i].u() * ((f[i].t0 + f[i].t1) / 2); };
  std::vector<int> group(n, -1);
  int groups = 0;
  for (std::size_t i = 0; i < n; ++i) {  // faces within 1 m of each other: one column
    if (group[i] < 0) group[i] = groups++;
    for (std::size_t j = i + 1; j < n; ++j) {
      if ((centre(i) - centre(j)).norm() > 1.0) continue;
      if (group[j] < 0) {
        group[j] = group[i];
      } else if (group[j] != group[i]) {
        const int from = group[j];
        for (auto& g : group) {
          if (g == from) g = group[i];
        }
      }
    }
  }
  std::vector<Column> out;
  for (int g = 0; g < groups; ++g) {
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < n; ++i) {
      if (group[i] == g) members.push_back(i);
    }
    bool square = false;  // two faces at right angles: a column, not a wall's stub
    for (auto a : members) {
      for (auto b : members) square = square || std::abs(f[a].n.dot(f[b].n)) < 0.2;
    }
    if (!square) continue;
    const Eigen::Vector2d u = f[members.front()].u(), v = f[members.front()].n;
    double u0 = 1e30, u1 = -1e30, v0 = 1e30, v1 = -1e30;
    for (auto i : members) {
      for (double t : {f[i].t0, f[i].t1}) {
        const Eigen::Vector2d p = f[i].n * f[i].c + f[i].u() * t;
        u0 = std::min(u0, u.dot(p)), u1 = std::max(u1, u.dot(p));
        v0 = std::min(v0, v.dot(p)), v1 = std::max(v1, v.dot(p));
      }
    }
    if (u1 - u0 > 1.5 || v1 - v0 > 1.5 || u1 - u0 < 0.05 || v1 - v0 < 0.05) continue;
    Column c;
    c.height = storey.height();
    const bool ccw = u.x() * v.y() - u.y() * v.x() > 0;
    std::vector<Eigen::Vector2d> r = {u * u0 + v * v0, u * u1 + v * v0, u * u1 + v * v1,
                                      u * u0 + v * v1};
    if (!ccw) std::reverse(r.begin(), r.end());
    c.polygon = r;
    out.push_back(c);
  }
  return out;
}

}  // namespace traverse::bim::internal
