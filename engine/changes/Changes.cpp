#include "changes/Changes.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/Parallel.hpp"
#include "spatial/VoxelWalk.hpp"

namespace traverse::changes {

const char* changeClassName(ChangeClass c) {
  switch (c) {
    case ChangeClass::Added: return "added";
    case ChangeClass::Removed: return "removed";
    case ChangeClass::Moved: return "moved";
    case ChangeClass::Unobserved: return "unobserved";
  }
  return "unknown";
}

Status ChangeSettings::validate() const {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(voxel) || voxel < 0.005 || voxel > 2.0) return Error::invalid("the voxel must be 0.005 to 2 m");
  if (!finite(noise) || noise < 0 || noise > 1.0) return Error::invalid("the noise must be 0 to 1 m");
  if (minPoints < 1) return Error::invalid("a cell needs at least one point to be occupied");
  if (minRays < 1) return Error::invalid("at least one ray must cross a cell to see it free");
  if (!finite(rayMargin) || rayMargin < 0 || rayMargin > 2.0) return Error::invalid("the ray margin must be 0 to 2 m");
  if (!finite(minVolume) || minVolume < 0) return Error::invalid("the minimum volume must be 0 m3 or more");
  if (!finite(moveDistance) || moveDistance < 0) return Error::invalid("the move distance must be 0 m or more");
  if (!finite(moveShape) || moveShape < 0 || moveShape > 1) return Error::invalid("the move shape tolerance must be 0 to 1");
  if (!finite(maxCells) || maxCells < 1) return Error::invalid("the cell limit must be positive");
  if (!finite(boxTrim) || boxTrim < 0 || boxTrim >= 0.5) return Error::invalid("the box trim must be 0 to 0.5");
  if (threads < 1) return Error::invalid("at least one thread is needed");
  return registration.validate();
}

namespace {

// Cell labels on the grid.
constexpr std::uint8_t kNone = 0, kAddCandidate = 1, kRemoveCandidate = 2;

struct Grid {
  Eigen::Vector3f min;  // A-local corner [m]
  float voxel = 0.05f;
  int nx = 0, ny = 0, nz = 0;
  std::size_t cells() const { return static_cast<std::size_t>(nx) * ny * nz; }
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * ny + y) * nx + x;
  }
  Eigen::Vector3i cellOf(const Eigen::Vector3f& p) const {
    const Eigen::Vector3f g = (p - min) / voxel;
    return {static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y())),
            static_cast<int>(std::floor(g.z()))};
  }
  bool inside(const Eigen::Vector3i& c) const {
    return c.x() >= 0 && c.y() >= 0 && c.z() >= 0 && c.x() < nx && c.y() < ny && c.z() < nz;
  }
};

void countPoints(const Grid& g, const std::vector<Eigen::Vector3f>& pts, std::vector<std::uint16_t>& count) {
  count.assign(g.cells(), 0);
  for (const auto& p : pts) {
    const auto c = g.cellOf(p);
    auto& n = count[g.index(c.x(), c.y(), c.z())];
    if (n < std::numeric_limits<std::uint16_t>::max()) ++n;
  }
}

// near[c] = 1 when an occupied cell lies within r cells (Chebyshev) of c: separable max.
std::vector<std::uint8_t> dilate(const Grid& g, const std::vector<std::uint8_t>& occ, int r) {
  std::vector<std::uint8_t> a = occ, b(occ.size());
  const int dims[3] = {g.nx, g.ny, g.nz};
  for (int axis = 0; axis < 3; ++axis) {
    for (int z = 0; z < g.nz; ++z)
      for (int y = 0; y < g.ny; ++y)
        for (int x = 0; x < g.nx; ++x) {
          const int at[3] = {x, y, z};
          std::uint8_t v = 0;
          for (int d = -r; d <= r && !v; ++d) {
            int q[3] = {x, y, z};
            q[axis] = at[axis] + d;
            if (q[axis] < 0 || q[axis] >= dims[axis]) continue;
            v = a[g.index(q[0], q[1], q[2])];
          }
          b[g.index(x, y, z)] = v;
        }
    std::swap(a, b);
  }
  return a;
}

