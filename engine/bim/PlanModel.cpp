#include "bim/PlanModel.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "bim/internal/PlanParts.hpp"

namespace traverse::bim {
namespace {

using mesh::TriangleMesh;

// Adds the quad p0 p1 p2 p3 (a planar convex loop) as two triangles facing `outward`.
void addQuad(TriangleMesh& m, int p0, int p1, int p2, int p3, const Eigen::Vector3d& outward) {
  const auto& v = m.vertices;
  const Eigen::Vector3d n = (v[p1] - v[p0]).cross(v[p2] - v[p0]);
  if (n.dot(outward) < 0) std::swap(p1, p3);
  m.triangles.emplace_back(p0, p1, p2);
  m.triangles.emplace_back(p0, p2, p3);
}

// Sorted values with those closer than 1e-9 m merged.
std::vector<double> breakpoints(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double x : v) {
    if (out.empty() || x - out.back() > 1e-9) out.push_back(x);
  }
  return out;
}

struct Hole {
  double x0, x1, z0, z1;  // [m] along the wall, above the floor
};

// The openings clipped to the wall's face (0..length x 0..height); empty ones dropped.
std::vector<Hole> holesOf(const Wall& w) {
  std::vector<Hole> holes;
  const double len = w.length(), h = w.height;
  for (const auto& o : w.openings) {
    const Hole c{std::clamp(o.offset, 0.0, len), std::clamp(o.offset + o.width, 0.0, len),
                 std::clamp(o.sill, 0.0, h), std::clamp(o.sill + o.height, 0.0, h)};
    if (c.x1 - c.x0 > 1e-9 && c.z1 - c.z0 > 1e-9) holes.push_back(c);
  }
  return holes;
}

// The polygon without repeated or collinear corners, counter-clockwise.
std::vector<Eigen::Vector2d> cleanPolygon(std::vector<Eigen::Vector2d> p) {
  if (internal::polygonArea(p) < 0) std::reverse(p.begin(), p.end());
  for (bool changed = true; changed && p.size() > 3;) {
    changed = false;
    for (std::size_t i = 0; i < p.size() && p.size() > 3; ++i) {
      const auto& a = p[(i + p.size() - 1) % p.size()];
      const auto& b = p[i];
      const auto& c = p[(i + 1) % p.size()];
      const Eigen::Vector2d ab = b - a, bc = c - b;
      const double cross = ab.x() * bc.y() - ab.y() * bc.x();
      if (ab.norm() < 1e-9 || std::abs(cross) <= 1e-12 * std::max(1.0, ab.norm() * bc.norm())) {
        p.erase(p.begin() + static_cast<long>(i));
        changed = true;
      }
    }
  }
  return p;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, v = c - a;
  return u.x() * v.y() - u.y() * v.x();
}

// Ear clipping of a counter-clockwise simple polygon: index triples, counter-clockwise.
std::vector<Eigen::Vector3i> earClip(const std::vector<Eigen::Vector2d>& p) {
  std::vector<int> left(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) left[i] = static_cast<int>(i);
  std::vector<Eigen::Vector3i> out;
  while (left.size() > 3) {
    const std::size_t n = left.size();
    std::size_t ear = n, best = 0;
    double bestCross = -1e300;
    for (std::size_t i = 0; i < n && ear == n; ++i) {
      const int a = left[(i + n - 1) % n], b = left[i], c = left[(i + 1) % n];
      const double cr = cross2(p[a], p[b], p[c]);
      if (cr > bestCross) bestCross = cr, best = i;
      if (cr <= 0) continue;
      bool empty = true;
      for (int q : left) {
        if (q == a || q == b || q == c) continue;
        if (cross2(p[a], p[b], p[q]) >= 0 && cross2(p[b], p[c], p[q]) >= 0 &&
            cross2(p[c], p[a], p[q]) >= 0) {
          empty = false;
          break;
        }
      }
      if (empty) ear = i;
    }
    if (ear == n) ear = best;  // no clean ear (rounding): the most convex corner
    out.emplace_back(left[(ear + n - 1) % n], left[ear], left[(ear + 1) % n]);
    left.erase(left.begin() + static_cast<long>(ear));
  }
  if (left.size() == 3) out.emplace_back(left[0], left[1], left[2]);
  return out;
}

// The polygon extruded from z0 up to z1: caps by ear clipping, one quad per side.
TriangleMesh prism(const std::vector<Eigen::Vector2d>& polygon, double z0, double z1,
                   const std::string& name) {
  TriangleMesh m;
  m.name = name;
  const auto p = cleanPolygon(polygon);
  if (p.size() < 3 || !(z1 > z0)) return m;
  const int n = static_cast<int>(p.size());
  for (const auto& q : p) m.vertices.emplace_back(q.x(), q.y(), z0);
  for (const auto& q : p) m.vertices.emplace_back(q.x(), q.y(), z1);
  for (const auto& t : earClip(p)) {
    m.triangles.emplace_back(t[2], t[1], t[0]);              // floor side, facing down
    m.triangles.emplace_back(t[0] + n, t[1] + n, t[2] + n);  // top, facing up
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.emplace_back(i, j, j + n);
    m.triangles.emplace_back(i, j + n, i + n);
  }
  return m;
}

std::vector<Eigen::Vector2d> wallsRectangle(const FloorPlan& plan) {
  Eigen::AlignedBox2d box;
  for (const auto& w : plan.walls) {
    box.extend(w.start);
    box.extend(w.end);
  }
  return {box.corner(Eigen::AlignedBox2d::BottomLeft), box.corner(Eigen::AlignedBox2d::BottomRight),
          box.corner(Eigen::AlignedBox2d::TopRight), box.corner(Eigen::AlignedBox2d::TopLeft)};
}

Status validatePlan(const FloorPlan& plan) {
  if (plan.storeys.empty()) return Error::invalid("the plan has no storey to model");
  if (plan.walls.empty()) return Error::invalid("the plan has no wall to model");
  return {};
}

}  // namespace

