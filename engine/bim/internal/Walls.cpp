// Wall faces from the vertical planes, walls from pairs of faces, corners joined.
#include <algorithm>
#include <cmath>
#include <map>

#include "bim/internal/PlanParts.hpp"
#include "core/Parallel.hpp"

namespace traverse::bim::internal {
namespace {

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * double(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Counts of the storey's points on a 0.1 m grid of the floor plane: the "seen side" of a
// face without viewpoints is the side with more of them within 3 m (the room it bounds).
struct Occupancy {
  static constexpr double kCell = 0.1;
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();
  int nx = 0, ny = 0;
  std::vector<std::uint32_t> count;
  std::uint32_t at(const Eigen::Vector2d& p) const {
    const int x = static_cast<int>(std::floor((p.x() - lo.x()) / kCell));
    const int y = static_cast<int>(std::floor((p.y() - lo.y()) / kCell));
    if (x < 0 || y < 0 || x >= nx || y >= ny) return 0;
    return count[static_cast<std::size_t>(y) * nx + x];
  }
};

Occupancy occupancy(const std::vector<Eigen::Vector3f>& points, const Storey& storey) {
  Occupancy o;
  Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
  for (const auto& p : points) {
    lo = lo.cwiseMin(p.head<2>().cast<double>());
    hi = hi.cwiseMax(p.head<2>().cast<double>());
  }
  o.lo = lo;
  o.nx = static_cast<int>((hi.x() - lo.x()) / Occupancy::kCell) + 1;
  o.ny = static_cast<int>((hi.y() - lo.y()) / Occupancy::kCell) + 1;
  o.count.assign(static_cast<std::size_t>(o.nx) * o.ny, 0);
  for (const auto& p : points) {
    if (p.z() < storey.floor - 0.1 || p.z() > storey.ceiling + 0.1) continue;
    const int x = static_cast<int>((p.x() - lo.x()) / Occupancy::kCell);
    const int y = static_cast<int>((p.y() - lo.y()) / Occupancy::kCell);
    ++o.count[static_cast<std::size_t>(y) * o.nx + x];
  }
  return o;
}

// +1 when the face's +n side holds more of the storey's points (0.3..3 m off it), else -1.
double sideByOccupancy(const Occupancy& o, const Face& f) {
  double plus = 0, minus = 0;
  const Eigen::Vector2d u = f.u();
  for (double t = f.t0; t <= f.t1; t += Occupancy::kCell) {
    for (double e = 0.3; e <= 3.0; e += Occupancy::kCell) {
      const Eigen::Vector2d base = u * t + f.n * f.c;
      plus += o.at(base + f.n * e);
      minus += o.at(base - f.n * e);
    }
  }
  return plus >= minus ? 1.0 : -1.0;
}

// The face's line n . p = c fitted robustly to the plane's points: the densest 2.5 cm of their
// offsets first (a window pane or a door leaf behind the face, a plane tilted by them, do not
// move it), then total least squares on the points within `band` of the line, twice.
void fitLine(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& idx,
             double band, Face& f) {
  std::vector<double> a;
  a.reserve(idx.size());
  for (auto i : idx) a.push_back(f.n.dot(points[i].head<2>().cast<double>()));
  const double lo = *std::min_element(a.begin(), a.end());
  const double bin = 0.005;
  std::vector<int> hist(static_cast<std::size_t>((*std::max_element(a.begin(), a.end()) - lo) / bin) + 1, 0);
  for (double v : a) ++hist[static_cast<std::size_t>((v - lo) / bin)];
  std::size_t best = 0;
  int bestCount = -1;
  for (std::size_t k = 0; k < hist.size(); ++k) {
    int sum = 0;
    for (std::size_t j = k >= 2 ? k - 2 : 0; j <= k + 2 && j < hist.size(); ++j) sum += hist[j];
    if (sum > bestCount) bestCount = sum, best = k;
  }
  f.c = lo + (static_cast<double>(best) + 0.5) * bin;
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    std::size_t n = 0;
    for (auto i : idx) {
      const Eigen::Vector2d p = points[i].head<2>().cast<double>();
      if (std::abs(f.n.dot(p) - f.c) > (pass == 0 ? 0.015 : band)) continue;
      mean += p;
      ++n;
    }
    if (n < 10) return;
    mean /= static_cast<double>(n);
    for (auto i : idx) {
      const Eigen::Vector2d p = points[i].head<2>().cast<double>();
      if (std::abs(f.n.dot(p) - f.c) > (pass == 0 ? 0.015 : band)) continue;
      cov += (p - mean) * (p - mean).transpose();
    }
    const double tr = cov.trace(), det = cov(0, 0) * cov(1, 1) - cov(0, 1) * cov(1, 0);
    const double small = tr / 2 - std::sqrt(std::max(0.0, tr * tr / 4 - det));
    // The normal: the eigenvector of the smaller eigenvalue.
    Eigen::Vector2d n2 = std::abs(cov(0, 1)) > 1e-12 ? Eigen::Vector2d(cov(0, 1), small - cov(0, 0))
                                     : (cov(0, 0) < cov(1, 1) ? Eigen::Vector2d::UnitX()
                                                              : Eigen::Vector2d::UnitY());
    n2.normalize();
    if (n2.dot(f.n) < 0) n2 = -n2;
    f.n = n2;
    f.c = f.n.dot(mean);
  }
}

// A face from the points of one vertical plane; false when it is no wall face.
bool makeFace(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& idx,
              const segment::Plane& plane, double band, Face& f) {
  Eigen::Vector2d n(plane.normal.x(), plane.normal.y());
  if (n.norm() < 0.5 || idx.size() < 20) return false;
  f.n = n.normalized();
  fitLine(points, idx, band, f);
  const Eigen::Vector2d u = f.u();
  std::vector<double> t, z;
  t.reserve(idx.size());
  z.reserve(idx.size());
  for (auto i : idx) {
    const Eigen::Vector2d p = points[i].head<2>().cast<double>();
    if (std::abs(f.n.dot(p) - f.c) > band) continue;
    t.push_back(u.dot(p));
    z.push_back(points[i].z());
  }
  if (t.size() < 20) return false;
  f.t0 = quantile(t, 0.002);
  f.t1 = quantile(t, 0.998);
  f.z0 = quantile(z, 0.002);
  f.z1 = quantile(z, 0.998);
  f.points = t.size();
  return true;
}

void flip(Face& f) {
  const double t0 = f.t0;
  f.n = -f.n;
  f.c = -f.c;
  f.t0 = -f.t1;  // u() turns with n
  f.t1 = -t0;
}

}  // namespace

namespace {

// Pieces of one face (segment splits a wall into strips and pieces around openings, and may
// class them "other"): same seen side, within 3 deg and 3 cm, along the wall no more than
// 0.5 m apart. The union keeps the longest piece's line.
bool samePlane(const Face& a, const Face& b) {
  if (a.n.dot(b.n) < std::cos(3.0 * M_PI / 180.0)) return false;
  const Eigen::Vector2d mid = b.n * b.c + b.u() * ((b.t0 + b.t1) / 2);
  if (std::abs(a.n.dot(mid) - a.c) > 0.03) return false;
  const double b0 = a.u().dot(b.n * b.c + b.u() * b.t0), b1 = a.u().dot(b.n * b.c + b.u() * b.t1);
  return std::min(b0, b1) < a.t1 + 0.5 && std::max(b0, b1) > a.t0 - 0.5;
}

void absorb(Face& a, const Face& b) {
  const double b0 = a.u().dot(b.n * b.c + b.u() * b.t0), b1 = a.u().dot(b.n * b.c + b.u() * b.t1);
  a.t0 = std::min({a.t0, b0, b1});
  a.t1 = std::max({a.t1, b0, b1});
  a.z0 = std::min(a.z0, b.z0);
  a.z1 = std::max(a.z1, b.z1);
  a.points += b.points;
}

}  // namespace

// A face's real extent: segment's pieces miss stretches of a face (strips under its least
// area, pieces classed "other"), so every point of the cloud within the band of its line
// (seen from its side when viewpoints are known) is binned along it in 0.1 m; the run of
// occupied bins holding the face, bridged over gaps up to 0.5 m, is its extent, and its
// points' heights its z range.
void extendFace(const std::vector<Eigen::Vector3f>& points,
                const std::vector<Eigen::Vector3f>& seenFrom, const Storey& storey,
                double band, Face& f) {
  const double bin = 0.1;
  const double lo = f.t0 - 60.0;
  std::vector<std::uint32_t> count(1200, 0);
  std::vector<float> zmax(count.size(), -1e9f), zmin(count.size(), 1e9f);
  const Eigen::Vector2d u = f.u();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (p.z() < storey.floor + 0.1 || p.z() > storey.ceiling - 0.1) continue;  // not floor, ceiling
    const Eigen::Vector2d xy = p.head<2>().cast<double>();
    if (std::abs(f.n.dot(xy) - f.c) > band) continue;
    if (!seenFrom.empty() && f.n.dot(seenFrom[i].head<2>().cast<double>()) - f.c <= 0) continue;
    const double k = (u.dot(xy) - lo) / bin;
    if (k < 0 || k >= static_cast<double>(count.size())) continue;
    const auto b = static_cast<std::size_t>(k);
    ++count[b];
    zmax[b] = std::max(zmax[b], p.z());
    zmin[b] = std::min(zmin[b], p.z());
  }
  auto occupied = [&](std::size_t b) { return count[b] >= 5; };
  const auto first = static_cast<std::size_t>(std::clamp((f.t0 - lo) / bin, 0.0, 1199.0));
  const auto last = static_cast<std::size_t>(std::clamp((f.t1 - lo) / bin, 0.0, 1199.0));
  std::size_t a = first, b = last;
  for (std::size_t gap = 0, k = first; k-- > 0;) {  // walk down while gaps stay short
    gap = occupied(k) ? 0 : gap + 1;
    if (gap * bin > 0.5) break;
    if (occupied(k)) a = k;
  }
  for (std::size_t gap = 0, k = last + 1; k < count.size(); ++k) {
    gap = occupied(k) ? 0 : gap + 1;
    if (gap * bin > 0.5) break;
    if (occupied(k)) b = k;
  }
  f.t0 = std::min(f.t0, lo + static_cast<double>(a) * bin);
  f.t1 = std::max(f.t1, lo + static_cast<double>(b + 1) * bin);
  for (std::size_t k = a; k <= b; ++k) {
    if (!occupied(k)) continue;
    f.z0 = std::min(f.z0, static_cast<double>(zmin[k]));
    f.z1 = std::max(f.z1, static_cast<double>(zmax[k]));
  }
}

