#include "PlanTruth.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace traverse::test {
namespace {

Eigen::Vector2d move(const Eigen::Isometry3d& T, const Eigen::Vector2d& p, double z) {
  return (T * Eigen::Vector3d(p.x(), p.y(), z)).head<2>();
}

bool insidePolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

// Solid at p (height h above the floor): inside a wall's box outside its openings, or a column.
bool solid(const bim::FloorPlan& plan, const Eigen::Vector2d& p, double h) {
  for (const auto& w : plan.walls) {
    const Eigen::Vector2d u = w.direction(), n(-u.y(), u.x());
    const double s = u.dot(p - w.start), e = n.dot(p - w.start);
    const double half = w.thickness / 2;
    if (std::abs(e) > half || s < -half || s > w.length() + half || h > w.height) continue;
    bool hole = false;
    for (const auto& o : w.openings) {
      hole = hole || (s > o.offset && s < o.offset + o.width && h > o.sill && h < o.sill + o.height);
    }
    if (!hole) return true;
  }
  for (const auto& c : plan.columns) {
    if (insidePolygon(c.polygon, p)) return true;
  }
  return false;
}

// Distance from `at` along `dir` to the first solid point (1 mm steps refined to 0.05 mm).
double firstSolid(const bim::FloorPlan& plan, const Eigen::Vector2d& at, double h,
                  const Eigen::Vector2d& dir) {
  const double step = 0.002;
  for (double t = step; t < 80.0; t += step) {
    if (!solid(plan, at + dir * t, h)) continue;
    double lo = t - step, hi = t;
    for (int k = 0; k < 6; ++k) {
      const double mid = (lo + hi) / 2;
      (solid(plan, at + dir * mid, h) ? hi : lo) = mid;
    }
    return (lo + hi) / 2;
  }
  return -1.0;
}

std::string describe(std::size_t wall, const sim::Opening& o) {
  static const char* kinds[] = {"entrance", "door", "window"};
  std::ostringstream s;
  s << "wall " << wall << " " << kinds[static_cast<int>(o.kind)] << " " << o.width << " m at "
    << o.start << " m";
  return s.str();
}

// An entrance with a sill is a window without its pane (the construction site's).
bim::Opening::Kind expectedKind(const sim::Opening& o) {
  switch (o.kind) {
    case sim::Opening::Kind::Entrance:
      return o.sill > 0.15 ? bim::Opening::Kind::Window : bim::Opening::Kind::Passage;
    case sim::Opening::Kind::Door: return bim::Opening::Kind::Door;
    case sim::Opening::Kind::Window: return bim::Opening::Kind::Window;
  }
  return bim::Opening::Kind::Door;
}

}  // namespace

bim::FloorPlan planInFrame(const bim::FloorPlan& plan, const Eigen::Isometry3d& T) {
  bim::FloorPlan out = plan;
  const double z = plan.storeys.empty() ? 0.0 : plan.storeys.front().floor;
  for (auto& w : out.walls) {
    w.start = move(T, w.start, z);
    w.end = move(T, w.end, z);
  }
  for (auto& r : out.rooms) {
    for (auto& p : r.polygon) p = move(T, p, z);
  }
  for (auto& c : out.columns) {
    for (auto& p : c.polygon) p = move(T, p, z);
  }
  return out;
}

double clearHeight(const bim::FloorPlan& plan, const Eigen::Vector2d& at) {
  const double storey = plan.storeys.front().height();
  for (const auto& w : plan.walls) {
    const Eigen::Vector2d u = w.direction(), n(-u.y(), u.x());
    const double s = u.dot(at - w.start), e = n.dot(at - w.start);
    if (std::abs(e) > w.thickness / 2 + 0.05 || s < 0 || s > w.length()) continue;
    if (w.height < storey - 0.01) return storey - w.height;
  }
  return storey;
}

double planDimension(const bim::FloorPlan& plan, const Eigen::Vector2d& at, double height,
                     const Eigen::Vector2d& axis) {
  const double a = firstSolid(plan, at, height, axis.normalized());
  const double b = firstSolid(plan, at, height, -axis.normalized());
  return a < 0 || b < 0 ? -1.0 : a + b;
}

