#include "segment/Planes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "core/Parallel.hpp"
#include "segment/internal/PlanePieces.hpp"
#include "spatial/PlaneFit.hpp"
#include "spatial/PointGrid.hpp"

namespace traverse::segment {
namespace {

using internal::PlaneBasis;
using spatial::PlaneFit;
using spatial::PlaneMoments;
using spatial::PointGrid;
using Points = std::vector<Eigen::Vector3f>;
using Indices = std::vector<std::uint32_t>;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Horizontal planes point up; others get their largest component positive (see the header).
void orient(PlaneFit& f) {
  Eigen::Index axis = 0;
  f.normal.cwiseAbs().maxCoeff(&axis);
  if (f.normal[axis] < 0) {
    f.normal = -f.normal;
    f.d = -f.d;
  }
}

PlaneFit fitIndices(const Points& points, const Indices& idx) {
  PlaneMoments m;
  for (const std::uint32_t i : idx) m.add(points[i]);
  PlaneFit f = m.fit();
  if (f.valid()) orient(f);
  return f;
}

// The points' noise from their absolute distances: 1.4826 x the median (the standard
// deviation of Gaussian noise), which a pane or clutter 10 cm off a minority of the points
// hardly moves, unlike the rms; and unlike an rms inside a band it is not truncated.
double robustSigma(std::vector<double>& absDist) {
  const auto mid = absDist.begin() + std::ptrdiff_t(absDist.size() / 2);
  std::nth_element(absDist.begin(), mid, absDist.end());
  return 1.4826 * *mid;
}

// A candidate plane: its fit and points, before the split into pieces.
struct Candidate {
  PlaneFit fit;
  Indices points;
  double band = 0.0;  // [m] of the last refit: its points lie this close to the plane
};

class Extractor {
 public:
  Extractor(const Points& points, const PlaneSettings& s)
      : points_(points), s_(s), grid_(points, static_cast<float>(s.seedCell)) {}

  Result<std::vector<Candidate>> candidates(const Progress& progress) {
    fitCells();
    progress.report(0.2, "seed cells");
    std::vector<Candidate> out;
    const std::vector<std::size_t> order = seedOrder();
    for (std::size_t k = 0; k < order.size(); ++k) {
      if (progress.cancelled()) return Error::cancelled();
      roughTurn_ = roughTurn_ || rough_[order[k]];
      if (used_[order[k]]) continue;
      Candidate c = grow(cells_[order[k]]);
      used_[order[k]] = 1;
      if (c.fit.valid() && c.points.size() >= s_.minCellPoints) out.push_back(std::move(c));
      if (k % 64 == 0) progress.report(0.2 + 0.6 * double(k) / double(order.size()), "planes");
    }
    return out;
  }

 private:
  void fitCells() {
    cells_.assign(grid_.cellCount(), {});
    flat_.assign(grid_.cellCount(), 0);
    rough_.assign(grid_.cellCount(), 0);
    used_.assign(grid_.cellCount(), 0);
    parallelFor(
        grid_.cellCount(),
        [&](std::size_t c) {
          if (std::size_t(grid_.cellEnd(c) - grid_.cellBegin(c)) < s_.minCellPoints) return;
          PlaneMoments m;
          for (const std::uint32_t* i = grid_.cellBegin(c); i != grid_.cellEnd(c); ++i) {
            m.add(points_[*i]);
          }
          PlaneFit f = m.fit();
          if (!f.valid() || !f.planar() || f.rms() > s_.threshold / 3) return;
          orient(f);
          cells_[c] = f;
          flat_[c] = 1;
        },
        s_.threads);
  }