namespace {

// A low wall behind face f (see FaceSet::low), or false.
bool lowWall(const std::vector<Eigen::Vector3f>& points, const Face& f, const Storey& storey,
             const FloorPlanSettings& s, WallDraft& w) {
  if (f.length() < 2.0 || f.z1 - storey.floor < 1.0 || f.z0 > storey.floor + 0.5) return false;
  const double bin = 0.1;
  std::vector<std::uint32_t> count(static_cast<std::size_t>(f.length() / bin) + 1, 0);
  std::vector<double> depth;
  const Eigen::Vector2d u = f.u();
  // The top's level: the median height of the points just behind the face near its upper
  // edge (the face's own points stop a few centimetres under it).
  std::vector<double> z;
  for (const auto& p : points) {
    if (p.z() < f.z1 - 0.03 || p.z() > f.z1 + 0.1) continue;
    const Eigen::Vector2d xy = p.head<2>().cast<double>();
    const double e = f.c - f.n.dot(xy), t = u.dot(xy);
    if (e > s.faceBand && e < 0.3 && t >= f.t0 && t <= f.t1) z.push_back(p.z());
  }
  if (z.size() < 20) return false;
  const double top = quantile(z, 0.5);
  for (const auto& p : points) {
    if (std::abs(p.z() - top) > 0.03) continue;
    const Eigen::Vector2d xy = p.head<2>().cast<double>();
    const double e = f.c - f.n.dot(xy), t = u.dot(xy);
    if (e <= s.faceBand || e > 0.5 || t < f.t0 || t > f.t1) continue;
    depth.push_back(e);
    ++count[static_cast<std::size_t>((t - f.t0) / bin)];
  }
  std::size_t occupied = 0;
  for (auto c : count) occupied += c >= 3;
  if (10 * occupied < 6 * count.size()) return false;  // no top along most of it
  const double thickness = quantile(depth, 0.95);
  if (thickness < s.minThickness || thickness > 0.3) return false;
  w.u = u;
  w.thickness = thickness;
  w.assumed = false;
  w.p0 = f.n * (f.c - thickness / 2);
  w.s0 = f.t0;
  w.s1 = f.t1;
  w.top = top - storey.floor;
  return true;
}

}  // namespace