// Visits the grid cells the segment from -> to crosses (spatial::walkVoxels), stopping
// `margin` metres short of `to`, at the grid's edge, or where visit(cell) returns false.
template <class Visit>
void traceRay(const Grid& g, const Eigen::Vector3f& from, const Eigen::Vector3f& to, float margin,
              Visit&& visit) {
  const Eigen::Vector3f d = to - from;
  const float length = d.norm();
  if (length <= margin) return;
  const Eigen::Vector3f stop = to - d * (margin / length);
  spatial::walkVoxels(from - g.min, stop - g.min, 1.0f / g.voxel, [&](const Eigen::Vector3i& c) {
    return g.inside(c) && visit(g.index(c.x(), c.y(), c.z()));
  });
}

struct Cluster {
  ChangeClass changeClass;
  std::vector<std::size_t> cells;
  Eigen::Vector3d min = Eigen::Vector3d::Constant(1e300), max = Eigen::Vector3d::Constant(-1e300);
  std::size_t points = 0;
  int mergedInto = -1;  // a removed cluster that became part of a move
  int movedFrom = -1;   // an added cluster: the removed one it came from
};

// 26-connected components of the cells labelled `label` (in `cls`).
void components(const Grid& g, const std::vector<std::uint8_t>& cls, std::uint8_t label,
                ChangeClass changeClass, std::vector<int>& clusterOf, std::vector<Cluster>& out) {
  std::vector<std::size_t> stack;
  for (std::size_t i = 0; i < cls.size(); ++i) {
    if (cls[i] != label || clusterOf[i] >= 0) continue;
    const int id = static_cast<int>(out.size());
    out.push_back({changeClass, {}});
    clusterOf[i] = id;
    stack.push_back(i);
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      out[id].cells.push_back(c);
      const int x = static_cast<int>(c % g.nx), y = static_cast<int>((c / g.nx) % g.ny),
                z = static_cast<int>(c / (static_cast<std::size_t>(g.nx) * g.ny));
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Eigen::Vector3i q(x + dx, y + dy, z + dz);
            if (!g.inside(q)) continue;
            const std::size_t n = g.index(q.x(), q.y(), q.z());
            if (cls[n] != label || clusterOf[n] >= 0) continue;
            clusterOf[n] = id;
            stack.push_back(n);
          }
    }
  }
}

std::array<double, 3> sortedSides(const Cluster& c) {
  std::array<double, 3> s{c.max.x() - c.min.x(), c.max.y() - c.min.y(), c.max.z() - c.min.z()};
  std::sort(s.begin(), s.end());
  return s;
}

double boxVolume(const Eigen::Vector3d& min, const Eigen::Vector3d& max, double voxel) {
  double v = 1.0;
  for (int k = 0; k < 3; ++k) v *= std::max(max[k] - min[k], voxel);
  return v;
}