  // The hypotheses and the cells a plane may take: flat cells no rougher than seedRmsFactor x
  // the cloud's noise (the median flat cell's rms), so that a cell holding a wall's face and
  // a pane behind it neither seeds nor tilts a plane between them; most points first, then
  // lowest rms, then cell order. Then, once those are used, the rougher flat cells whose
  // roughness is noise, not layers (see `blurred`): a surface seen only from far or blurred
  // by the registration (a corridor's end wall seen down its length) is still a plane.
  std::vector<std::size_t> seedOrder() {
    std::vector<double> rms;
    for (std::size_t c = 0; c < cells_.size(); ++c) {
      if (flat_[c]) rms.push_back(cells_[c].rms());
    }
    if (rms.empty()) return {};
    std::nth_element(rms.begin(), rms.begin() + std::ptrdiff_t(rms.size() / 2), rms.end());
    noise_ = rms[rms.size() / 2];
    const double limit = std::max(s_.seedRmsFactor * noise_, s_.minBand / s_.bandSigmas);
    parallelFor(
        cells_.size(),
        [&](std::size_t c) {
          if (!flat_[c] || cells_[c].rms() <= limit) return;
          rough_[c] = s_.blurredSeeds && blurred(c, limit);
          flat_[c] = rough_[c];
        },
        s_.threads);
    std::vector<std::size_t> order;
    for (std::size_t c = 0; c < cells_.size(); ++c) {
      if (flat_[c]) order.push_back(c);
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      if (rough_[a] != rough_[b]) return rough_[a] < rough_[b];
      if (cells_[a].count != cells_[b].count) return cells_[a].count > cells_[b].count;
      return cells_[a].rms() < cells_[b].rms();
    });
    return order;
  }

  // A rough cell's points spread about its plane like noise: an rms at most twice the seeds'
  // limit (a blur of the cloud's own order; a noise-free cloud's rough cells hold two
  // surfaces, centimetres apart against its sub-millimetre noise) and at most 1.5 x their
  // robust sigma (Gaussian noise: 1.0). A second layer (a pane 9.5 cm behind a face holding
  // 5 % of the points: rms 2.2 cm against a robust sigma of the face's 0.6 cm, 3.6 x) is not.
  bool blurred(std::size_t c, double limit) const {
    if (cells_[c].rms() > 2 * limit) return false;
    std::vector<double> dist;
    for (const std::uint32_t* i = grid_.cellBegin(c); i != grid_.cellEnd(c); ++i) {
      dist.push_back(std::abs(cells_[c].distance(points_[*i].cast<double>())));
    }
    return cells_[c].rms() <= 1.5 * robustSigma(dist);
  }

  // A rough cell takes part once the seeds have come to the rough cells.
  bool open(std::size_t k) const { return flat_[k] && !used_[k] && (!rough_[k] || roughTurn_); }

  // The consensus of a hypothesis, refitted with a narrowing band; marks the cells it took.
  Candidate grow(const PlaneFit& seed) {
    const double cosAngle = std::cos(s_.angleDeg * kDeg);
    Candidate c{seed, {}};
    c.band = std::clamp(s_.bandSigmas * std::max(seed.rms(), noise_), s_.minBand, s_.threshold);
    std::vector<double> dist;
    for (int pass = 0; pass < 3; ++pass) {
      // Cells join within `threshold`; the noise comes from the cells on the plane (centroid
      // within the last band): the other face of a 10 cm wall or a pane behind a wall joins
      // but neither widens the band nor pulls the fit.
      Indices near;
      dist.clear();
      for (std::size_t k = 0; k < cells_.size(); ++k) {
        if (!open(k)) continue;
        if (std::abs(cells_[k].normal.dot(c.fit.normal)) < cosAngle) continue;
        const double e = std::abs(c.fit.distance(cells_[k].centroid));
        if (e > s_.threshold) continue;
        for (const std::uint32_t* i = grid_.cellBegin(k); i != grid_.cellEnd(k); ++i) {
          const double ei = std::abs(c.fit.distance(points_[*i].cast<double>()));
          if (ei > s_.threshold) continue;
          near.push_back(*i);
          if (e <= c.band) dist.push_back(ei);
        }
      }
      if (dist.size() < 3) break;
      c.band = std::clamp(s_.bandSigmas * robustSigma(dist), s_.minBand, s_.threshold);
      c.points.clear();
      for (const std::uint32_t i : near) {
        if (std::abs(c.fit.distance(points_[i].cast<double>())) <= c.band) c.points.push_back(i);
      }
      const PlaneFit refit = fitIndices(points_, c.points);
      if (!refit.valid()) break;
      c.fit = refit;
    }
    // A cell is used up when it lies on the plane; a pane behind a wall's face stays free.
    for (std::size_t k = 0; k < cells_.size(); ++k) {
      if (open(k) && std::abs(cells_[k].normal.dot(c.fit.normal)) >= cosAngle &&
          std::abs(c.fit.distance(cells_[k].centroid)) <= c.band) {
        used_[k] = 1;
      }
    }
    std::sort(c.points.begin(), c.points.end());
    return c;
  }