TriangleMesh wallSolid(const Wall& wall, double floorZ, double thickness, double bottom) {
  TriangleMesh m;
  const double len = wall.length(), h = wall.height;
  if (!(len > 0) || !(h > 0) || !(thickness > 0)) return m;
  const auto holes = holesOf(wall);
  std::vector<double> xs = {0.0, len}, zs = {-bottom, h};
  for (const auto& c : holes) {
    xs.insert(xs.end(), {c.x0, c.x1});
    zs.insert(zs.end(), {c.z0, c.z1});
  }
  xs = breakpoints(xs), zs = breakpoints(zs);
  const int nx = static_cast<int>(xs.size()) - 1, nz = static_cast<int>(zs.size()) - 1;
  // A cell of the face grid is wall unless an opening covers it; outside the grid is air.
  const auto solid = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= nx || j >= nz) return false;
    const double x = (xs[i] + xs[i + 1]) / 2, z = (zs[j] + zs[j + 1]) / 2;
    return std::none_of(holes.begin(), holes.end(), [&](const Hole& c) {
      return x > c.x0 && x < c.x1 && z > c.z0 && z < c.z1;
    });
  };
  // Grid corners on the -normal (side 0) and +normal (side 1) faces, made when first used.
  const Eigen::Vector2d u = wall.direction(), n(-u.y(), u.x());
  std::vector<int> index(static_cast<std::size_t>(2 * (nx + 1) * (nz + 1)), -1);
  const auto corner = [&](int i, int j, int side) {
    int& k = index[static_cast<std::size_t>((side * (nx + 1) + i) * (nz + 1) + j)];
    if (k < 0) {
      k = static_cast<int>(m.vertices.size());
      const Eigen::Vector2d p =
          wall.start + u * xs[i] + n * (side ? thickness / 2 : -thickness / 2);
      m.vertices.emplace_back(p.x(), p.y(), floorZ + zs[j]);
    }
    return k;
  };
  const Eigen::Vector3d along(u.x(), u.y(), 0), across(n.x(), n.y(), 0),
      up = Eigen::Vector3d::UnitZ();
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < nz; ++j) {
      if (!solid(i, j)) continue;
      for (int side = 0; side < 2; ++side) {
        addQuad(m, corner(i, j, side), corner(i + 1, j, side), corner(i + 1, j + 1, side),
                corner(i, j + 1, side), side ? across : Eigen::Vector3d(-across));
      }
      // A side of the cell facing air (an opening or the outside) is a face across the wall:
      // ends, top, bottom, jambs, sills and heads.
      const struct {
        int di, dj, a0, b0, a1, b1;
        Eigen::Vector3d out;
      } sides[] = {{-1, 0, 0, 0, 0, 1, -along},
                   {1, 0, 1, 0, 1, 1, along},
                   {0, -1, 0, 0, 1, 0, -up},
                   {0, 1, 0, 1, 1, 1, up}};
      for (const auto& s : sides) {
        if (solid(i + s.di, j + s.dj)) continue;
        addQuad(m, corner(i + s.a0, j + s.b0, 0), corner(i + s.a1, j + s.b1, 0),
                corner(i + s.a1, j + s.b1, 1), corner(i + s.a0, j + s.b0, 1), s.out);
      }
    }
  }
  return m;
}

