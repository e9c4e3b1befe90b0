#include "filters/Reflections.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Geometry>

#include "core/Parallel.hpp"
#include "filters/SweepImages.hpp"
#include "spatial/VoxelWalk.hpp"
#include "spatial/PlaneFit.hpp"
#include "spatial/PointGrid.hpp"

namespace traverse::filters {
namespace {

using spatial::PlaneFit;
using spatial::PlaneMoments;
using spatial::PointGrid;

// The glassCell grid with each cell's plane (invalid when its points are not flat).
struct Cells {
  explicit Cells(const std::vector<Eigen::Vector3f>& points, float cell)
      : grid(points, cell), planes(grid.cellCount()) {}
  PointGrid grid;
  std::vector<PlaneFit> planes;
  Eigen::Vector3f centre(std::size_t c) const {
    const Eigen::Vector3i v = grid.cellOf(grid.point(*grid.cellBegin(c)));
    return (v.cast<float>() + Eigen::Vector3f::Constant(0.5f)) * grid.cell();
  }
};

void fitCells(Cells& cells, int threads) {
  parallelFor(
      cells.grid.cellCount(),
      [&](std::size_t c) {
        if (cells.grid.cellEnd(c) - cells.grid.cellBegin(c) < 4) return;
        PlaneMoments m;
        for (const auto* i = cells.grid.cellBegin(c); i != cells.grid.cellEnd(c); ++i) {
          m.add(cells.grid.point(*i));
        }
        const PlaneFit f = m.fit();
        if (f.planar(0.25, 0.0)) cells.planes[c] = f;
      },
      threads);
}

// Beams through and into each cell, from every k-th point.
struct BeamCounts {
  std::vector<std::uint32_t> through, ends;
};

BeamCounts countBeams(const Cells& cells, const std::vector<Eigen::Vector3f>& points,
                      const std::vector<Eigen::Vector3f>& origins,
                      const std::vector<std::uint32_t>& originOf, const ReflectionSettings& s) {
  const std::size_t stride =
      std::max<std::size_t>(1, points.size() / std::max<std::size_t>(1, s.sampledBeams));
  const std::size_t beams = (points.size() + stride - 1) / stride;
  const int workers = std::max(1, s.threads);
  std::vector<BeamCounts> part(static_cast<std::size_t>(workers));
  for (auto& p : part) {
    p.through.assign(cells.grid.cellCount(), 0);
    p.ends.assign(cells.grid.cellCount(), 0);
  }
  const float inverse = 1.0f / cells.grid.cell();
  const float slack = 0.75f * cells.grid.cell();
  parallelFor(
      static_cast<std::size_t>(workers),
      [&](std::size_t w) {
        BeamCounts& out = part[w];
        for (std::size_t b = w; b < beams; b += static_cast<std::size_t>(workers)) {
          const std::size_t i = b * stride;
          const Eigen::Vector3f& p = points[i];
          const Eigen::Vector3f& o = origins[originOf[i]];
          const Eigen::Vector3i pc = cells.grid.cellOf(p);
          const auto endCell = cells.grid.findCell(pc.x(), pc.y(), pc.z());
          if (endCell >= 0) ++out.ends[static_cast<std::size_t>(endCell)];
          const float length = (p - o).norm();
          if (length <= 2 * s.beyond) continue;
          const Eigen::Vector3f stop = p - (p - o) * (s.beyond / length);
          spatial::walkVoxels(o, stop, inverse, [&](const Eigen::Vector3i& v) {
            const auto c = cells.grid.findCell(v.x(), v.y(), v.z());
            if (c < 0 || c == endCell) return;
            const PlaneFit& f = cells.planes[static_cast<std::size_t>(c)];
            if (!f.valid()) return;
            const double so = f.distance(o.cast<double>()), sp = f.distance(p.cast<double>());
            if (so * sp >= 0 || std::abs(sp) < s.beyond) return;
            const Eigen::Vector3f x = o + (p - o) * static_cast<float>(so / (so - sp));
            const Eigen::Vector3f centre =
                (v.cast<float>() + Eigen::Vector3f::Constant(0.5f)) * cells.grid.cell();
            if ((x - centre).cwiseAbs().maxCoeff() <= slack)
              ++out.through[static_cast<std::size_t>(c)];
          });
        }
      },
      workers);
  BeamCounts sum = std::move(part[0]);
  for (std::size_t w = 1; w < part.size(); ++w) {
    for (std::size_t c = 0; c < sum.through.size(); ++c) {
      sum.through[c] += part[w].through[c];
      sum.ends[c] += part[w].ends[c];
    }
  }
  return sum;
}

// One pane while it is built: its cells and plane.
struct PaneCells {
  std::vector<std::size_t> cells;
  PlaneFit plane;
};

PlaneFit fitCellsPlane(const Cells& cells, const std::vector<std::size_t>& members) {
  PlaneMoments m;
  for (std::size_t c : members) {
    for (const auto* i = cells.grid.cellBegin(c); i != cells.grid.cellEnd(c); ++i) {
      m.add(cells.grid.point(*i));
    }
  }
  return m.fit();
}

// Neighbouring cells on one surface: normals within 15 deg, each centroid within half a cell
// of the other's plane (a glass wall's cells, not the floor or a person beside it).
bool sameSurface(const PlaneFit& a, const PlaneFit& b, double halfCell) {
  return std::abs(a.normal.dot(b.normal)) >= std::cos(15.0 * M_PI / 180.0) &&
         std::abs(a.distance(b.centroid)) <= halfCell &&
         std::abs(b.distance(a.centroid)) <= halfCell;
}

// Connected glass cells (26-neighbourhood) on one surface, each component with its plane.
std::vector<PaneCells> glassComponents(const Cells& cells, const std::vector<bool>& glass) {
  const double halfCell = 0.5 * cells.grid.cell();
  std::vector<PaneCells> out;
  std::vector<bool> seen(glass.size(), false);
  for (std::size_t start = 0; start < glass.size(); ++start) {
    if (!glass[start] || seen[start]) continue;
    PaneCells comp;
    std::vector<std::size_t> stack = {start};
    seen[start] = true;
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      comp.cells.push_back(c);
      const Eigen::Vector3i v = cells.grid.cellOf(cells.grid.point(*cells.grid.cellBegin(c)));
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            const auto n = cells.grid.findCell(v.x() + dx, v.y() + dy, v.z() + dz);
            if (n < 0 || !glass[static_cast<std::size_t>(n)] || seen[static_cast<std::size_t>(n)] ||
                !sameSurface(cells.planes[c], cells.planes[static_cast<std::size_t>(n)],
                             halfCell)) {
              continue;
            }
            seen[static_cast<std::size_t>(n)] = true;
            stack.push_back(static_cast<std::size_t>(n));
          }
        }
      }
    }
    comp.plane = fitCellsPlane(cells, comp.cells);
    out.push_back(std::move(comp));
  }
  return out;
}