PlanScore scorePlan(const bim::FloorPlan& plan, const sim::Scene& scene) {
  PlanScore score;
  std::vector<std::vector<bool>> used(plan.walls.size());
  for (std::size_t i = 0; i < plan.walls.size(); ++i) used[i].assign(plan.walls[i].openings.size(), false);
  for (std::size_t k = 0; k < scene.walls.size(); ++k) {
    const auto& sw = scene.walls[k];
    const Eigen::Vector2d su = (sw.to - sw.from).normalized();
    for (const auto& so : sw.openings) {
      OpeningScore os;
      os.what = describe(k, so);
      const Eigen::Vector2d centre = sw.from + su * (so.start + so.width / 2);
      const double head = std::min(so.head, scene.ceilingHeight);
      if (so.kind == sim::Opening::Kind::Door && !scene.path.empty()) {
        Eigen::Vector2d near = scene.path.front();  // the walk's nearest point
        for (std::size_t seg = 0; seg + 1 < scene.path.size(); ++seg) {
          const Eigen::Vector2d a = scene.path[seg], d = scene.path[seg + 1] - a;
          const double t = d.squaredNorm() > 0 ? std::clamp(d.dot(centre - a) / d.squaredNorm(), 0.0, 1.0) : 0.0;
          if ((a + d * t - centre).squaredNorm() < (near - centre).squaredNorm()) near = a + d * t;
        }
        os.flush = Eigen::Vector2d(-su.y(), su.x()).dot(near - centre) < 0;
      }
      for (std::size_t i = 0; i < plan.walls.size() && !os.found; ++i) {
        const auto& w = plan.walls[i];
        const Eigen::Vector2d u = w.direction(), n(-u.y(), u.x());
        if (std::abs(u.dot(su)) < std::cos(5.0 * M_PI / 180.0)) continue;
        if (std::abs(n.dot(centre - w.start)) > w.thickness / 2 + 0.1) continue;
        for (std::size_t j = 0; j < w.openings.size(); ++j) {
          const auto& o = w.openings[j];
          const double c = u.dot(centre - w.start);
          if (std::abs(o.offset + o.width / 2 - c) > 0.3) continue;
          os.found = true;
          used[i][j] = true;
          os.dWidth = o.width - so.width;
          os.dHeight = o.height - (head - so.sill);
          os.dSill = o.sill - so.sill;
          os.kindMatches = o.kind == expectedKind(so);
          break;
        }
      }
      score.openings.push_back(os);
    }
  }
  // Each plan wall measured from both faces against the scene wall it lies along the most
  // (parallel, axis within half the scene wall's thickness + 10 cm).
  for (const auto& w : plan.walls) {
    if (w.thicknessAssumed) continue;
    const sim::Wall* best = nullptr;
    double bestOverlap = 0.3;
    for (const auto& sw : scene.walls) {
      const Eigen::Vector2d su = (sw.to - sw.from).normalized(), n(-su.y(), su.x());
      if (std::abs(w.direction().dot(su)) < std::cos(5.0 * M_PI / 180.0)) continue;
      if (std::abs(n.dot((w.start + w.end) / 2 - sw.from)) > sw.thickness / 2 + 0.1) continue;
      const double a = su.dot(w.start - sw.from), b = su.dot(w.end - sw.from);
      const double ov = std::min(std::max(a, b), (sw.to - sw.from).norm()) - std::max(std::min(a, b), 0.0);
      if (ov > bestOverlap) bestOverlap = ov, best = &sw;
    }
    if (best == nullptr) continue;
    score.worstThickness = std::max(score.worstThickness, std::abs(w.thickness - best->thickness));
    ++score.measuredWalls;
  }
  for (std::size_t i = 0; i < plan.walls.size(); ++i) {
    for (std::size_t j = 0; j < used[i].size(); ++j) {
      if (used[i][j]) continue;
      ++score.falseOpenings;
      const auto& o = plan.walls[i].openings[j];
      const Eigen::Vector2d at = plan.walls[i].start + plan.walls[i].direction() * o.offset;
      std::ostringstream s;
      s << bim::openingKindName(o.kind) << " " << o.width << " x " << o.height << " sill "
        << o.sill << " at (" << at.x() << ", " << at.y() << ")";
      score.falseWhat.push_back(s.str());
    }
  }
  return score;
}

const bim::Room* roomAt(const bim::FloorPlan& plan, const Eigen::Vector2d& p) {
  for (const auto& r : plan.rooms) {
    if (insidePolygon(r.polygon, p)) return &r;
  }
  return nullptr;
}

}  // namespace traverse::test
