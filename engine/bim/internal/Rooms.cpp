// Rooms: the free regions the walls enclose, outlined and snapped onto the walls' faces.
#include <algorithm>
#include <cmath>
#include <map>

#include "bim/internal/PlanParts.hpp"

namespace traverse::bim::internal {

double polygonArea(const std::vector<Eigen::Vector2d>& poly) {
  double a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a / 2;
}

double polygonPerimeter(const std::vector<Eigen::Vector2d>& poly) {
  double l = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) l += (poly[(i + 1) % poly.size()] - poly[i]).norm();
  return l;
}

namespace {

struct Raster {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();
  double cell = 0.02;
  int nx = 0, ny = 0;
  std::vector<int> label;  // -2 wall, -1 free (unlabelled), >= 0 region
  std::size_t at(int x, int y) const { return static_cast<std::size_t>(y) * nx + x; }
  Eigen::Vector2d corner(int x, int y) const { return lo + Eigen::Vector2d(x, y) * cell; }
};

// Marks the cells whose centres lie within `half` of the segment a-b (a capsule cut square:
// the segment's rectangle, its ends extended by `half`).
void drawBar(Raster& r, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double half) {
  const double len = (b - a).norm();
  if (len < 1e-9) return;
  const Eigen::Vector2d u = (b - a) / len, n(-u.y(), u.x());
  Eigen::Vector2d lo = a.cwiseMin(b) - Eigen::Vector2d::Constant(2 * half);
  Eigen::Vector2d hi = a.cwiseMax(b) + Eigen::Vector2d::Constant(2 * half);
  const int x0 = std::max(0, static_cast<int>((lo.x() - r.lo.x()) / r.cell));
  const int x1 = std::min(r.nx - 1, static_cast<int>((hi.x() - r.lo.x()) / r.cell));
  const int y0 = std::max(0, static_cast<int>((lo.y() - r.lo.y()) / r.cell));
  const int y1 = std::min(r.ny - 1, static_cast<int>((hi.y() - r.lo.y()) / r.cell));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d p = r.corner(x, y) + Eigen::Vector2d::Constant(r.cell / 2);
      const double s = u.dot(p - a), e = n.dot(p - a);
      if (s >= -half && s <= len + half && std::abs(e) <= half) r.label[r.at(x, y)] = -2;
    }
  }
}

// The walls (ends extended by half the thickness so corners close) and a bar
// between the near ends of parallel walls that step (a corridor narrowing at a thicker wall).
Raster drawWalls(const std::vector<WallDraft>& walls, const std::vector<Column>& columns,
                 double cell) {
  Raster r;
  r.cell = cell;
  Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
  for (const auto& w : walls) {
    for (double s : {w.s0, w.s1}) {
      lo = lo.cwiseMin(w.at(s));
      hi = hi.cwiseMax(w.at(s));
    }
  }
  lo -= Eigen::Vector2d::Constant(1.0);
  hi += Eigen::Vector2d::Constant(1.0);
  r.lo = lo;
  r.nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / cell));
  r.ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / cell));
  r.label.assign(static_cast<std::size_t>(r.nx) * r.ny, -1);
  for (const auto& w : walls) drawBar(r, w.at(w.s0), w.at(w.s1), w.thickness / 2);
  (void)columns;  // rooms are measured between wall faces: a column does not cut them
  for (std::size_t i = 0; i < walls.size(); ++i) {
    for (std::size_t j = i + 1; j < walls.size(); ++j) {
      const auto& a = walls[i];
      const auto& b = walls[j];
      if (std::abs(a.u.dot(b.u)) < std::cos(3.0 * M_PI / 180.0)) continue;
      for (double sa : {a.s0, a.s1}) {
        for (double sb : {b.s0, b.s1}) {
          const Eigen::Vector2d d = b.at(sb) - a.at(sa);
          if (std::abs(a.u.dot(d)) < 0.3 && std::abs(a.n().dot(d)) < 1.0) {
            drawBar(r, a.at(sa), b.at(sb), std::max(a.thickness, b.thickness) / 2);
          }
        }
      }
    }
  }
  return r;
}