// Components on one plane (normals within 3 deg, offsets within 2 cells) become one pane.
std::vector<PaneCells> mergeCoplanar(const Cells& cells, std::vector<PaneCells> comps) {
  const double cosLimit = std::cos(3.0 * M_PI / 180.0);
  const double offset = 2.0 * cells.grid.cell();
  std::vector<std::size_t> parent(comps.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t i = 0; i < comps.size(); ++i) {
    for (std::size_t j = i + 1; j < comps.size(); ++j) {
      const auto& a = comps[i].plane;
      const auto& b = comps[j].plane;
      if (!a.valid() || !b.valid()) continue;
      const double cosine = a.normal.dot(b.normal);
      if (std::abs(cosine) < cosLimit) continue;
      if (std::abs(a.distance(b.centroid)) > offset || std::abs(b.distance(a.centroid)) > offset) {
        continue;
      }
      parent[root(j)] = root(i);
    }
  }
  std::vector<PaneCells> out;
  std::vector<long> slot(comps.size(), -1);
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const std::size_t r = root(i);
    if (slot[r] < 0) {
      slot[r] = static_cast<long>(out.size());
      out.emplace_back();
    }
    auto& dst = out[static_cast<std::size_t>(slot[r])].cells;
    dst.insert(dst.end(), comps[i].cells.begin(), comps[i].cells.end());
  }
  for (auto& p : out) p.plane = fitCellsPlane(cells, p.cells);
  return out;
}

// A pane as the mirror test uses it: its plane, a basis on it, its (dilated) cells there.
struct Pane {
  GlassPane info;
  Eigen::Vector3f n, u, v;
  float d = 0.0f, inverse = 1.0f;
  std::unordered_set<std::uint64_t> cells;
  bool covers(const Eigen::Vector3f& x) const {
    const int a = static_cast<int>(std::floor(u.dot(x) * inverse));
    const int b = static_cast<int>(std::floor(v.dot(x) * inverse));
    return cells.count(spatial::packVoxel(a, b, 0)) > 0;
  }
};