Result<std::vector<TriangleMesh>> planMeshes(const FloorPlan& plan, const ModelSettings& s) {
  TRAVERSE_TRY(validatePlan(plan));
  if (!(s.slabThickness > 0)) return Error::invalid("the slab thickness must be above 0");
  const Storey& st = plan.storeys.front();
  std::vector<TriangleMesh> out;
  for (std::size_t k = 0; k < plan.walls.size(); ++k) {
    out.push_back(wallSolid(plan.walls[k], st.floor, plan.walls[k].thickness));
    out.back().name = "Wall " + std::to_string(k + 1);
  }
  for (const auto& r : plan.rooms) {
    out.push_back(prism(r.polygon, st.floor - s.slabThickness, st.floor, "Floor of " + r.name));
    out.push_back(prism(r.polygon, st.floor + r.height, st.floor + r.height + s.slabThickness,
                        "Ceiling of " + r.name));
  }
  for (std::size_t k = 0; k < plan.columns.size(); ++k) {
    const auto& c = plan.columns[k];
    out.push_back(
        prism(c.polygon, st.floor, st.floor + c.height, "Column " + std::to_string(k + 1)));
  }
  return out;
}

Status PrintSettings::validate() const {
  if (!(scale > 0)) return Error::invalid("the print scale must be above 0");
  if (!(minWall > 0)) return Error::invalid("the printer's minimum wall must be above 0 mm");
  if (!(slabThickness > 0)) return Error::invalid("the slab thickness must be above 0");
  if (!(wrap.alpha > 0) || !(wrap.offset > 0)) {
    return Error::invalid("the wrap's alpha and offset must be above 0 mm");
  }
  return {};
}

Result<PrintResult> printMesh(const FloorPlan& plan, const PrintSettings& s) {
  TRAVERSE_TRY(s.validate());
  TRAVERSE_TRY(validatePlan(plan));
  const double mm = 1000.0 / s.scale;  // print millimetres per plan metre
  const double minWall = s.minWall / mm, slab = std::max(s.slabThickness, minWall);
  const double floorZ = plan.storeys.front().floor;
  PrintResult r;
  TriangleMesh parts;
  for (const auto& w : plan.walls) {
    r.thickened += w.thickness < minWall;
    parts.append(wallSolid(w, floorZ, std::max(w.thickness, minWall), slab));
  }
  for (const auto& room : plan.rooms) parts.append(prism(room.polygon, floorZ - slab, floorZ, ""));
  if (plan.rooms.empty()) parts.append(prism(wallsRectangle(plan), floorZ - slab, floorZ, ""));
  for (const auto& c : plan.columns)
    parts.append(prism(c.polygon, floorZ - slab, floorZ + c.height, ""));
  const Eigen::Vector3d lo = mesh::bounds(parts).min();
  for (auto& v : parts.vertices) v = (v - lo) * mm;
  r.modelSize = mesh::bounds(parts).sizes();
  parts.name = "Print";
  auto wrap = mesh::alphaWrap(parts, s.wrap);
  if (!wrap) return wrap.error();
  r.mesh = std::move(*wrap);
  const Eigen::Vector3d wlo = mesh::bounds(r.mesh).min();
  for (auto& v : r.mesh.vertices) v -= wlo;
  r.size = mesh::bounds(r.mesh).sizes();
  r.check = mesh::checkSolid(r.mesh);
  return r;
}

}  // namespace traverse::bim