  const Points& points_;
  const PlaneSettings& s_;
  PointGrid grid_;
  std::vector<PlaneFit> cells_;
  std::vector<std::uint8_t> flat_, rough_, used_;
  bool roughTurn_ = false;  // the seeds have come to the rough cells
  double noise_ = 0.0;  // [m] the median flat cell's rms
};

// Same plane: normals within mergeAngleDeg and each centroid within the wider of the two
// refit bands of the other (a ghost lies within the noise; a window pane 10 cm behind the
// wall's face is a surface of its own).
bool coplanar(const Candidate& a, const Candidate& b, const PlaneSettings& s) {
  const double band = std::max(a.band, b.band);
  return std::abs(a.fit.normal.dot(b.fit.normal)) >= std::cos(s.mergeAngleDeg * kDeg) &&
         std::abs(a.fit.distance(b.fit.centroid)) <= band &&
         std::abs(b.fit.distance(a.fit.centroid)) <= band;
}

void mergeCoplanar(const Points& points, std::vector<Candidate>& cands, const PlaneSettings& s) {
  for (std::size_t a = 0; a < cands.size(); ++a) {
    for (std::size_t b = a + 1; b < cands.size();) {
      if (!coplanar(cands[a], cands[b], s)) {
        ++b;
        continue;
      }
      auto& pa = cands[a].points;
      pa.insert(pa.end(), cands[b].points.begin(), cands[b].points.end());
      std::sort(pa.begin(), pa.end());
      cands[a].fit = fitIndices(points, pa);
      cands[a].band = std::max(cands[a].band, cands[b].band);
      cands.erase(cands.begin() + static_cast<std::ptrdiff_t>(b));
      b = a + 1;  // the refit may now take an earlier-skipped one
    }
  }
}

// A piece kept as a plane, with the candidate it was split from.
struct Kept {
  internal::Piece piece;
  std::size_t candidate = 0;
  PlaneFit fit;  // of the piece's own points, before fillGaps
};

// Points in no piece (rough cells: edges, corners, a cell with two surfaces) join the kept
// piece whose candidate's band they lie in and whose occupied in-plane cell they fall in; the
// nearest plane wins (ties: the first). Per point on `threads` workers: deterministic.
void fillGaps(const Points& points, const std::vector<Candidate>& cands, std::vector<Kept>& kept,
              const PlaneSettings& s) {
  std::vector<PlaneBasis> bases;
  bases.reserve(cands.size());
  for (const auto& c : cands) bases.emplace_back(c.fit.normal, c.fit.centroid);
  std::vector<std::unordered_map<std::uint64_t, std::uint32_t>> pieceOf(cands.size());
  std::vector<std::uint8_t> taken(points.size(), 0);
  for (std::uint32_t k = 0; k < kept.size(); ++k) {
    const PlaneBasis& b = bases[kept[k].candidate];
    for (const std::uint32_t i : kept[k].piece.points) {
      taken[i] = 1;
      pieceOf[kept[k].candidate]
             [internal::planeCellKey(b.project(points[i].cast<double>()), s.occupancyCell)] = k;
    }
  }
  std::vector<std::int32_t> to(points.size(), -1);
  parallelFor(
      points.size(),
      [&](std::size_t i) {
        if (taken[i]) return;
        const Eigen::Vector3d p = points[i].cast<double>();
        double best = 1e300;
        for (std::size_t c = 0; c < cands.size(); ++c) {
          const double e = std::abs(cands[c].fit.distance(p));
          if (e > cands[c].band || e >= best || pieceOf[c].empty()) continue;
          const auto it =
              pieceOf[c].find(internal::planeCellKey(bases[c].project(p), s.occupancyCell));
          if (it == pieceOf[c].end()) continue;
          best = e;
          to[i] = static_cast<std::int32_t>(it->second);
        }
      },
      s.threads);
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (to[i] >= 0) kept[to[i]].piece.points.push_back(i);
  }
}