Pane makePane(const Cells& cells, const PaneCells& pc) {
  Pane p;
  const PlaneFit& f = pc.plane;
  p.n = f.normal.cast<float>();
  p.d = static_cast<float>(f.d);
  const Eigen::Vector3f helper =
      std::abs(p.n.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
  p.u = p.n.cross(helper).normalized();
  p.v = p.n.cross(p.u);
  p.inverse = 1.0f / cells.grid.cell();
  std::unordered_set<std::uint64_t> own;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = -lo;
  for (std::size_t c : pc.cells) {
    for (const auto* i = cells.grid.cellBegin(c); i != cells.grid.cellEnd(c); ++i) {
      const Eigen::Vector3f& x = cells.grid.point(*i);
      own.insert(spatial::packVoxel(static_cast<int>(std::floor(p.u.dot(x) * p.inverse)),
                                    static_cast<int>(std::floor(p.v.dot(x) * p.inverse)), 0));
      lo = lo.cwiseMin(x.cast<double>());
      hi = hi.cwiseMax(x.cast<double>());
    }
  }
  // The pane is the whole surface around its glass cells: every coplanar cell reachable from
  // them on the plane joins (a glass wall whose returns are sparse in places, its frame and
  // the wall it sits in; beams do not pass opaque parts, so covering them costs nothing),
  // then one cell of dilation.
  std::unordered_map<std::uint64_t, bool> onPlane;  // 2-D cell -> visited
  const double halfCell = 0.5 * cells.grid.cell();
  for (std::size_t c = 0; c < cells.grid.cellCount(); ++c) {
    const PlaneFit& q = cells.planes[c];
    if (!q.valid() || !sameSurface(f, q, halfCell)) continue;
    const Eigen::Vector3f x = q.centroid.cast<float>();
    onPlane.emplace(spatial::packVoxel(static_cast<int>(std::floor(p.u.dot(x) * p.inverse)),
                                       static_cast<int>(std::floor(p.v.dot(x) * p.inverse)), 0),
                    false);
  }
  std::vector<std::uint64_t> stack(own.begin(), own.end());
  std::unordered_set<std::uint64_t> region(own.begin(), own.end());
  while (!stack.empty()) {
    const std::uint64_t key = stack.back();
    stack.pop_back();
    const int a = static_cast<int>((key >> 42) & 0x1fffff) - (1 << 20);
    const int b = static_cast<int>((key >> 21) & 0x1fffff) - (1 << 20);
    for (int da = -1; da <= 1; ++da) {
      for (int db = -1; db <= 1; ++db) {
        const std::uint64_t n = spatial::packVoxel(a + da, b + db, 0);
        const auto it = onPlane.find(n);
        if (it == onPlane.end() || it->second) continue;
        it->second = true;
        if (region.insert(n).second) stack.push_back(n);
      }
    }
  }
  for (std::uint64_t key : region) {
    const int a = static_cast<int>((key >> 42) & 0x1fffff) - (1 << 20);
    const int b = static_cast<int>((key >> 21) & 0x1fffff) - (1 << 20);
    for (int da = -1; da <= 1; ++da) {
      for (int db = -1; db <= 1; ++db) p.cells.insert(spatial::packVoxel(a + da, b + db, 0));
    }
  }
  p.info.normal = f.normal;
  p.info.d = f.d;
  p.info.min = lo;
  p.info.max = hi;
  p.info.area = static_cast<double>(own.size()) * cells.grid.cell() * cells.grid.cell();
  return p;
}

// The pane the beam o -> x passes (x more than `beyond` behind it), or -1; the first along
// the beam when several.
int paneCrossed(const std::vector<Pane>& panes, const Eigen::Vector3f& o, const Eigen::Vector3f& x,
                float beyond) {
  int best = -1;
  float bestT = 2.0f;
  for (std::size_t j = 0; j < panes.size(); ++j) {
    const Pane& p = panes[j];
    const float so = p.n.dot(o) - p.d, sx = p.n.dot(x) - p.d;
    if (so * sx >= 0 || std::abs(sx) < beyond) continue;
    const float t = so / (so - sx);
    if (t >= bestT || !p.covers(o + (x - o) * t)) continue;
    bestT = t;
    best = static_cast<int>(j);
  }
  return best;
}

// A mirror image has the mirrored orientation: the surface around the ghost point, mirrored
// across the pane, lies like the surface around its real counterpart (within 60 deg: the
// 20 cm cells of both copies mix corners and edges, so only a clear disagreement counts). Where
// either cell has no plane (an edge, a corner) the position alone decides. This keeps a
// wall's foot behind a pane from matching the floor in front of it.
bool sameOrientation(const Cells& cells, const Eigen::Vector3f& ghost, const Eigen::Vector3f& real,
                     const Eigen::Vector3f& paneNormal) {
  auto planeAt = [&](const Eigen::Vector3f& x) -> const PlaneFit* {
    const Eigen::Vector3i v = cells.grid.cellOf(x);
    const auto c = cells.grid.findCell(v.x(), v.y(), v.z());
    return c >= 0 && cells.planes[static_cast<std::size_t>(c)].valid()
               ? &cells.planes[static_cast<std::size_t>(c)]
               : nullptr;
  };
  const PlaneFit* g = planeAt(ghost);
  const PlaneFit* r = planeAt(real);
  if (g == nullptr || r == nullptr) return true;
  const Eigen::Vector3d n = paneNormal.cast<double>();
  const Eigen::Vector3d mirrored = g->normal - 2.0 * g->normal.dot(n) * n;
  return std::abs(mirrored.dot(r->normal)) >= std::cos(60.0 * M_PI / 180.0);
}

// How many origins apart the first and last of a cell's points were measured: a surface that
// stays (glass) is seen from many; a person passing is seen from a few, and the beams that
// pass where they stood later are no evidence of glass.
std::uint32_t originSpan(const Cells& cells, const std::vector<std::uint32_t>& originOf,
                         std::size_t c) {
  std::uint32_t lo = std::numeric_limits<std::uint32_t>::max(), hi = 0;
  for (const auto* i = cells.grid.cellBegin(c); i != cells.grid.cellEnd(c); ++i) {
    lo = std::min(lo, originOf[*i]);
    hi = std::max(hi, originOf[*i]);
  }
  return hi >= lo ? hi - lo : 0;
}

struct Detected {
  std::vector<Pane> panes;
};

// Panes among the candidate points (steps 1 of the header); every point's beam counts.
// `allCells` are the cells of all points (fitted): used as they are when every point is a
// candidate, instead of building the same grid again.
Result<Detected> detectPanes(const std::vector<Eigen::Vector3f>& points,
                             const std::vector<std::uint8_t>& candidate, const Cells& allCells,
                             const std::vector<Eigen::Vector3f>& origins,
                             const std::vector<std::uint32_t>& originOf,
                             const ReflectionSettings& s, const Progress& progress) {
  const bool all =
      std::all_of(candidate.begin(), candidate.end(), [](std::uint8_t c) { return c; });
  std::vector<Eigen::Vector3f> surface;
  std::vector<std::uint32_t> surfaceOrigin;
  std::optional<Cells> own;
  if (!all) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!candidate[i]) continue;
      surface.push_back(points[i]);
      surfaceOrigin.push_back(originOf[i]);
    }
    own.emplace(surface, s.glassCell);
    fitCells(*own, s.threads);
  }
  const Cells& cells = all ? allCells : *own;
  const std::vector<std::uint32_t>& cellOrigin = all ? originOf : surfaceOrigin;
  if (progress.cancelled()) return Error::cancelled();
  const BeamCounts beams = countBeams(cells, points, origins, originOf, s);
  Detected out;
  std::vector<bool> glass(cells.grid.cellCount(), false);
  for (std::size_t c = 0; c < glass.size(); ++c) {
    const bool passed = beams.through[c] >= static_cast<std::uint32_t>(s.minThrough) &&
                        beams.through[c] >= s.minThroughShare * static_cast<float>(beams.ends[c]);
    if (!passed) continue;
    glass[c] = originSpan(cells, cellOrigin, c) >= s.minOriginSpan;
  }
  for (const auto& pc : mergeCoplanar(cells, glassComponents(cells, glass))) {
    if (!pc.plane.valid()) continue;
    Pane p = makePane(cells, pc);
    if (p.info.area >= s.minPaneArea) out.panes.push_back(std::move(p));
  }
  if (progress.cancelled()) return Error::cancelled();
  return out;
}