// Boxes and point counts of the clusters, each point's cluster (-1: none).
void boxesOf(const Grid& g, const std::vector<int>& clusterOf, const std::vector<Eigen::Vector3f>& aPoints,
             const std::vector<Eigen::Vector3f>& bPoints, const Eigen::Vector3d& o, double trim,
             std::vector<Cluster>& clusters, std::vector<int>& pointClusterA,
             std::vector<int>& pointClusterB) {
  // Boxes and counts from the points (A's for removed, B's for the others): per axis the
  // `boxTrim` and 1 - `boxTrim` quantiles of the cluster's points, so that a few noisy or
  // mixed returns at an edge do not stretch it.
  pointClusterA.assign(aPoints.size(), -1);
  pointClusterB.assign(bPoints.size(), -1);
  std::vector<std::array<std::vector<float>, 3>> coords(clusters.size());
  const auto assign = [&](const std::vector<Eigen::Vector3f>& pts, bool fromA, std::vector<int>& of) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto c = g.cellOf(pts[i]);
      const int id = clusterOf[g.index(c.x(), c.y(), c.z())];
      if (id < 0 || (clusters[id].changeClass == ChangeClass::Removed) != fromA) continue;
      for (int k = 0; k < 3; ++k) coords[id][k].push_back(pts[i][k]);
      ++clusters[id].points;
      of[i] = id;
    }
  };
  assign(aPoints, true, pointClusterA);
  assign(bPoints, false, pointClusterB);
  for (std::size_t id = 0; id < clusters.size(); ++id) {
    for (int k = 0; k < 3; ++k) {
      auto& v = coords[id][k];
      if (v.empty()) continue;
      const auto cut = static_cast<std::size_t>(std::floor(trim * static_cast<double>(v.size() - 1)));
      std::nth_element(v.begin(), v.begin() + cut, v.end());
      clusters[id].min[k] = o[k] + v[cut];
      std::nth_element(v.begin(), v.end() - 1 - cut, v.end());
      clusters[id].max[k] = o[k] + v[v.size() - 1 - cut];
    }
    coords[id] = {};
  }
}

bool big(const Cluster& c, const ChangeSettings& s) {
  return c.points > 0 && boxVolume(c.min, c.max, s.voxel) >= s.minVolume;
}

// Each removed cluster pairs with the nearest added one of the same shape (a move).
void pairMoves(std::vector<Cluster>& clusters, const ChangeSettings& s) {
  for (std::size_t r = 0; r < clusters.size(); ++r) {
    if (clusters[r].changeClass != ChangeClass::Removed || !big(clusters[r], s)) continue;
    const auto rs = sortedSides(clusters[r]);
    const Eigen::Vector3d rc = 0.5 * (clusters[r].min + clusters[r].max);
    int best = -1;
    double bestDistance = s.moveDistance;
    for (std::size_t k = 0; k < clusters.size(); ++k) {
      const auto& c = clusters[k];
      if (c.changeClass != ChangeClass::Added || c.movedFrom >= 0 || !big(c, s)) continue;
      const auto cs = sortedSides(c);
      bool same = true;
      for (int j = 0; j < 3; ++j) {
        same = same && std::abs(cs[j] - rs[j]) <= std::max(s.moveShape * std::max(cs[j], rs[j]), 2 * s.voxel);
      }
      const double d = (0.5 * (c.min + c.max) - rc).norm();
      if (same && d <= bestDistance) {
        best = static_cast<int>(k);
        bestDistance = d;
      }
    }
    if (best >= 0) {
      clusters[best].movedFrom = static_cast<int>(r);
      clusters[r].mergedInto = best;
    }
  }
}

// The changes, largest first, and each point's change.
void collectChanges(const std::vector<Cluster>& clusters, const std::vector<int>& pointClusterA,
                    const std::vector<int>& pointClusterB, const ChangeSettings& s,
                    ChangeResult& result) {
  std::vector<int> changeOfCluster(clusters.size(), -1);
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    if (clusters[k].mergedInto < 0 && big(clusters[k], s)) order.push_back(k);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return boxVolume(clusters[x].min, clusters[x].max, s.voxel) >
           boxVolume(clusters[y].min, clusters[y].max, s.voxel);
  });
  for (const auto k : order) {
    const auto& c = clusters[k];
    Change ch;
    ch.changeClass = c.movedFrom >= 0 ? ChangeClass::Moved : c.changeClass;
    ch.min = c.min;
    ch.max = c.max;
    ch.points = c.points;
    ch.cells = c.cells.size();
    ch.volume = boxVolume(c.min, c.max, s.voxel);
    ch.cellVolume = static_cast<double>(c.cells.size()) * s.voxel * s.voxel * s.voxel;
    if (c.movedFrom >= 0) {
      ch.fromMin = clusters[c.movedFrom].min;
      ch.fromMax = clusters[c.movedFrom].max;
      changeOfCluster[c.movedFrom] = static_cast<int>(result.changes.size());
    }
    changeOfCluster[k] = static_cast<int>(result.changes.size());
    result.changes.push_back(ch);
  }
  result.changeOfA.assign(pointClusterA.size(), -1);
  result.changeOfB.assign(pointClusterB.size(), -1);
  for (std::size_t i = 0; i < pointClusterA.size(); ++i) {
    if (pointClusterA[i] >= 0) result.changeOfA[i] = changeOfCluster[pointClusterA[i]];
  }
  for (std::size_t i = 0; i < pointClusterB.size(); ++i) {
    if (pointClusterB[i] >= 0) result.changeOfB[i] = changeOfCluster[pointClusterB[i]];
  }
}

}  // namespace

