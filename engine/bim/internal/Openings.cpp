// Openings in the walls: where rays cross a wall's face and end behind it.
#include <algorithm>
#include <cmath>

#include "bim/internal/PlanParts.hpp"
#include "core/Parallel.hpp"
#include "spatial/VoxelWalk.hpp"

namespace traverse::bim::internal {
namespace {

// One face of one wall gridded along the wall's axis (s from the wall's s0) x up.
struct FaceGrid {
  double cell = 0.04;
  int ns = 0, nz = 0;
  std::vector<std::uint16_t> face, cross, inside;  // points on it, rays through, ending in the wall
  std::vector<Eigen::Vector2f> facePoints;         // (s, z) of the points on it
  std::vector<float> faceIntensity;                // their intensity (empty without)
  std::vector<float> faceDepth;                    // their depth behind the face's line [m]
  std::vector<Eigen::Vector3f> recessPoints;       // (s, z, depth) of points inside the wall behind it
  std::vector<std::uint8_t> absent;                // seen empty: nothing came back from there
  double lowest = 0.0;  // [m] above the floor: where the face's points start (1 %)
  // How the face's own points were seen from their viewpoints: the slope (dz / horizontal
  // distance) range and the horizontal distance, 1-99 %.
  double slope0 = 0.0, slope1 = 0.0, reach = 0.0;
  std::size_t at(int i, int k) const { return static_cast<std::size_t>(k) * ns + i; }
};

constexpr double kCrossingShare = 0.1;

void bump(std::vector<std::uint16_t>& v, std::size_t k) {
  if (v[k] < 65535) ++v[k];
}

FaceGrid gridFace(const std::vector<Eigen::Vector3f>& points,
                  const std::vector<Eigen::Vector3f>& seenFrom,
                  const std::vector<float>& intensity, const WallDraft& w,
                  const Face& f, const Storey& storey, const FloorPlanSettings& s) {
  FaceGrid g;
  g.cell = s.openingCell;
  const double len = w.s1 - w.s0;
  g.ns = std::max(1, static_cast<int>(std::ceil(len / g.cell)));
  g.nz = std::max(1, static_cast<int>(std::ceil(storey.height() / g.cell)));
  const std::size_t n = static_cast<std::size_t>(g.ns) * g.nz;
  g.face.assign(n, 0);
  g.cross.assign(n, 0);
  g.inside.assign(n, 0);
  // The face's frame: depth e behind it (positive into the wall), s along the wall's axis.
  const Eigen::Vector2d fn = f.n;
  const double fc = f.c;
  const Eigen::Vector2d origin = w.at(w.s0);
  const Eigen::Vector2d u = w.u;
  auto cellOf = [&](const Eigen::Vector2d& xy, double z, int& i, int& k) {
    const double sa = u.dot(xy - origin);
    i = static_cast<int>(std::floor(sa / g.cell));
    k = static_cast<int>(std::floor((z - storey.floor) / g.cell));
    return i >= 0 && k >= 0 && i < g.ns && k < g.nz;
  };
  const double inside = w.thickness + 0.03;
  std::vector<float> slopes, reaches;
  for (std::size_t j = 0; j < points.size(); ++j) {
    const Eigen::Vector3f& p = points[j];
    const Eigen::Vector2d xy = p.head<2>().cast<double>();
    const double e = fc - fn.dot(xy);
    int i = 0, k = 0;
    if (std::abs(e) < s.faceBand) {
      if (!seenFrom.empty()) {
        const Eigen::Vector3f d = p - seenFrom[j];
        const float flat = d.head<2>().norm();
        if (flat > 0.1f) {
          slopes.push_back(d.z() / flat);
          reaches.push_back(flat);
        }
      }
      if (cellOf(xy, p.z(), i, k)) {
        bump(g.face, g.at(i, k));
        g.facePoints.emplace_back(static_cast<float>(u.dot(xy - origin)), p.z());
        g.faceDepth.push_back(static_cast<float>(e));
        if (!intensity.empty()) g.faceIntensity.push_back(intensity[j]);
      }
      continue;
    }
    if (e < s.faceBand + 0.01) continue;
    if (e < inside && cellOf(xy, p.z(), i, k)) {
      g.recessPoints.emplace_back(static_cast<float>(u.dot(xy - origin)), p.z(), static_cast<float>(e));
    }
    if (seenFrom.empty()) {  // recesses only: a leaf or a pane inside the wall
      if (e < inside && cellOf(xy, p.z(), i, k)) {
        bump(g.cross, g.at(i, k));
        bump(g.inside, g.at(i, k));
      }
      continue;
    }
    const Eigen::Vector3d v = seenFrom[j].cast<double>();
    const double front = fn.dot(v.head<2>()) - fc;  // the viewpoint in front of the face
    if (front <= 0.05) continue;
    // A viewpoint is the pose-tree node's position, up to a keyframe spacing (~1 m) from the
    // sensor's: the crossing is off by that x e / (front + e), so only points close enough
    // behind the face place it within a few centimetres.
    if (e > kCrossingShare * (front + e)) continue;
    const Eigen::Vector3d q = v + (p.cast<double>() - v) * (front / (front + e));
    if (!cellOf(q.head<2>(), q.z(), i, k)) continue;
    bump(g.cross, g.at(i, k));
    if (e < inside) bump(g.inside, g.at(i, k));
  }
  if (slopes.size() >= 100) {
    auto at = [](std::vector<float>& v, double q) {
      const auto k = static_cast<std::size_t>(q * double(v.size() - 1));
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
      return static_cast<double>(v[k]);
    };
    g.slope0 = at(slopes, 0.01);
    g.slope1 = at(slopes, 0.99);
    g.reach = at(reaches, 0.99);
  }
  if (!g.facePoints.empty()) {
    std::vector<float> z;
    for (const auto& p : g.facePoints) z.push_back(p.y());
    const auto k = static_cast<std::size_t>(0.01 * double(z.size() - 1));
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(k), z.end());
    g.lowest = std::max(0.0, double(z[k]) - storey.floor);
  }
  return g;
}

// Where the cloud has points, in 10 cm voxels over its bounds, floor and ceiling left out (a
// ray grazing them is not blocked): a ray meeting one is blocked.
struct Solid {
  static constexpr float kVoxel = 0.1f;
  Eigen::Vector3f lo = Eigen::Vector3f::Zero();
  Eigen::Vector3i n = Eigen::Vector3i::Zero();
  std::vector<std::uint8_t> bits;
  bool at(const Eigen::Vector3i& c) const {  // c relative to lo
    if ((c.array() < 0).any() || (c.array() >= n.array()).any()) return false;
    return bits[(static_cast<std::size_t>(c.z()) * n.y() + c.y()) * n.x() + c.x()] != 0;
  }
};

Solid solidOf(const std::vector<Eigen::Vector3f>& points, const Storey& storey) {
  Solid g;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
  for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (points.empty()) return g;
  g.lo = lo;
  g.n = ((hi - lo) / Solid::kVoxel).cast<int>() + Eigen::Vector3i::Ones();
  g.bits.assign(static_cast<std::size_t>(g.n.x()) * g.n.y() * g.n.z(), 0);
  for (const auto& p : points) {
    if (p.z() < storey.floor + 0.1 || p.z() > storey.ceiling - 0.1) continue;
    const Eigen::Vector3i c = ((p - lo) / Solid::kVoxel).cast<int>();
    g.bits[(static_cast<std::size_t>(c.z()) * g.n.y() + c.y()) * g.n.x() + c.x()] = 1;
  }
  return g;
}

// The distinct viewpoints (the pose tree's nodes the points were measured from).
std::vector<Eigen::Vector3f> distinctViewpoints(const std::vector<Eigen::Vector3f>& seenFrom) {
  std::vector<Eigen::Vector3f> v(seenFrom);
  auto less = [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(v.begin(), v.end(), less);
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// Openings onto nothing (an exterior door or window with no ground or wall behind it in
// range, a pane that returns nothing): no point on the face and no ray through it, though
// three viewpoints saw the place unblocked, at a slope and distance the face's own points
// were seen at and at 30 deg or more to the face. Decided per 3 x 3 cells; a block with any
// point or ray in it is not absent.
void markAbsent(FaceGrid& g, const WallDraft& w, const Face& f, const Storey& storey,
                const Solid& solid, const std::vector<Eigen::Vector3f>& viewpoints) {
  g.absent.assign(g.face.size(), 0);
  if (g.reach <= 0 || solid.bits.empty()) return;
  std::vector<Eigen::Vector3f> front;
  for (const auto& v : viewpoints) {
    if (f.n.dot(v.head<2>().cast<double>()) - f.c > 0.3) front.push_back(v);
  }
  const Eigen::Vector2d origin = w.at(w.s0);
  const float inverse = 1.0f / Solid::kVoxel;
  for (int k0 = 0; k0 + 3 <= g.nz; k0 += 3) {
    for (int i0 = 0; i0 + 3 <= g.ns; i0 += 3) {
      bool empty = true;
      for (int k = k0; k < k0 + 3 && empty; ++k) {
        for (int i = i0; i < i0 + 3 && empty; ++i) {
          const std::size_t c = g.at(i, k);
          empty = g.face[c] == 0 && g.cross[c] == 0;
        }
      }
      if (!empty) continue;
      // The block's centre on the face's line.
      const Eigen::Vector2d axis = origin + w.u * ((i0 + 1.5) * g.cell);
      const Eigen::Vector2d xy = axis + f.n * (f.c - f.n.dot(axis));
      const Eigen::Vector3f q(static_cast<float>(xy.x()), static_cast<float>(xy.y()),
                              static_cast<float>(storey.floor + (k0 + 1.5) * g.cell));
      int votes = 0;
      for (const auto& v : front) {
        const Eigen::Vector3f d = q - v;
        const float flat = d.head<2>().norm();
        if (flat > g.reach || flat < 0.3f) continue;
        const double slope = d.z() / flat;
        if (slope < g.slope0 || slope > g.slope1) continue;
        // At 30 deg or more to the face (a grazing ray runs along the face's own voxels, and
        // past a wall across it, short of the point), up to 15 cm before the face: the last
        // stretch is the face's own neighbourhood.
        const double dist = f.n.dot(v.head<2>().cast<double>()) - f.c;
        if (dist < 0.5 * d.norm()) continue;
        const Eigen::Vector3f stop = v + d * static_cast<float>(1.0 - 0.15 / dist);
        bool blocked = false;
        spatial::walkVoxels(v - solid.lo, stop - solid.lo, inverse, [&](const Eigen::Vector3i& c) {
          blocked = solid.at(c);
          return !blocked;
        });
        if (!blocked && ++votes >= 3) break;
      }
      if (votes < 3) continue;
      for (int k = k0; k < k0 + 3; ++k) {
        for (int i = i0; i < i0 + 3; ++i) g.absent[g.at(i, k)] = 1;
      }
    }
  }
}

struct Region {
  int i0 = 1 << 30, i1 = -1, k0 = 1 << 30, k1 = -1;
  std::size_t cells = 0, cross = 0, inside = 0;
};

// Open cells: more rays through than points on; one cell of closing fills the gaps.
std::vector<std::uint8_t> openMask(const FaceGrid& g) {
  std::vector<std::uint8_t> open(g.face.size(), 0);
  for (std::size_t c = 0; c < open.size(); ++c) {
    open[c] = (g.cross[c] > 0 && g.cross[c] > g.face[c]) || (!g.absent.empty() && g.absent[c]);
  }
  auto dilate = [&](const std::vector<std::uint8_t>& m, bool grow) {
    std::vector<std::uint8_t> out(m);
    for (int k = 0; k < g.nz; ++k) {
      for (int i = 0; i < g.ns; ++i) {
        bool any = !grow;
        for (int dk = -1; dk <= 1; ++dk) {
          for (int di = -1; di <= 1; ++di) {
            const int a = i + di, b = k + dk;
            const bool v = a >= 0 && b >= 0 && a < g.ns && b < g.nz ? m[g.at(a, b)] != 0 : !grow;
            any = grow ? (any || v) : (any && v);
          }
        }
        out[g.at(i, k)] = any;
      }
    }
    return out;
  };
  // Closing, but a cell with points on the face stays closed (a jamb is not filled in).
  auto closed = dilate(dilate(open, true), false);
  for (std::size_t c = 0; c < open.size(); ++c) {
    if (g.face[c] > 0 && g.cross[c] <= g.face[c]) closed[c] = 0;
  }
  return closed;
}

std::vector<Region> regions(const FaceGrid& g, const std::vector<std::uint8_t>& open) {
  std::vector<int> label(open.size(), -1);
  std::vector<Region> out;
  std::vector<std::pair<int, int>> stack;
  for (int k = 0; k < g.nz; ++k) {
    for (int i = 0; i < g.ns; ++i) {
      if (!open[g.at(i, k)] || label[g.at(i, k)] >= 0) continue;
      Region r;
      const int id = static_cast<int>(out.size());
      stack.assign(1, {i, k});
      label[g.at(i, k)] = id;
      while (!stack.empty()) {
        auto [a, b] = stack.back();
        stack.pop_back();
        const std::size_t c = g.at(a, b);
        r.i0 = std::min(r.i0, a), r.i1 = std::max(r.i1, a);
        r.k0 = std::min(r.k0, b), r.k1 = std::max(r.k1, b);
        ++r.cells;
        r.cross += g.cross[c];
        r.inside += g.inside[c];
        const int nb[4][2] = {{a + 1, b}, {a - 1, b}, {a, b + 1}, {a, b - 1}};
        for (const auto& q : nb) {
          if (q[0] < 0 || q[1] < 0 || q[0] >= g.ns || q[1] >= g.nz) continue;
          const std::size_t cq = g.at(q[0], q[1]);
          if (open[cq] && label[cq] < 0) {
            label[cq] = id;
            stack.push_back({q[0], q[1]});
          }
        }
      }
      out.push_back(r);
    }
  }
  return out;
}

double quantile(std::vector<double>& v, double q) {
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * double(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// An edge from the face's last points (`face`, the solid side) and the points set back
// inside the wall near them (`recess`): the noise spreads the face's points a centimetre or
// two past the edge, but the reveal (the jamb's, head's or sill's surface across the wall)
// stands at the edge itself and is the densest recess near the face's end; its median there
// is the edge. `up`: the opening lies above (or right of) the face's points.
double edgeOf(std::vector<double> face, std::vector<double> recess, bool up) {
  if (!up) {
    for (auto& x : face) x = -x;
    for (auto& x : recess) x = -x;
  }
  const double f = quantile(face, 0.98);
  std::vector<double> near;
  for (double x : recess) {
    if (x > f - 0.06 && x < f + 0.04) near.push_back(x);
  }
  const double e = near.size() >= 10 ? quantile(near, 0.5) : f;
  return up ? e : -e;
}

// The opening's edges from the face's own points around it: the jambs' last points left
// and right, the head's and the sill's; the grid's edge where the face is not seen there.
Opening refine(const FaceGrid& g, const Region& r, const Storey& storey,
               const FloorPlanSettings& s) {
  double sL = r.i0 * g.cell, sR = (r.i1 + 1) * g.cell;
  double zB = r.k0 * g.cell, zT = (r.k1 + 1) * g.cell;  // above the floor
  const double m = 2 * g.cell;
  std::vector<double> left, right, above, below, rLeft, rRight, rBelow;
  for (const auto& p : g.recessPoints) {
    const double ps = p.x(), pz = p.y() - storey.floor;
    const bool inZ = pz > zB + m && pz < zT - m;
    const bool inS = ps > sL + m && ps < sR - m;
    if (inZ && ps > sL - 0.1 && ps < (sL + sR) / 2) rLeft.push_back(ps);
    if (inZ && ps < sR + 0.1 && ps > (sL + sR) / 2) rRight.push_back(ps);
    if (inS && pz > zB - 0.1 && pz < (zB + zT) / 2) rBelow.push_back(pz);
  }
  for (const auto& p : g.facePoints) {
    const double ps = p.x(), pz = p.y() - storey.floor;
    const bool inZ = pz > zB + m && pz < zT - m;
    const bool inS = ps > sL + m && ps < sR - m;
    if (inZ && ps < sL + m && ps > sL - 0.3) left.push_back(ps);
    if (inZ && ps > sR - m && ps < sR + 0.3) right.push_back(ps);
    if (inS && pz > zT - m && pz < zT + 0.3) above.push_back(pz);
    if (inS && pz < zB + m && pz > zB - 0.3) below.push_back(pz);
  }
  if (left.size() >= 5) sL = edgeOf(left, rLeft, true);
  if (right.size() >= 5) sR = edgeOf(right, rRight, false);
  // The head's underside is seen only from below it, rarely from a sensor carried at 2 m:
  // the points just under the head are the leaf's or the pane's, so the head is the face's
  // own edge (its points do not spread up or down: the range noise is across the face).
  if (zT >= storey.height() - 3 * g.cell) {
    // Open up to the ceiling's edge (an entrance the storey's height: its top cells hold the
    // ceiling's points over the face's line, not rays through): the head is the ceiling.
    zT = storey.height();
  } else if (above.size() >= 5) {
    zT = quantile(above, 0.02);
  }
  // Reaching the floor: starting within doorMaxSill of it, or of the face's lowest points
  // when the rig does not see that low (a scanner tilting up from 0.4 m).
  const bool floorReached = r.k0 * g.cell <= std::max(s.doorMaxSill, g.lowest + s.doorMaxSill);
  if (floorReached) {
    zB = 0.0;  // the storey's floor
  } else if (below.size() >= 5) {
    zB = edgeOf(below, rBelow, true);
  }
  Opening o;
  o.offset = sL;
  o.width = sR - sL;
  o.sill = zB;
  o.height = std::min(zT, storey.height()) - zB;
  if (!floorReached) {
    o.kind = Opening::Kind::Window;
  } else {
    // A leaf is a plane set back in the wall across the opening's middle: most points
    // behind the middle at one depth. A passage's middle has no such points (its reveals
    // stand at its edges; the rays through its middle go on into the room behind).
    std::vector<double> depth;
    const double w = sR - sL, h = zT - zB;
    for (const auto& p : g.recessPoints) {
      const double pz = p.y() - storey.floor;
      if (p.x() > sL + 0.2 * w && p.x() < sR - 0.2 * w && pz > zB + 0.2 * h && pz < zT - 0.2 * h) {
        depth.push_back(p.z());
      }
    }
    std::size_t atLeaf = 0;
    if (depth.size() >= 20) {
      const double leafDepth = quantile(depth, 0.5);
      for (double d : depth) atLeaf += std::abs(d - leafDepth) < 0.02;
    }
    o.kind = depth.size() >= 20 && 10 * atLeaf >= 6 * depth.size() ? Opening::Kind::Door
                                                                   : Opening::Kind::Passage;
  }
  return o;
}

std::vector<Opening> faceOpenings(const FaceGrid& g, const Storey& storey,
                                  const FloorPlanSettings& s) {
  std::vector<Opening> out;
  const auto open = openMask(g);
  for (const auto& r : regions(g, open)) {
    const double w = (r.i1 - r.i0 + 1) * g.cell, h = (r.k1 - r.k0 + 1) * g.cell;
    if (w < s.minOpeningWidth || h < s.minOpeningHeight) continue;
    const double fill = double(r.cells) / double((r.i1 - r.i0 + 1) * (r.k1 - r.k0 + 1));
    if (fill < 0.5) continue;
    Opening o = refine(g, r, storey, s);
    if (o.width >= s.minOpeningWidth && o.height >= s.minOpeningHeight) out.push_back(o);
  }
  return out;
}

// A closed door flush with the face (its leaf within the face's band: rays end on it, none
// behind) shows in two ways: its points return less than the face around it at the same
// height (reflectivity), and they lie a centimetre behind the face's line (the leaf set back
// in its frame: the depth's mean over a 4 cm cell is a few millimetres precise where one
// point's noise is a centimetre). A cell is marked when its mean intensity is under `kDim` x
// the median of its row within 1.5 m, or its mean depth over `kRecess` more than that row's
// median; marked regions 0.6-1.6 m wide and at least 1.6 m tall from the face's lowest
// points, filling 70 % of their box and overlapping no opening found otherwise, are doors.
// Each edge is the split of the points' values across it with the least within-side
// variance, on the depth where it marked a quarter of the region's cells.
constexpr double kDim = 0.82;
constexpr double kRecess = 0.005;  // [m]

double splitAt(std::vector<std::pair<double, float>> v, double lo, double hi) {
  std::sort(v.begin(), v.end());
  double best = (lo + hi) / 2, bestCost = 1e300;
  std::vector<double> prefix(v.size() + 1, 0), prefix2(v.size() + 1, 0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    prefix[i + 1] = prefix[i] + v[i].second;
    prefix2[i + 1] = prefix2[i] + double(v[i].second) * v[i].second;
  }
  const double n = double(v.size());
  for (std::size_t i = 5; i + 5 < v.size(); ++i) {
    if (v[i].first < lo || v[i].first > hi) continue;
    const double a = double(i), b = n - a;
    const double ca = prefix2[i] - prefix[i] * prefix[i] / a;
    const double cb = (prefix2.back() - prefix2[i]) - (prefix.back() - prefix[i]) * (prefix.back() - prefix[i]) / b;
    if (ca + cb < bestCost) bestCost = ca + cb, best = (v[i - 1].first + v[i].first) / 2;
  }
  return best;
}

// Per cell: marked when `differs(cell mean, row median)` of the face points' `value`.
// `measured`, when given, gets the cells that had a mean and a row to compare it with.
template <class Differs>
std::vector<std::uint8_t> markCells(const FaceGrid& g, const Storey& storey,
                                    const std::vector<float>& value, Differs differs,
                                    std::vector<std::uint8_t>* measured = nullptr) {
  const std::size_t n = g.face.size();
  std::vector<std::uint8_t> marked(n, 0);
  if (measured != nullptr) measured->assign(n, 0);
  if (value.size() != g.facePoints.size() || value.empty()) return marked;
  std::vector<float> sum(n, 0);
  std::vector<std::uint16_t> cnt(n, 0);
  for (std::size_t j = 0; j < g.facePoints.size(); ++j) {
    const int i = static_cast<int>(std::floor(g.facePoints[j].x() / g.cell));
    const int k = static_cast<int>(std::floor((g.facePoints[j].y() - storey.floor) / g.cell));
    if (i < 0 || k < 0 || i >= g.ns || k >= g.nz) continue;
    sum[g.at(i, k)] += value[j];
    ++cnt[g.at(i, k)];
  }
  const int reach = static_cast<int>(1.5 / g.cell);
  std::vector<float> row;
  for (int k = 0; k < g.nz; ++k) {
    for (int i = 0; i < g.ns; ++i) {
      if (cnt[g.at(i, k)] < 3) continue;
      row.clear();
      for (int a = std::max(0, i - reach); a <= std::min(g.ns - 1, i + reach); ++a) {
        if (cnt[g.at(a, k)] >= 3) row.push_back(sum[g.at(a, k)] / cnt[g.at(a, k)]);
      }
      if (row.size() < 20) continue;
      std::nth_element(row.begin(), row.begin() + static_cast<std::ptrdiff_t>(row.size() / 2), row.end());
      marked[g.at(i, k)] = differs(sum[g.at(i, k)] / cnt[g.at(i, k)], row[row.size() / 2]);
      if (measured != nullptr) (*measured)[g.at(i, k)] = 1;
    }
  }
  return marked;
}

std::vector<Opening> flushDoors(const FaceGrid& g, const Storey& storey,
                                const FloorPlanSettings& s, const std::vector<Opening>& found) {
  std::vector<Opening> out;
  if (g.facePoints.empty()) return out;
  const auto dim = markCells(g, storey, g.faceIntensity,
                             [](float cell, float row) { return cell < kDim * row; });
  std::vector<std::uint8_t> measured;
  const auto recessed = markCells(
      g, storey, g.faceDepth, [](float cell, float row) { return cell > row + kRecess; },
      &measured);
  std::vector<std::uint8_t> leaf(dim.size());
  for (std::size_t c = 0; c < leaf.size(); ++c) leaf[c] = dim[c] || recessed[c];
  for (const auto& r : regions(g, leaf)) {
    const double w = (r.i1 - r.i0 + 1) * g.cell, h = (r.k1 - r.k0 + 1) * g.cell;
    const double fill = double(r.cells) / double((r.i1 - r.i0 + 1) * (r.k1 - r.k0 + 1));
    if (w < 0.6 || w > 1.6 || h < 1.6 || fill < 0.7) continue;
    // Reaching the floor: from the face's lowest points, or with the face under it too
    // rarely measured to tell (seen from far, at a grazing angle: no cell mean to compare),
    // never over a stretch of measured face that is not marked.
    std::size_t below = 0, solid = 0;
    const int lowK = static_cast<int>(std::floor((g.lowest + s.doorMaxSill) / g.cell));
    for (int k = std::max(0, lowK); k < r.k0; ++k) {
      for (int i = r.i0; i <= r.i1; ++i) {
        ++below;
        solid += measured[g.at(i, k)] && !leaf[g.at(i, k)];
      }
    }
    if (10 * solid > 3 * below) continue;  // not reaching the floor
    double sL = r.i0 * g.cell, sR = (r.i1 + 1) * g.cell, zT = (r.k1 + 1) * g.cell;
    bool overlaps = false;
    for (const auto& o : found) overlaps = overlaps || (o.offset < sR && o.offset + o.width > sL);
    if (overlaps) continue;
    std::size_t byDepth = 0;
    for (int k = r.k0; k <= r.k1; ++k) {
      for (int i = r.i0; i <= r.i1; ++i) {
        byDepth += recessed[g.at(i, k)];
      }
    }
    // The depth's step is the leaf's edge itself; the reflectivity's is blurred by the
    // cloud's voxels on the jamb's side (measured on corridor-37m's four doors: widths 0.98-1.02
    // m by depth, 0.95-0.96 by intensity, truth 1.0).
    const bool deep = 4 * byDepth >= r.cells || g.faceIntensity.empty();
    const std::vector<float>& cue = deep ? g.faceDepth : g.faceIntensity;
    std::vector<std::pair<double, float>> across, up;
    for (std::size_t j = 0; j < g.facePoints.size(); ++j) {
      const double ps = g.facePoints[j].x(), pz = g.facePoints[j].y() - storey.floor;
      if (pz > g.lowest + 0.1 && pz < zT - 0.2 && ps > sL - 0.3 && ps < sR + 0.3) {
        across.emplace_back(ps, cue[j]);
      }
      if (ps > sL + 0.1 && ps < sR - 0.1 && pz > zT - 0.4 && pz < zT + 0.3) {
        up.emplace_back(pz, cue[j]);
      }
    }
    std::vector<std::pair<double, float>> left, right;
    for (const auto& p : across) (p.first < (sL + sR) / 2 ? left : right).push_back(p);
    sL = splitAt(left, sL - 0.1, sL + 0.1);
    sR = splitAt(right, sR - 0.1, sR + 0.1);
    zT = splitAt(up, zT - 0.1, zT + 0.1);
    Opening o;
    o.kind = Opening::Kind::Door;
    o.offset = sL;
    o.width = sR - sL;
    o.sill = 0.0;
    o.height = std::min(zT, storey.height());
    if (o.width >= s.minOpeningWidth) out.push_back(o);
  }
  return out;
}

// The openings of both faces: one opening where they overlap (edges averaged).
std::vector<Opening> mergeFaces(std::vector<Opening> all) {
  std::sort(all.begin(), all.end(),
            [](const Opening& a, const Opening& b) { return a.offset < b.offset; });
  std::vector<Opening> out;
  for (const auto& o : all) {
    if (!out.empty()) {
      Opening& p = out.back();
      const double ov = std::min(p.offset + p.width, o.offset + o.width) - std::max(p.offset, o.offset);
      if (ov > 0.5 * std::min(p.width, o.width)) {
        const double l = (p.offset + o.offset) / 2, r = (p.offset + p.width + o.offset + o.width) / 2;
        p.offset = l;
        p.width = r - l;
        p.sill = (p.sill + o.sill) / 2;
        p.height = (p.height + o.height) / 2;
        if (o.kind == Opening::Kind::Door) p.kind = o.kind;  // a leaf seen from one side
        continue;
      }
    }
    out.push_back(o);
  }
  return out;
}

}  // namespace

std::vector<std::vector<Opening>> findOpenings(const std::vector<Eigen::Vector3f>& points,
                                               const std::vector<Eigen::Vector3f>& seenFrom,
                                               const std::vector<float>& intensity,
                                               const std::vector<WallDraft>& walls,
                                               const std::vector<Face>& faces,
                                               const Storey& storey, const FloorPlanSettings& s) {
  std::vector<std::vector<Opening>> out(walls.size());
  const Solid solid = seenFrom.empty() ? Solid{} : solidOf(points, storey);
  const auto viewpoints = distinctViewpoints(seenFrom);
  parallelFor(
      walls.size(),
      [&](std::size_t w) {
        std::vector<Opening> all;
        for (int fi : walls[w].faces) {
          FaceGrid g = gridFace(points, seenFrom, intensity, walls[w], faces[fi], storey, s);
          markAbsent(g, walls[w], faces[fi], storey, solid, viewpoints);
          auto found = faceOpenings(g, storey, s);
          auto flush = flushDoors(g, storey, s, found);
          found.insert(found.end(), flush.begin(), flush.end());
          all.insert(all.end(), found.begin(), found.end());
        }
        out[w] = mergeFaces(std::move(all));
      },
      s.planes.threads);
  return out;
}

}  // namespace traverse::bim::internal