// Step 2: the pane each beam passed, and whether the point is a mirror image.
void classify(const std::vector<Eigen::Vector3f>& points,
              const std::vector<Eigen::Vector3f>& origins,
              const std::vector<std::uint32_t>& originOf, const std::vector<Pane>& panes,
              const Cells& orientation, const ReflectionSettings& s, ReflectionResult& out) {
  parallelFor(
      points.size() / 4096 + 1,
      [&](std::size_t block) {
        const std::size_t end = std::min(points.size(), (block + 1) * 4096);
        for (std::size_t i = block * 4096; i < end; ++i) {
          out.pane[i] = paneCrossed(panes, origins[originOf[i]], points[i], s.beyond);
        }
      },
      s.threads);
  std::vector<Eigen::Vector3f> direct;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (out.pane[i] < 0) direct.push_back(points[i]);
  }
  const PointGrid seen(direct, s.mirrorTolerance);
  parallelFor(
      points.size() / 4096 + 1,
      [&](std::size_t block) {
        const std::size_t end = std::min(points.size(), (block + 1) * 4096);
        for (std::size_t i = block * 4096; i < end; ++i) {
          out.reflection[i] = 0;
          if (out.pane[i] < 0) continue;
          const Pane& p = panes[static_cast<std::size_t>(out.pane[i])];
          const Eigen::Vector3f mirrored = points[i] - 2.0f * (p.n.dot(points[i]) - p.d) * p.n;
          // Where other beams saw the same spot directly, the point is real (a floor that goes
          // on behind a pane-like surface, the next room), whatever its mirror image matches.
          out.reflection[i] = !seen.anyWithin(points[i], s.mirrorTolerance) &&
                              seen.anyWithin(mirrored, s.mirrorTolerance) &&
                              sameOrientation(orientation, points[i], mirrored, p.n);
        }
      },
      s.threads);
}