// Labels the free regions; returns each region's cell count and whether it touches the border.
std::vector<std::pair<std::size_t, bool>> labelRegions(Raster& r) {
  std::vector<std::pair<std::size_t, bool>> out;
  std::vector<std::pair<int, int>> stack;
  for (int y = 0; y < r.ny; ++y) {
    for (int x = 0; x < r.nx; ++x) {
      if (r.label[r.at(x, y)] != -1) continue;
      const int id = static_cast<int>(out.size());
      out.push_back({0, false});
      r.label[r.at(x, y)] = id;
      stack.assign(1, {x, y});
      while (!stack.empty()) {
        auto [a, b] = stack.back();
        stack.pop_back();
        ++out[id].first;
        if (a == 0 || b == 0 || a == r.nx - 1 || b == r.ny - 1) out[id].second = true;
        const int nb[4][2] = {{a + 1, b}, {a - 1, b}, {a, b + 1}, {a, b - 1}};
        for (const auto& q : nb) {
          if (q[0] < 0 || q[1] < 0 || q[0] >= r.nx || q[1] >= r.ny) continue;
          if (r.label[r.at(q[0], q[1])] == -1) {
            r.label[r.at(q[0], q[1])] = id;
            stack.push_back({q[0], q[1]});
          }
        }
      }
    }
  }
  return out;
}

// The outer boundary of region `id` as cell-corner vertices, counter-clockwise, with the
// vertices where the direction does not change left out.
std::vector<Eigen::Vector2d> outline(const Raster& r, int id) {
  // Directed boundary edges, the region on their left: from corner -> to corner.
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> next;
  auto in = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < r.nx && y < r.ny && r.label[r.at(x, y)] == id;
  };
  for (int y = 0; y < r.ny; ++y) {
    for (int x = 0; x < r.nx; ++x) {
      if (!in(x, y)) continue;
      if (!in(x, y - 1)) next[{x, y}].push_back({x + 1, y});
      if (!in(x + 1, y)) next[{x + 1, y}].push_back({x + 1, y + 1});
      if (!in(x, y + 1)) next[{x + 1, y + 1}].push_back({x, y + 1});
      if (!in(x - 1, y)) next[{x, y + 1}].push_back({x, y});
    }
  }
  std::vector<Eigen::Vector2d> best;
  double bestArea = 0;
  while (!next.empty()) {
    std::vector<std::pair<int, int>> loop;
    auto start = next.begin()->first;
    auto cur = start;
    do {
      loop.push_back(cur);
      auto it = next.find(cur);
      if (it == next.end() || it->second.empty()) break;
      const auto to = it->second.back();
      it->second.pop_back();
      if (it->second.empty()) next.erase(it);
      cur = to;
    } while (cur != start);
    std::vector<Eigen::Vector2d> poly;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const auto& p = loop[(i + loop.size() - 1) % loop.size()];
      const auto& q = loop[i];
      const auto& s = loop[(i + 1) % loop.size()];
      const bool straight = (q.first - p.first) * (s.second - q.second) ==
                            (q.second - p.second) * (s.first - q.first);
      if (!straight) poly.push_back(r.corner(q.first, q.second));
    }
    const double a = polygonArea(poly);
    if (a > bestArea) bestArea = a, best = poly;
  }
  return best;
}

// Douglas-Peucker on a closed polygon (split at its two farthest-apart vertices).
void simplifyRange(const std::vector<Eigen::Vector2d>& p, std::size_t i, std::size_t j, double tol,
                   std::vector<bool>& keep) {
  if (j <= i + 1) return;
  const Eigen::Vector2d d = (p[j % p.size()] - p[i]).normalized();
  double worst = -1;
  std::size_t k = i;
  for (std::size_t m = i + 1; m < j; ++m) {
    const Eigen::Vector2d v = p[m] - p[i];
    const double e = std::abs(v.x() * d.y() - v.y() * d.x());
    if (e > worst) worst = e, k = m;
  }
  if (worst <= tol) return;
  keep[k] = true;
  simplifyRange(p, i, k, tol, keep);
  simplifyRange(p, k, j, tol, keep);
}