Result<ChangeResult> detectChanges(const Epoch& a, const Epoch& b, const ChangeSettings& s,
                                   const Eigen::Isometry3d& initial, const Progress& progress) {
  if (auto st = s.validate(); !st) return st.error();
  if (a.cloud.empty() || b.cloud.empty()) return Error::invalid("both epochs need points to compare");
  if (a.viewpoint.size() != a.cloud.size() || b.viewpoint.size() != b.cloud.size()) {
    return Error::invalid("each epoch needs one viewpoint per point");
  }
  auto reg = registerEpochs(a, b, initial, s.registration, progress.child(0.0, 0.3));
  if (!reg) return reg.error();
  ChangeResult result;
  result.registration = *reg;
  result.levelOfDetection = reg->rmse + s.noise;
  result.tolerance = std::max(1, static_cast<int>(std::ceil(result.levelOfDetection / s.voxel - 1e-9)));

  // B (points and viewpoints) in A's local frame.
  const Eigen::Vector3d o = a.cloud.origin;
  const Eigen::Isometry3d T = Eigen::Translation3d(-o) * reg->T_a_b * Eigen::Translation3d(b.cloud.origin);
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  std::vector<Eigen::Vector3f> bPoints(b.cloud.size()), bViews(b.cloud.size());
  for (std::size_t i = 0; i < b.cloud.size(); ++i) {
    bPoints[i] = R * b.cloud.positions[i] + t;
    bViews[i] = R * b.viewpoint[i] + t;
  }

  // One grid over everything, padded by the tolerance and a cell.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  const std::vector<Eigen::Vector3f>* all[] = {&a.cloud.positions, &a.viewpoint, &bPoints, &bViews};
  for (const auto* v : all) {
    for (const auto& p : *v) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  Grid g;
  g.voxel = static_cast<float>(s.voxel);
  const float pad = g.voxel * static_cast<float>(result.tolerance + 2);
  g.min = lo - Eigen::Vector3f::Constant(pad);
  const Eigen::Vector3f span = (hi - lo + Eigen::Vector3f::Constant(2 * pad)) / g.voxel;
  const double cells = std::ceil(span.x()) * std::ceil(span.y()) * std::ceil(span.z());
  if (!(cells <= s.maxCells)) {
    return Error::invalid("the epochs span " + std::to_string(static_cast<int>(hi.x() - lo.x())) + " x " +
                          std::to_string(static_cast<int>(hi.y() - lo.y())) + " x " +
                          std::to_string(static_cast<int>(hi.z() - lo.z())) +
                          " m, too many cells of " + std::to_string(s.voxel) +
                          " m; give a larger voxel");
  }
  g.nx = static_cast<int>(std::ceil(span.x()));
  g.ny = static_cast<int>(std::ceil(span.y()));
  g.nz = static_cast<int>(std::ceil(span.z()));

  progress.report(0.35, "voxelising");
  std::vector<std::uint16_t> countA, countB;
  countPoints(g, a.cloud.positions, countA);
  countPoints(g, bPoints, countB);
  std::vector<std::uint8_t> occA(g.cells()), occB(g.cells());
  for (std::size_t i = 0; i < g.cells(); ++i) {
    occA[i] = countA[i] >= s.minPoints;
    occB[i] = countB[i] >= s.minPoints;
    result.cellsA += occA[i];
    result.cellsB += occB[i];
  }
  if (progress.cancelled()) return Error::cancelled();
  const auto nearA = dilate(g, occA, result.tolerance);
  const auto nearB = dilate(g, occB, result.tolerance);
  std::vector<std::uint8_t> cls(g.cells(), kNone);
  std::vector<std::int32_t> candidate(g.cells(), -1);
  std::size_t candidates = 0;
  for (std::size_t i = 0; i < g.cells(); ++i) {
    if (occB[i] && !nearA[i]) cls[i] = kAddCandidate;
    if (occA[i] && !nearB[i]) cls[i] = kRemoveCandidate;
    if (cls[i] != kNone) candidate[i] = static_cast<std::int32_t>(candidates++);
  }

  // Rays: A's through add candidates, B's through remove candidates.
  std::vector<std::atomic<std::uint32_t>> rays(candidates);
  for (auto& r : rays) r.store(0, std::memory_order_relaxed);
  const float margin = static_cast<float>(s.rayMargin);
  const auto trace = [&](const std::vector<Eigen::Vector3f>& pts, const std::vector<Eigen::Vector3f>& views,
                         const std::vector<std::uint8_t>& own, std::uint8_t wanted,
                         const Progress& p) -> Status {
    constexpr std::size_t kChunk = 1 << 15;
    const std::size_t chunks = (pts.size() + kChunk - 1) / kChunk;
    std::atomic<std::size_t> done{0};
    parallelFor(chunks, [&](std::size_t c) {
      if (p.cancelled()) return;
      const std::size_t end = std::min(pts.size(), (c + 1) * kChunk);
      for (std::size_t i = c * kChunk; i < end; ++i) {
        // A ray sees free space up to the first cell its own epoch holds: past it the
        // viewpoint (a keyframe's, up to half a keyframe spacing off) cannot be trusted.
        traceRay(g, views[i], pts[i], margin, [&](std::size_t cell) {
          if (own[cell]) return false;
          if (cls[cell] == wanted) rays[candidate[cell]].fetch_add(1, std::memory_order_relaxed);
          return true;
        });
      }
      p.report(static_cast<double>(++done) / chunks, "tracing rays");
    }, s.threads);
    if (p.cancelled()) return Error::cancelled();
    return {};
  };
  if (auto st = trace(a.cloud.positions, a.viewpoint, occA, kAddCandidate, progress.child(0.4, 0.65)); !st) {
    return st.error();
  }
  if (auto st = trace(bPoints, bViews, occB, kRemoveCandidate, progress.child(0.65, 0.9)); !st) {
    return st.error();
  }

  // Final labels: 1 added, 2 removed, 3 unobserved, 0 nothing.
  constexpr std::uint8_t kAdded = 1, kRemoved = 2, kUnobserved = 3;
  for (std::size_t i = 0; i < g.cells(); ++i) {
    if (cls[i] == kNone) continue;
    const bool seen = rays[candidate[i]].load(std::memory_order_relaxed) >= static_cast<std::uint32_t>(s.minRays);
    cls[i] = cls[i] == kAddCandidate ? (seen ? kAdded : kUnobserved) : (seen ? kRemoved : kNone);
  }
  progress.report(0.9, "clustering");
  std::vector<int> clusterOf(g.cells(), -1);
  std::vector<Cluster> clusters;
  components(g, cls, kAdded, ChangeClass::Added, clusterOf, clusters);
  components(g, cls, kRemoved, ChangeClass::Removed, clusterOf, clusters);
  components(g, cls, kUnobserved, ChangeClass::Unobserved, clusterOf, clusters);

  std::vector<int> pointClusterA, pointClusterB;
  boxesOf(g, clusterOf, a.cloud.positions, bPoints, o, s.boxTrim, clusters, pointClusterA, pointClusterB);
  pairMoves(clusters, s);
  collectChanges(clusters, pointClusterA, pointClusterB, s, result);
  progress.report(1.0, "changes found");
  return result;
}

}  // namespace traverse::changes