// How many sampled beams passed each brief spot (see markMoving).
std::vector<unsigned> passesOfSampledBeams(const std::vector<Eigen::Vector3f>& points,
                                           const std::vector<Eigen::Vector3f>& origins,
                                           const std::vector<std::uint32_t>& originOf,
                                           const PointGrid& fine,
                                           const std::vector<std::uint32_t>& span,
                                           const Cells& coarse, const ReflectionSettings& s) {
  const std::size_t stride =
      std::max<std::size_t>(1, points.size() / std::max<std::size_t>(1, s.sampledBeams));
  const int workers = std::max(1, s.threads);
  std::vector<std::vector<std::uint16_t>> passes(static_cast<std::size_t>(workers),
                                                 std::vector<std::uint16_t>(fine.cellCount(), 0));
  const float inverse = 1.0f / s.movingCell;
  const double grazing = std::sin(30.0 * M_PI / 180.0);
  parallelFor(
      static_cast<std::size_t>(workers),
      [&](std::size_t w) {
        for (std::size_t i = w * stride; i < points.size();
             i += stride * static_cast<std::size_t>(workers)) {
          const Eigen::Vector3f& p = points[i];
          const Eigen::Vector3f& o = origins[originOf[i]];
          const float length = (p - o).norm();
          if (length <= 2 * s.movingBeyond) continue;
          const Eigen::Vector3f dir = (p - o) / length;
          spatial::walkVoxels(o, p - dir * s.movingBeyond, inverse, [&](const Eigen::Vector3i& v) {
            const auto c = fine.findCell(v.x(), v.y(), v.z());
            if (c < 0 || span[static_cast<std::size_t>(c)] >= s.minOriginSpan) return;
            const Eigen::Vector3i k = coarse.grid.cellOf(fine.point(*fine.cellBegin(c)));
            const auto cc = coarse.grid.findCell(k.x(), k.y(), k.z());
            if (cc >= 0 && coarse.planes[static_cast<std::size_t>(cc)].valid() &&
                std::abs(coarse.planes[static_cast<std::size_t>(cc)].normal.dot(
                    dir.cast<double>())) < grazing) {
              return;
            }
            auto& n = passes[w][static_cast<std::size_t>(c)];
            if (n < 65535) ++n;
          });
        }
      },
      workers);
  std::vector<unsigned> total(fine.cellCount(), 0);
  for (std::size_t c = 0; c < fine.cellCount(); ++c) {
    for (const auto& part : passes) total[c] += part[c];
  }
  return total;
}