FaceSet wallFaces(const std::vector<Eigen::Vector3f>& points,
                  const std::vector<Eigen::Vector3f>& seenFrom,
                  const segment::PlaneResult& planes, const Storey& storey,
                  const FloorPlanSettings& s) {
  std::vector<std::vector<std::uint32_t>> members(planes.planes.size());
  for (std::size_t i = 0; i < planes.planeId.size(); ++i) {
    if (planes.planeId[i] >= 0) members[planes.planeId[i]].push_back(static_cast<std::uint32_t>(i));
  }
  const Occupancy occ = occupancy(points, storey);
  // Every vertical plane, whatever its class, as a face seen from its side.
  std::vector<Face> pieces;
  for (const auto& plane : planes.planes) {
    if (std::abs(plane.normal.z()) > std::sin(10.0 * M_PI / 180.0)) continue;
    Face f;
    if (!makeFace(points, members[plane.id], plane, s.faceBand, f)) continue;
    double side = 0;
    if (!seenFrom.empty()) {
      for (auto i : members[plane.id]) {
        side += f.n.dot(seenFrom[i].head<2>().cast<double>()) - f.c > 0 ? 1.0 : -1.0;
      }
    } else {
      side = sideByOccupancy(occ, f);
    }
    if (side < 0) flip(f);
    pieces.push_back(f);
  }
  // Largest first; each piece joins the first face it lies on.
  std::sort(pieces.begin(), pieces.end(),
            [](const Face& a, const Face& b) { return a.points > b.points; });
  std::vector<Face> faces;
  for (const auto& p : pieces) {
    bool joined = false;
    for (auto& f : faces) {
      if (samePlane(f, p)) {
        absorb(f, p);
        joined = true;
        break;
      }
    }
    if (!joined) faces.push_back(p);
  }
  // Sparse pieces (a few hundred points over metres: junk fitted across clutter) are no face:
  // a wall's face holds at least a fifth of the median face's points per metre.
  std::vector<double> density;
  for (const auto& f : faces) density.push_back(double(f.points) / std::max(f.length(), 0.1));
  std::vector<double> sorted = density;
  std::sort(sorted.begin(), sorted.end());
  const double minDensity = sorted.empty() ? 0.0 : 0.2 * sorted[sorted.size() / 2];
  auto wallLike = [&](const Face& f, double d) {
    return f.z1 >= storey.ceiling - s.ceilingReach && f.length() >= s.minFaceLength &&
           d >= minDensity;
  };
  // Only faces that are walls already are extended (a pillar's or a table's face is not).
  parallelFor(
      faces.size(),
      [&](std::size_t i) {
        if (wallLike(faces[i], density[i])) extendFace(points, seenFrom, storey, s.faceBand, faces[i]);
      },
      s.planes.threads);
  // Extended faces may now overlap: join them again.
  std::vector<Face> joined;
  std::vector<double> joinedDensity;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto& p = faces[i];
    if (density[i] < minDensity) continue;
    bool in = false;
    for (auto& f : joined) {
      if (samePlane(f, p)) {
        absorb(f, p);
        in = true;
        break;
      }
    }
    if (!in) joined.push_back(p);
  }
  FaceSet out;
  for (const auto& f : joined) {
    // Furniture, cabinets, people and clutter stop below the ceiling; walls reach it, but
    // for low walls with a thin top.
    if (f.z1 < storey.ceiling - s.ceilingReach) {
      WallDraft w;
      if (lowWall(points, f, storey, s, w)) out.low.push_back(w);
      continue;
    }
    if (f.length() < 1.0) out.pillars.push_back(f);
    if (f.length() >= s.minFaceLength) out.walls.push_back(f);
  }
  return out;
}