std::vector<Eigen::Vector2d> simplify(const std::vector<Eigen::Vector2d>& p, double tol) {
  if (p.size() < 4) return p;
  std::size_t far = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if ((p[i] - p[0]).squaredNorm() > (p[far] - p[0]).squaredNorm()) far = i;
  }
  std::vector<bool> keep(p.size(), false);
  keep[0] = keep[far] = true;
  simplifyRange(p, 0, far, tol, keep);
  simplifyRange(p, far, p.size(), tol, keep);
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (keep[i]) out.push_back(p[i]);
  }
  return out;
}

struct Line {
  Eigen::Vector2d p, d;  // a point, unit direction
};

// Each edge onto the nearest parallel wall face within `reach`; the vertices re-intersected.
std::vector<Eigen::Vector2d> snapToFaces(const std::vector<Eigen::Vector2d>& poly,
                                         const std::vector<WallDraft>& walls, double reach) {
  std::vector<Line> lines;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    Line l{(a + b) / 2, (b - a).normalized()};
    double best = reach;
    for (const auto& w : walls) {
      if (std::abs(w.u.dot(l.d)) < std::cos(5.0 * M_PI / 180.0)) continue;
      const double s = w.u.dot(l.p - w.p0);
      if (s < w.s0 - w.thickness || s > w.s1 + w.thickness) continue;
      for (double side : {-1.0, 1.0}) {
        const double e = w.n().dot(l.p - w.p0) - side * w.thickness / 2;
        if (std::abs(e) < best) {
          best = std::abs(e);
          l = Line{l.p - w.n() * e, w.u.dot(l.d) > 0 ? w.u : Eigen::Vector2d(-w.u)};
        }
      }
    }
    lines.push_back(l);
  }
  // Consecutive parallel lines are one edge.
  std::vector<Line> merged;
  for (const auto& l : lines) {
    if (!merged.empty() && std::abs(merged.back().d.x() * l.d.y() - merged.back().d.y() * l.d.x()) <
                               std::sin(5.0 * M_PI / 180.0)) {
      continue;
    }
    merged.push_back(l);
  }
  while (merged.size() > 1) {
    const auto& f = merged.front();
    const auto& b = merged.back();
    if (std::abs(f.d.x() * b.d.y() - f.d.y() * b.d.x()) >= std::sin(5.0 * M_PI / 180.0)) break;
    merged.pop_back();
  }
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < merged.size(); ++i) {
    const Line& a = merged[(i + merged.size() - 1) % merged.size()];
    const Line& b = merged[i];
    // a.p + t a.d = b.p + r b.d
    const double den = a.d.x() * b.d.y() - a.d.y() * b.d.x();
    const Eigen::Vector2d w = b.p - a.p;
    const double t = (w.x() * b.d.y() - w.y() * b.d.x()) / den;
    out.push_back(a.p + a.d * t);
  }
  return out;
}

}  // namespace

std::vector<Room> findRooms(const std::vector<WallDraft>& walls,
                            const std::vector<Column>& columns, const Storey& storey,
                            const FloorPlanSettings& s) {
  std::vector<Room> rooms;
  if (walls.empty()) return rooms;
  Raster r = drawWalls(walls, columns, s.roomCell);
  const auto regions = labelRegions(r);
  for (std::size_t id = 0; id < regions.size(); ++id) {
    const double area = double(regions[id].first) * s.roomCell * s.roomCell;
    if (regions[id].second || area < s.minRoomArea) continue;
    auto poly = simplify(outline(r, static_cast<int>(id)), 1.5 * s.roomCell);
    if (poly.size() < 3) continue;
    poly = snapToFaces(poly, walls, 3 * s.roomCell);
    if (poly.size() < 3) continue;
    Room room;
    room.polygon = std::move(poly);
    room.area = polygonArea(room.polygon);
    if (room.area < 0) {
      std::reverse(room.polygon.begin(), room.polygon.end());
      room.area = -room.area;
    }
    room.perimeter = polygonPerimeter(room.polygon);
    room.height = storey.height();
    rooms.push_back(std::move(room));
  }
  std::sort(rooms.begin(), rooms.end(), [](const Room& a, const Room& b) { return a.area > b.area; });
  for (std::size_t i = 0; i < rooms.size(); ++i) rooms[i].name = "Room " + std::to_string(i + 1);
  return rooms;
}

}  // namespace traverse::bim::internal