// How many beams of the sweeps around the time a brief spot was seen passed it, or 0 when no
// more passed it than ended on it (a surface seen again and again stays). The sweep images
// hold every beam, where the registered cloud kept one point per voxel, so the beams that
// reached the wall behind where a person stood are all there. A beam tells something when it
// passes within sweepLateral of the spot's centre and meets its surface at more than 30 deg
// (a beam skimming a floor ends far beyond a floor spot beside it); it passed when it ended
// more than movingBeyond further on, ended on the spot within movingBeyond of it.
std::vector<unsigned> passesSeenInImages(const PointGrid& fine,
                                         const std::vector<std::size_t>& solidIndex,
                                         const std::vector<std::uint32_t>& originOf,
                                         const std::vector<std::uint32_t>& span,
                                         const Cells& coarse, const SweepImages& images,
                                         const ReflectionSettings& s) {
  std::vector<unsigned> total(fine.cellCount(), 0);
  const double grazing = std::sin(30.0 * M_PI / 180.0);
  const std::size_t sweeps = images.sweepCount();
  const std::size_t w = s.sweepWindow, step = std::max<std::uint32_t>(1, s.sweepStride);
  parallelFor(
      fine.cellCount() / 1024 + 1,
      [&](std::size_t block) {
        const std::size_t end = std::min(fine.cellCount(), (block + 1) * 1024);
        for (std::size_t c = block * 1024; c < end; ++c) {
          if (span[c] >= s.minOriginSpan) continue;
          Eigen::Vector3f centre = Eigen::Vector3f::Zero();
          std::size_t first = std::numeric_limits<std::size_t>::max(), last = 0;
          for (const auto* i = fine.cellBegin(c); i != fine.cellEnd(c); ++i) {
            centre += fine.point(*i);
            first = std::min<std::size_t>(first, originOf[solidIndex[*i]]);
            last = std::max<std::size_t>(last, originOf[solidIndex[*i]]);
          }
          centre /= static_cast<float>(fine.cellEnd(c) - fine.cellBegin(c));
          const Eigen::Vector3i k = coarse.grid.cellOf(centre);
          const auto cc = coarse.grid.findCell(k.x(), k.y(), k.z());
          const PlaneFit* plane = cc >= 0 && coarse.planes[static_cast<std::size_t>(cc)].valid()
                                      ? &coarse.planes[static_cast<std::size_t>(cc)]
                                      : nullptr;
          unsigned passes = 0, ends = 0;
          auto look = [&](std::size_t sweep) {
            const auto b = images.beamNear(sweep, centre, s.sweepLateral);
            if (!b || b->lateral > s.sweepLateral) return;
            if (plane != nullptr &&
                std::abs(plane->normal.dot(b->direction.cast<double>())) < grazing) {
              return;
            }
            if (b->range > b->distance + s.movingBeyond) {
              ++passes;
            } else if (b->range >= b->distance - s.movingBeyond) {
              ++ends;
            }
          };
          // The sweeps of its sightings (at most 2 windows' worth), then `w` before and after;
          // first every sweepScreen-th of them: a spot none of those passed stays.
          auto window = [&](std::size_t every) {
            for (std::size_t j = first; j <= last && j < first + 2 * w; j += every) look(j);
            for (std::size_t d = 1; d <= w; d += every) {
              if (last + d < sweeps) look(last + d);
              if (first >= d) look(first - d);
            }
          };
          if (s.sweepScreen > step) {
            window(s.sweepScreen);
            if (passes == 0) continue;
            passes = ends = 0;
          }
          window(step);
          if (static_cast<float>(passes) >= s.sweepEndsRatio * static_cast<float>(ends)) {
            total[c] = passes;
          }
        }
      },
      s.threads);
  return total;
}