// A piece as a plane: `f`, its refit on its own points (not on the points fillGaps added: at
// a narrow pillar face those are mostly the next face's corner strip, all on one side, and
// pulled the plane 1-1.5 cm off with 1.5 cm noise), its rms over all its points, extents and
// outline (the split's cell outline, lifted from the candidate's basis `split` onto f).
Plane describe(const Points& points, const internal::Piece& piece, const PlaneFit& f,
               const PlaneBasis& split, const PlaneSettings& s) {
  Plane p;
  p.normal = f.normal;
  p.d = f.d;
  p.centroid = f.centroid;
  p.inliers = piece.points.size();
  double sum2 = 0;
  for (const std::uint32_t i : piece.points) {
    sum2 += f.distance(points[i].cast<double>()) * f.distance(points[i].cast<double>());
  }
  p.rms = std::sqrt(sum2 / double(std::max<std::size_t>(piece.points.size(), 1)));
  p.area = double(piece.cells) * s.occupancyCell * s.occupancyCell;
  const PlaneBasis basis(f.normal, f.centroid);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (const std::uint32_t i : piece.points) {
    const Eigen::Vector2d q = basis.project(points[i].cast<double>());
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  p.width = hi.x() - lo.x();
  p.height = hi.y() - lo.y();
  for (const auto& q : piece.outline) {
    const Eigen::Vector3d x = split.lift(q);
    p.hull.emplace_back(x - f.normal * f.distance(x));
  }
  return p;
}

// Floor and ceiling levels from the large horizontal planes, then every plane's class.
void classify(std::vector<Plane>& planes, const PlaneSettings& s, double medianZ) {
  const double sinH = std::sin(s.horizontalDeg * kDeg);
  const auto horizontal = [&](const Plane& p) {
    return std::abs(p.normal.z()) > std::cos(s.horizontalDeg * kDeg);
  };
  double largest = 0;
  for (const auto& p : planes) {
    if (horizontal(p)) largest = std::max(largest, p.area);
  }
  double lowest = 1e300, highest = -1e300;
  for (const auto& p : planes) {
    if (!horizontal(p) || p.area < 0.1 * largest) continue;
    lowest = std::min(lowest, p.centroid.z());
    highest = std::max(highest, p.centroid.z());
  }
  // One level only: below the cloud's median height it is the floor, above it the ceiling.
  const bool hasFloor = lowest < 1e299 && (lowest < highest || lowest <= medianZ);
  const bool hasCeiling = highest > -1e299 && (lowest < highest || highest > medianZ);
  const double minHeight = hasFloor && hasCeiling && highest - lowest > s.threshold
                               ? s.minWallHeightShare * (highest - lowest)
                               : s.minWallHeight;
  for (auto& p : planes) {
    if (horizontal(p)) {
      const double z = p.centroid.z();
      p.planeClass = hasFloor && std::abs(z - lowest) <= s.threshold      ? PlaneClass::Floor
                     : hasCeiling && std::abs(z - highest) <= s.threshold ? PlaneClass::Ceiling
                                                                          : PlaneClass::Other;
    } else if (std::abs(p.normal.z()) < sinH && p.height >= minHeight) {
      p.planeClass = p.width < s.pillarMaxWidth ? PlaneClass::Pillar : PlaneClass::Wall;
    } else {
      p.planeClass = PlaneClass::Other;
    }
  }
}

double medianHeight(const Points& points) {
  std::vector<float> z(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) z[i] = points[i].z();
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
  return z[z.size() / 2];
}

}  // namespace