namespace {

double cosDeg(double deg) { return std::cos(deg * M_PI / 180.0); }

// Overlap [m] of the faces' extents along a's direction.
double overlap(const Face& a, const Face& b) {
  const Eigen::Vector2d u = a.u();
  const Eigen::Vector2d ub = b.u();
  const Eigen::Vector2d base = b.n * b.c;
  double b0 = u.dot(base + ub * b.t0), b1 = u.dot(base + ub * b.t1);
  if (b0 > b1) std::swap(b0, b1);
  return std::min(a.t1, b1) - std::max(a.t0, b0);
}

// The wall of a single face: the assumed thickness behind it.
WallDraft singleWall(const Face& f, int index, const FloorPlanSettings& s) {
  WallDraft w;
  w.u = f.u();
  w.thickness = s.defaultThickness;
  w.assumed = true;
  w.p0 = f.n * (f.c - s.defaultThickness / 2);  // the axis, behind the face
  w.s0 = f.t0;
  w.s1 = f.t1;
  w.faces = {index};
  return w;
}

// The wall between two faces seen from opposite sides, `a`'s direction.
// The distance behind face a to face b (seen from the other side), at the middle of their
// overlap along a: faces a few tenths of a degree apart in direction are parallel enough to
// pair, but 75 m from the origin their offsets differ by half a metre there.
double thicknessBetween(const Face& a, const Face& b) {
  const Eigen::Vector2d ub = b.u(), base = b.n * b.c;
  double b0 = a.u().dot(base + ub * b.t0), b1 = a.u().dot(base + ub * b.t1);
  if (b0 > b1) std::swap(b0, b1);
  const double mid = (std::max(a.t0, b0) + std::min(a.t1, b1)) / 2;
  const Eigen::Vector2d m = a.n * a.c + a.u() * mid;  // on a
  return b.c - b.n.dot(m);
}

WallDraft pairWall(const Face& a, const Face& b, int ia, int ib) {
  WallDraft w;
  w.u = a.u();
  w.thickness = thicknessBetween(a, b);
  w.p0 = a.n * (a.c - w.thickness / 2);
  const Eigen::Vector2d ub = b.u();
  const Eigen::Vector2d base = b.n * b.c;
  const double b0 = w.u.dot(base + ub * b.t0), b1 = w.u.dot(base + ub * b.t1);
  w.s0 = std::min({a.t0, b0, b1});
  w.s1 = std::max({a.t1, b0, b1});
  w.faces = {ia, ib};
  return w;
}

// Merges `b` into `a` when they are the same wall (collinear, overlapping or touching).
bool mergeInto(WallDraft& a, const WallDraft& b, const FloorPlanSettings& s) {
  if (std::abs(a.u.dot(b.u)) < cosDeg(s.parallelDeg)) return false;
  // Offsets at b's middle (not at the feet of the axes: see thicknessBetween).
  const Eigen::Vector2d bMid = b.at((b.s0 + b.s1) / 2);
  const double offset = a.n().dot(bMid - a.p0);
  const bool sameThickness = std::abs(a.thickness - b.thickness) < 0.03;
  const double tol = std::max(0.03, 0.25 * std::min(a.thickness, b.thickness));
  // An assumed wall on a measured one's face line, seen from the same side (an assumed
  // wall's face is on its +n side): the same face, the measured thickness wins.
  double faceOffset = 1e9;
  if (a.assumed != b.assumed) {
    const WallDraft& m = a.assumed ? b : a;
    const WallDraft& x = a.assumed ? a : b;
    const double side = m.n().dot(x.n()) > 0 ? 1.0 : -1.0;
    const double off = m.n().dot(x.at((x.s0 + x.s1) / 2) - m.p0);
    faceOffset = std::abs(off + side * x.thickness / 2 - side * m.thickness / 2);
  }
  if (a.assumed && b.assumed && a.n().dot(b.n()) < 0) return false;  // opposite faces
  if (!((sameThickness && std::abs(offset) < tol) || faceOffset < 0.03)) return false;
  const double sign = a.u.dot(b.u) > 0 ? 1.0 : -1.0;
  double b0 = a.u.dot(b.at(b.s0) - a.p0), b1 = a.u.dot(b.at(b.s1) - a.p0);
  if (sign < 0) std::swap(b0, b1);
  if (b0 > a.s1 + s.mergeGap || b1 < a.s0 - s.mergeGap) return false;
  if (a.assumed && !b.assumed) {  // take b's axis and thickness
    const double a0 = a.s0, a1 = a.s1;
    const Eigen::Vector2d p0 = b.p0;
    const Eigen::Vector2d u = b.u * sign;
    const double t0 = u.dot(a.at(a0) - p0), t1 = u.dot(a.at(a1) - p0);
    const double c0 = u.dot(b.at(b.s0) - p0), c1 = u.dot(b.at(b.s1) - p0);
    a.p0 = p0;
    a.u = u;
    a.s0 = std::min({t0, t1, c0, c1});
    a.s1 = std::max({t0, t1, c0, c1});
    a.thickness = b.thickness;
    a.assumed = false;
  } else {
    a.s0 = std::min(a.s0, b0);
    a.s1 = std::max(a.s1, b1);
  }
  for (int f : b.faces) {
    if (std::find(a.faces.begin(), a.faces.end(), f) == a.faces.end()) a.faces.push_back(f);
  }
  return true;
}

// Moves every wall end within cornerReach of another (non-parallel) wall's axis onto it.
void joinCorners(std::vector<WallDraft>& walls, const FloorPlanSettings& s) {
  std::vector<std::pair<double, double>> ends(walls.size());
  for (std::size_t i = 0; i < walls.size(); ++i) ends[i] = {walls[i].s0, walls[i].s1};
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const auto& a = walls[i];
    double best[2] = {1e9, 1e9};
    for (std::size_t j = 0; j < walls.size(); ++j) {
      if (i == j) continue;
      const auto& b = walls[j];
      const double cross = a.u.x() * b.u.y() - a.u.y() * b.u.x();
      if (std::abs(cross) < std::sin(30.0 * M_PI / 180.0)) continue;
      // a.p0 + s a.u on b's axis: b.n . (a.p0 + s a.u - b.p0) = 0
      const double sx = b.n().dot(b.p0 - a.p0) / b.n().dot(a.u);
      const double sb = b.u.dot(a.at(sx) - b.p0);
      const double reachB = s.cornerReach + a.thickness;
      if (sb < b.s0 - reachB || sb > b.s1 + reachB) continue;
      const double reach = s.cornerReach + b.thickness;
      const double d0 = std::abs(sx - a.s0), d1 = std::abs(sx - a.s1);
      if (d0 < reach && d0 < best[0] && d0 < d1) {
        best[0] = d0;
        ends[i].first = sx;
      }
      if (d1 < reach && d1 < best[1] && d1 <= d0) {
        best[1] = d1;
        ends[i].second = sx;
      }
    }
  }
  for (std::size_t i = 0; i < walls.size(); ++i) {
    walls[i].s0 = ends[i].first;
    walls[i].s1 = ends[i].second;
  }
}

}  // namespace