// Step 3: points on a spot that sampled beams later passed through. The spot is a 5 cm cell
// holding points (not a reflection) seen from fewer than minOriginSpan origins; a pass is a
// beam through it that ends more than `beyond` further on and meets the spot's surface at
// more than 30 deg (a beam skimming a floor passes the floor's cells without meaning that
// the floor moved; at 30 deg it crosses a 5 cm spot within the last `beyond` of its way).
// A person's trace is such a spot: once they have walked on, beams reach the walls behind
// where they stood. The panes' own returns are not candidates (beams pass glass).
void markMoving(const std::vector<Eigen::Vector3f>& points,
                const std::vector<Eigen::Vector3f>& origins,
                const std::vector<std::uint32_t>& originOf, const Cells& coarse,
                const std::vector<Pane>& panes, const SweepImages* images,
                const ReflectionSettings& s, ReflectionResult& out) {
  auto onPane = [&](const Eigen::Vector3f& x) {
    for (const Pane& p : panes) {
      if (std::abs(p.n.dot(x) - p.d) < s.beyond && p.covers(x)) return true;
    }
    return false;
  };
  std::vector<Eigen::Vector3f> solid;
  std::vector<std::size_t> solidIndex;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (out.reflection[i] || onPane(points[i])) continue;
    solid.push_back(points[i]);
    solidIndex.push_back(i);
  }
  const PointGrid fine(solid, s.movingCell);
  // How many origins saw each spot. Not the span of their indices: a person who walks the
  // same way twice (back and forth, a loop) is seen on a spot at two far-apart times, each
  // time from a few origins only.
  std::vector<std::uint32_t> span(fine.cellCount());
  parallelFor(
      fine.cellCount() / 4096 + 1,
      [&](std::size_t block) {
        std::vector<std::uint32_t> seenFrom;
        const std::size_t end = std::min(fine.cellCount(), (block + 1) * 4096);
        for (std::size_t c = block * 4096; c < end; ++c) {
          seenFrom.clear();
          for (const auto* i = fine.cellBegin(c); i != fine.cellEnd(c); ++i) {
            seenFrom.push_back(originOf[solidIndex[*i]]);
          }
          std::sort(seenFrom.begin(), seenFrom.end());
          span[c] = static_cast<std::uint32_t>(std::unique(seenFrom.begin(), seenFrom.end()) -
                                               seenFrom.begin());
        }
      },
      s.threads);
  const bool withImages = images != nullptr && images->sweepCount() == origins.size();
  std::vector<unsigned> total =
      withImages
          ? passesSeenInImages(fine, solidIndex, originOf, span, coarse, *images, s)
          : passesOfSampledBeams(points, origins, originOf, fine, span, coarse, s);
  // A spot that enough sampled beams passed moved; so did a brief spot beside it (its
  // 26 neighbours) that at least one sampled beam passed: the sample confirms a person's
  // trace in places, the trace's rim is passed by fewer of the sampled beams.
  std::vector<bool> moved(fine.cellCount(), false);
  for (std::size_t c = 0; c < fine.cellCount(); ++c) {
    if (total[c] < static_cast<unsigned>(withImages ? s.sweepPasses : s.minThrough)) continue;
    moved[c] = true;
    const Eigen::Vector3i v = fine.cellOf(fine.point(*fine.cellBegin(c)));
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto n = fine.findCell(v.x() + dx, v.y() + dy, v.z() + dz);
          if (n >= 0 && total[static_cast<std::size_t>(n)] > 0)
            moved[static_cast<std::size_t>(n)] = true;
        }
      }
    }
  }
  for (std::size_t c = 0; c < fine.cellCount(); ++c) {
    if (!moved[c]) continue;
    for (const auto* i = fine.cellBegin(c); i != fine.cellEnd(c); ++i) {
      out.moving[solidIndex[*i]] = 1;
    }
  }
}

// Removes the panes behind which less than `share` of the points are mirror images; true
// when any was removed.
bool dropPoorMirrors(std::vector<Pane>& panes, const ReflectionResult& r, float share) {
  std::vector<std::size_t> behind(panes.size(), 0), mirrored(panes.size(), 0);
  for (std::size_t i = 0; i < r.pane.size(); ++i) {
    if (r.pane[i] < 0) continue;
    ++behind[static_cast<std::size_t>(r.pane[i])];
    mirrored[static_cast<std::size_t>(r.pane[i])] += r.reflection[i];
  }
  std::vector<Pane> kept;
  for (std::size_t j = 0; j < panes.size(); ++j) {
    if (behind[j] > 0 && static_cast<float>(mirrored[j]) >= share * static_cast<float>(behind[j])) {
      kept.push_back(std::move(panes[j]));
    }
  }
  const bool changed = kept.size() != panes.size();
  panes = std::move(kept);
  return changed;
}