const char* planeClassName(PlaneClass c) {
  switch (c) {
    case PlaneClass::Floor:
      return "floor";
    case PlaneClass::Ceiling:
      return "ceiling";
    case PlaneClass::Wall:
      return "wall";
    case PlaneClass::Pillar:
      return "pillar";
    case PlaneClass::Other:
      break;
  }
  return "other";
}

Status PlaneSettings::validate() const {
  if (!(threshold > 0) || !(seedCell > 0) || !(occupancyCell > 0) || !(minBand > 0) ||
      !(bandSigmas > 0) || !(pillarMaxWidth > 0) || !(minWallHeight > 0)) {
    return Error::invalid("the plane threshold, cells, bands and widths must be > 0");
  }
  if (!(minArea >= 0)) return Error::invalid("the planes' least area must be >= 0 m2");
  if (!(angleDeg > 0 && angleDeg < 90) || !(mergeAngleDeg > 0 && mergeAngleDeg < 90) ||
      !(horizontalDeg > 0 && horizontalDeg < 45)) {
    return Error::invalid("the plane angles must lie in (0, 90) deg (horizontal: (0, 45))");
  }
  if (!(seedRmsFactor >= 1)) return Error::invalid("the seed cells' rms factor must be >= 1");
  if (minCellPoints < 3 || threads < 1 || !(minWallHeightShare > 0 && minWallHeightShare <= 1)) {
    return Error::invalid("planes need >= 3 points a cell, >= 1 thread and a share in (0, 1]");
  }
  return Status::success();
}

Result<PlaneResult> extractPlanes(const Points& points, const PlaneSettings& settings,
                                  const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  if (points.empty()) return Error::invalid("the cloud has no points to find planes in");
  Extractor extractor(points, settings);
  auto cands = extractor.candidates(progress);
  if (!cands) return cands.error();
  mergeCoplanar(points, *cands, settings);
  progress.report(0.85, "pieces");
  std::vector<Kept> kept;
  for (std::size_t c = 0; c < cands->size(); ++c) {
    const PlaneBasis basis((*cands)[c].fit.normal, (*cands)[c].fit.centroid);
    for (auto& piece :
         internal::splitPieces(points, (*cands)[c].points, basis, settings.occupancyCell)) {
      const double area = double(piece.cells) * settings.occupancyCell * settings.occupancyCell;
      if (area >= settings.minArea && piece.points.size() >= 3)
        kept.push_back({piece, c, fitIndices(points, piece.points)});
    }
  }
  if (progress.cancelled()) return Error::cancelled();
  fillGaps(points, *cands, kept, settings);
  std::vector<std::pair<Plane, Indices>> pieces;
  for (auto& k : kept) {
    std::sort(k.piece.points.begin(), k.piece.points.end());
    const PlaneBasis basis((*cands)[k.candidate].fit.normal, (*cands)[k.candidate].fit.centroid);
    Plane p = describe(points, k.piece, k.fit, basis, settings);
    pieces.emplace_back(std::move(p), std::move(k.piece.points));
  }
  if (progress.cancelled()) return Error::cancelled();
  PlaneResult r;
  for (const auto& [p, idx] : pieces) r.planes.push_back(p);
  classify(r.planes, settings, medianHeight(points));
  std::vector<std::size_t> order(pieces.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (r.planes[a].planeClass != r.planes[b].planeClass) {
      return r.planes[a].planeClass < r.planes[b].planeClass;
    }
    return r.planes[a].area > r.planes[b].area;
  });
  std::vector<Plane> sorted;
  r.planeId.assign(points.size(), -1);
  for (const std::size_t k : order) {
    sorted.push_back(r.planes[k]);
    sorted.back().id = static_cast<int>(sorted.size() - 1);
    for (const std::uint32_t i : pieces[k].second) r.planeId[i] = sorted.back().id;
    r.assigned += pieces[k].second.size();
  }
  r.planes = std::move(sorted);
  progress.report(1.0, "planes");
  return r;
}

}  // namespace traverse::segment