std::vector<WallDraft> wallsFromFaces(const std::vector<Face>& faces, const FloorPlanSettings& s) {
  std::vector<WallDraft> walls;
  std::vector<bool> paired(faces.size(), false);
  const double parallel = cosDeg(s.parallelDeg);
  // A recess: a face behind a longer face seen from the same side, within a wall's thickness
  // and along it (a door leaf set back in its frame, reaching near a low ceiling): no wall.
  std::vector<bool> recess(faces.size(), false);
  for (std::size_t j = 0; j < faces.size(); ++j) {
    const Face& b = faces[j];
    const Eigen::Vector2d mid = b.n * b.c + b.u() * ((b.t0 + b.t1) / 2);
    for (std::size_t i = 0; i < faces.size() && !recess[j]; ++i) {
      const Face& a = faces[i];
      if (i == j || a.length() <= b.length() || a.n.dot(b.n) < parallel) continue;
      const double depth = a.c - a.n.dot(mid);
      recess[j] = depth > 2 * s.faceBand && depth < s.maxThickness &&
                  overlap(a, b) >= 0.9 * b.length();
    }
  }
  for (std::size_t i = 0; i < faces.size(); ++i) {
    for (std::size_t j = i + 1; j < faces.size(); ++j) {
      const Face& a = faces[i];
      const Face& b = faces[j];
      if (a.n.dot(b.n) > -parallel) continue;  // seen from opposite sides
      const double thickness = thicknessBetween(a, b);
      if (thickness < s.minThickness || thickness > s.maxThickness) continue;
      const double ov = overlap(a, b);
      if (ov < std::min(0.5, 0.5 * std::min(a.length(), b.length()))) continue;
      walls.push_back(pairWall(a, b, static_cast<int>(i), static_cast<int>(j)));
      paired[i] = paired[j] = true;
    }
  }
  // Walls of two faces first, then the single faces on their lines or alone.
  for (std::size_t i = 0; i < faces.size(); ++i) {
    if (!paired[i] && !recess[i]) walls.push_back(singleWall(faces[i], static_cast<int>(i), s));
  }
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < walls.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < walls.size() && !merged; ++j) {
        if (mergeInto(walls[i], walls[j], s)) {
          walls.erase(walls.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
        }
      }
    }
  }
  std::vector<std::pair<double, double>> before;
  for (const auto& w : walls) before.emplace_back(w.s0, w.s1);
  joinCorners(walls, s);
  // A face under 1 m seen from one side and joined to no wall at either end is a pillar's
  // or a cabinet's side (findColumns takes the pillars), not a wall.
  std::vector<WallDraft> kept;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const auto& w = walls[i];
    const bool joined = w.s0 != before[i].first || w.s1 != before[i].second;
    if (w.faces.size() == 1 && w.assumed && w.s1 - w.s0 < 1.0 && !joined) continue;
    kept.push_back(w);
  }
  return kept;
}

void joinLowWalls(std::vector<WallDraft>& low, const std::vector<WallDraft>& walls,
                  const FloorPlanSettings& s) {
  std::vector<WallDraft> all(walls);
  all.insert(all.end(), low.begin(), low.end());
  joinCorners(all, s);
  for (std::size_t i = 0; i < low.size(); ++i) {
    low[i].s0 = all[walls.size() + i].s0;
    low[i].s1 = all[walls.size() + i].s1;
  }
}

}  // namespace traverse::bim::internal