// The counts per pane and in all; each pane's normal turned to the side it was seen from.
void summarise(const std::vector<Eigen::Vector3f>& points,
               const std::vector<Eigen::Vector3f>& origins,
               const std::vector<std::uint32_t>& originOf, std::vector<Pane>& panes,
               ReflectionResult& out) {
  std::vector<double> side(panes.size(), 0.0);
  out.reflections = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (out.pane[i] < 0) continue;
    const auto j = static_cast<std::size_t>(out.pane[i]);
    auto& info = panes[j].info;
    ++info.seenThrough;
    info.reflections += out.reflection[i];
    out.reflections += out.reflection[i];
    side[j] += panes[j].n.dot(origins[originOf[i]]) - panes[j].d;
  }
  out.panes.clear();
  for (std::size_t j = 0; j < panes.size(); ++j) {
    if (side[j] < 0) {
      panes[j].info.normal = -panes[j].info.normal;
      panes[j].info.d = -panes[j].info.d;
    }
    out.panes.push_back(panes[j].info);
  }
}

}  // namespace

Status ReflectionSettings::validate() const {
  if (!(glassCell > 0) || !(beyond > 0) || !(mirrorTolerance > 0) || !(movingCell > 0) ||
      !(movingBeyond > 0)) {
    return Error::invalid(
        "the reflection filter's cell, beyond and mirror tolerance must be > 0 m");
  }
  if (sampledBeams < 1 || minThrough < 1 || !(minThroughShare > 0) ||
      !(minMirrorShare >= 0 && minMirrorShare <= 1)) {
    return Error::invalid(
        "the reflection filter needs >= 1 sampled beam and through count "
        "and a mirror share in [0, 1]");
  }
  if (!(minPaneArea > 0)) return Error::invalid("the reflection filter's pane area must be > 0");
  if (!(sweepLateral > 0) || sweepStride < 1 || sweepPasses < 1 || !(sweepEndsRatio >= 0)) {
    return Error::invalid(
        "the reflection filter's sweep test needs a lateral distance > 0 m, a stride and "
        "passes >= 1 and an ends ratio >= 0");
  }
  return Status::success();
}

Result<ReflectionResult> findReflections(const std::vector<Eigen::Vector3f>& points,
                                         const std::vector<Eigen::Vector3f>& origins,
                                         const std::vector<std::uint32_t>& originOf,
                                         const ReflectionSettings& s, const Progress& progress,
                                         const SweepImages* images) {
  TRAVERSE_TRY(s.validate());
  if (originOf.size() != points.size()) {
    return Error::invalid("the reflection filter needs one origin index per point");
  }
  for (auto o : originOf) {
    if (o >= origins.size()) return Error::invalid("a point's origin index is out of range");
  }
  ReflectionResult out;
  out.reflection.assign(points.size(), 0);
  out.moving.assign(points.size(), 0);
  out.pane.assign(points.size(), -1);
  if (points.empty()) return out;

  progress.report(0.0, "finding glass");
  // Round 1 finds the panes among all points. Its reflections form surfaces of their own (a
  // mirrored room has walls that further ghost beams pass), so round 2 looks for glass only
  // among the points round 1 kept, while every point's beam still counts.
  std::vector<std::uint8_t> candidate(points.size(), 1);
  std::vector<Pane> panes;
  Cells orientation(points, s.glassCell);  // every point's cell plane, for sameOrientation
  fitCells(orientation, s.threads);
  for (int round = 0; round < 2; ++round) {
    auto found = detectPanes(points, candidate, orientation, origins, originOf, s, progress);
    if (!found) return found.error();
    panes = std::move(found->panes);
    if (panes.empty()) break;
    progress.report(0.25 + 0.4 * round, "mirror test");
    classify(points, origins, originOf, panes, orientation, s, out);
    if (progress.cancelled()) return Error::cancelled();
    // A mirror shows a copy of the scene: most of what lies behind it matches what is seen
    // directly. A surface that beams pass but whose far side is no such copy (a person's
    // trace, the next room through an opening) is not a mirror: its points stay.
    if (dropPoorMirrors(panes, out, s.minMirrorShare)) {
      if (panes.empty()) break;
      classify(points, origins, originOf, panes, orientation, s, out);
    }
    for (std::size_t i = 0; i < points.size(); ++i) candidate[i] = out.reflection[i] ? 0 : 1;
  }
  if (panes.empty()) {
    std::fill(out.reflection.begin(), out.reflection.end(), 0);
    std::fill(out.pane.begin(), out.pane.end(), -1);
  }
  summarise(points, origins, originOf, panes, out);
  if (s.moving) {
    progress.report(0.9, "moving objects");
    markMoving(points, origins, originOf, orientation, panes, images, s, out);
  }
  out.movingPoints = static_cast<std::size_t>(std::count(out.moving.begin(), out.moving.end(), 1));
  progress.report(1.0, "mirror test");
  return out;
}

}  // namespace traverse::filters
