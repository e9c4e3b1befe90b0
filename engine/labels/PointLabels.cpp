#include "labels/PointLabels.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>

#include "core/Parallel.hpp"
#include "spatial/PointGrid.hpp"
#include "spatial/VoxelKey.hpp"

namespace traverse::labels {
namespace {

using segment::Plane;
using Points = std::vector<Eigen::Vector3f>;

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kNone = std::numeric_limits<double>::infinity();

bool horizontal(const Plane& p, const LabelSettings& s) {
  return std::abs(p.normal.z()) > std::cos(s.planes.horizontalDeg * kDeg);
}

bool vertical(const Plane& p, const LabelSettings& s) {
  return std::abs(p.normal.z()) < std::sin(s.planes.horizontalDeg * kDeg);
}

// The level surfaces' heights per xy column: cell key -> (plane, mean z of its points there).
using Columns = std::unordered_map<std::uint64_t, std::vector<std::pair<int, double>>>;

Columns levelColumns(const Points& points, const segment::PlaneResult& planes,
                     const std::vector<std::uint8_t>& isLevel, double cell) {
  // An ordered map per cell keeps the per-cell lists in plane order: deterministic.
  std::unordered_map<std::uint64_t, std::map<int, std::pair<double, std::size_t>>> sums;
  const float inv = static_cast<float>(1.0 / cell);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int k = planes.planeId[i];
    if (k < 0 || !isLevel[k]) continue;
    const Eigen::Vector3i c = spatial::voxelOf(points[i], inv);
    auto& e = sums[spatial::packVoxel(c.x(), c.y(), 0)][k];
    e.first += points[i].z();
    ++e.second;
  }
  Columns out;
  for (const auto& [key, perPlane] : sums) {
    auto& list = out[key];
    for (const auto& [k, e] : perPlane) list.emplace_back(k, e.first / double(e.second));
  }
  return out;
}

// Floor or ceiling of each level surface by the gaps above and below it (header, step 2).
void classifyLevels(const Points& points, const segment::PlaneResult& planes,
                    const LabelSettings& s, std::vector<Label>& out) {
  const std::size_t n = planes.planes.size();
  std::vector<std::uint8_t> isLevel(n, 0);
  double lowest = kNone, highest = -kNone;
  for (std::size_t k = 0; k < n; ++k) {
    const Plane& p = planes.planes[k];
    isLevel[k] = horizontal(p, s) && p.area >= s.minLevelArea;
    if (!isLevel[k]) continue;
    lowest = std::min(lowest, p.centroid.z());
    highest = std::max(highest, p.centroid.z());
  }
  std::vector<std::size_t> floorVotes(n, 0), ceilingVotes(n, 0);
  for (const auto& [key, list] : levelColumns(points, planes, isLevel, s.columnCell)) {
    for (const auto& [k, z] : list) {
      double above = kNone, below = kNone;
      for (const auto& [j, zj] : list) {
        if (j == k) continue;
        if (zj > z) above = std::min(above, zj - z);
        if (zj < z) below = std::min(below, z - zj);
      }
      if (above == kNone && below == kNone) continue;
      const bool roomAbove = above >= s.minClearHeight, roomBelow = below >= s.minClearHeight;
      const bool slabBelow = below == kNone || below <= s.maxSlabThickness;
      const bool slabAbove = above == kNone || above <= s.maxSlabThickness;
      if (roomAbove && slabBelow) ++floorVotes[k];
      if (roomBelow && slabAbove) ++ceilingVotes[k];
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!isLevel[k]) continue;
    const double z = planes.planes[k].centroid.z();
    if (floorVotes[k] > ceilingVotes[k]) {
      out[k] = Label::Floor;
    } else if (ceilingVotes[k] > floorVotes[k]) {
      out[k] = Label::Ceiling;
    } else if (lowest < highest && z == lowest) {
      out[k] = Label::Floor;
    } else if (lowest < highest && z == highest) {
      out[k] = Label::Ceiling;
    }
  }
  // Small horizontal pieces at a floor's or ceiling's height take its class.
  for (std::size_t k = 0; k < n; ++k) {
    const Plane& p = planes.planes[k];
    if (isLevel[k] || !horizontal(p, s)) continue;
    double best = s.levelTolerance;
    for (std::size_t j = 0; j < n; ++j) {
      if (!isLevel[j] || (out[j] != Label::Floor && out[j] != Label::Ceiling)) continue;
      const double dz = std::abs(planes.planes[j].centroid.z() - p.centroid.z());
      if (dz <= best) {
        best = dz;
        out[k] = out[j];
      }
    }
  }
}

// Is `p` set into wall `w`: parallel, within recessDepth of its plane and inside its
// horizontal extent (the wall's outline widened by the recess)?
bool setInto(const Plane& p, const Plane& w, const LabelSettings& s) {
  if (std::abs(p.normal.dot(w.normal)) < std::cos(s.planes.mergeAngleDeg * kDeg)) return false;
  if (std::abs(w.normal.dot(p.centroid) - w.d) > s.recessDepth) return false;
  const Eigen::Vector3d along = Eigen::Vector3d::UnitZ().cross(w.normal).normalized();
  double lo = kNone, hi = -kNone;
  for (const auto& c : w.hull) {
    lo = std::min(lo, along.dot(c));
    hi = std::max(hi, along.dot(c));
  }
  const double t = along.dot(p.centroid);
  return t >= lo - s.recessDepth && t <= hi + s.recessDepth;
}

// The nearest level surface labelled `which` above (up) or below (!up) the point (xy, z)
// whose outline's xy box holds xy (widened by a column cell): its height, or none.
double levelAt(const segment::PlaneResult& planes, const std::vector<Label>& label, Label which,
               const Eigen::Vector2d& xy, double z, bool up, const LabelSettings& s) {
  double best = kNone;
  for (std::size_t j = 0; j < planes.planes.size(); ++j) {
    const Plane& c = planes.planes[j];
    if (label[j] != which || (up ? c.centroid.z() <= z : c.centroid.z() >= z)) continue;
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(kNone), hi = -lo;
    for (const auto& q : c.hull) {
      lo = lo.cwiseMin(q.head<2>());
      hi = hi.cwiseMax(q.head<2>());
    }
    if ((xy.array() >= lo.array() - s.columnCell).all() &&
        (xy.array() <= hi.array() + s.columnCell).all() &&
        std::abs(c.centroid.z() - z) < std::abs(best - z)) {
      best = c.centroid.z();
    }
  }
  return best;
}

double ceilingAbove(const segment::PlaneResult& planes, const std::vector<Label>& label,
                    const Plane& p, const LabelSettings& s) {
  return levelAt(planes, label, Label::Ceiling, p.centroid.head<2>(), p.centroid.z(), true, s);
}

// Walls and pillars (header, step 3).
void classifyVertical(const segment::PlaneResult& planes, const LabelSettings& s,
                      std::vector<Label>& out) {
  const std::size_t n = planes.planes.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Plane& p = planes.planes[k];
    if (!vertical(p, s)) continue;
    double top = -kNone;
    for (const auto& q : p.hull) top = std::max(top, q.z());
    const double ceiling = ceilingAbove(planes, out, p, s);
    const bool reaches = ceiling < kNone && top >= ceiling - s.reachTolerance;
    const bool tall = ceiling < kNone ? reaches : p.height >= s.minWallHeight;
    if (!tall || p.height < s.minPillarHeight) continue;
    out[k] = p.width < s.planes.pillarMaxWidth ? Label::Pillar : Label::Wall;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const Plane& p = planes.planes[k];
    if (!vertical(p, s) || out[k] != Label::Clutter) continue;
    for (std::size_t j = 0; j < n; ++j) {
      if (out[j] == Label::Wall && setInto(p, planes.planes[j], s)) {
        out[k] = Label::Wall;
        break;
      }
    }
  }
}

bool structural(Label l) {
  return l != Label::Clutter && l != Label::Unknown;
}

// Step 4: off-plane points take a structural plane's label when they lie on it within
// attachRadius of a point of it, or of an off-plane point that already took it: a flood from
// the planes' edges over the off-plane points, held to the plane's attachDistance (the upper
// part of a far wall, too sparse or noisy for a seed cell, joins the wall it continues).
// Sequential in index order: deterministic.
std::size_t attach(const Points& points, const segment::PlaneResult& planes,
                   const std::vector<Label>& planeLabel, const LabelSettings& s,
                   std::vector<std::uint16_t>& label) {
  std::vector<std::uint32_t> onStructure, offPlane;
  Points structurePoints, offPoints;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const int k = planes.planeId[i];
    if (k >= 0 && structural(planeLabel[k])) {
      onStructure.push_back(i);
      structurePoints.push_back(points[i]);
    } else if (k < 0) {
      offPlane.push_back(i);
      offPoints.push_back(points[i]);
    }
  }
  if (structurePoints.empty() || offPoints.empty()) return 0;
  const float radius = static_cast<float>(s.attachRadius);
  const auto onPlane = [&](std::uint32_t off, int k) {
    const Plane& p = planes.planes[k];
    return std::abs(p.normal.dot(offPoints[off].cast<double>()) - p.d) <= s.attachDistance;
  };
  // First ring: the nearest plane point of each off-plane point (in parallel, per index).
  std::vector<std::int32_t> plane(offPoints.size(), -1);
  {
    const spatial::PointGrid grid(structurePoints, radius);
    parallelFor(
        offPoints.size(),
        [&](std::size_t o) {
          const std::int64_t j = grid.nearest(offPoints[o], radius);
          if (j < 0) return;
          const int k = planes.planeId[onStructure[j]];
          if (onPlane(static_cast<std::uint32_t>(o), k)) plane[o] = k;
        },
        s.threads);
  }
  std::vector<std::uint32_t> queue;
  for (std::uint32_t o = 0; o < plane.size(); ++o) {
    if (plane[o] >= 0) queue.push_back(o);
  }
  const spatial::PointGrid grid(offPoints, radius);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t o = queue[head];
    grid.forEachWithin(offPoints[o], radius, [&](std::uint32_t q, float) {
      if (plane[q] >= 0 || !onPlane(q, plane[o])) return;
      plane[q] = plane[o];
      queue.push_back(q);
    });
  }
  for (std::uint32_t o = 0; o < plane.size(); ++o) {
    if (plane[o] >= 0) label[offPlane[o]] = static_cast<std::uint16_t>(planeLabel[plane[o]]);
  }
  return queue.size();
}

// Step 5: slender objects standing from floor to ceiling among the clutter are pillars (a
// pillar's faces are too narrow for a seed cell). Clutter points within attachRadius of each
// other are one object; it is a pillar when its xy extent is below planes.pillarMaxWidth, its
// top within reachTolerance of the ceiling above it and its foot within reachTolerance of
// the floor below (when one is known). Sequential: deterministic.
std::size_t findPillars(const Points& points, const segment::PlaneResult& planes,
                        const std::vector<Label>& planeLabel, const LabelSettings& s,
                        std::vector<std::uint16_t>& label) {
  std::vector<std::uint32_t> index;
  Points clutter;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (label[i] != static_cast<std::uint16_t>(Label::Clutter)) continue;
    index.push_back(i);
    clutter.push_back(points[i]);
  }
  if (clutter.empty()) return 0;
  const float radius = static_cast<float>(s.attachRadius);
  const spatial::PointGrid grid(clutter, radius);
  std::vector<std::uint8_t> seen(clutter.size(), 0);
  std::vector<std::uint32_t> object;
  std::size_t found = 0;
  for (std::uint32_t start = 0; start < clutter.size(); ++start) {
    if (seen[start]) continue;
    object.assign(1, start);
    seen[start] = 1;
    Eigen::Vector3f lo = clutter[start], hi = lo;
    for (std::size_t head = 0; head < object.size(); ++head) {
      grid.forEachWithin(clutter[object[head]], radius, [&](std::uint32_t q, float) {
        if (seen[q]) return;
        seen[q] = 1;
        object.push_back(q);
        lo = lo.cwiseMin(clutter[q]);
        hi = hi.cwiseMax(clutter[q]);
      });
    }
    if ((hi - lo).head<2>().maxCoeff() >= s.planes.pillarMaxWidth ||
        hi.z() - lo.z() < s.minPillarHeight) {
      continue;
    }
    const Eigen::Vector2d xy = ((lo + hi) / 2).head<2>().cast<double>();
    const double mid = (lo.z() + hi.z()) / 2.0;
    const double ceiling = levelAt(planes, planeLabel, Label::Ceiling, xy, mid, true, s);
    const double floor = levelAt(planes, planeLabel, Label::Floor, xy, mid, false, s);
    if (ceiling == kNone || hi.z() < ceiling - s.reachTolerance) continue;
    if (floor != -kNone && floor != kNone && lo.z() > floor + s.reachTolerance) continue;
    for (const std::uint32_t o : object)
      label[index[o]] = static_cast<std::uint16_t>(Label::Pillar);
    found += object.size();
  }
  return found;
}

// A second extraction on the points no plane took, with seeds up to `roughSeedFactor` x
// rougher: a wall surveyed twice with a few centimetres of drift between the passes is too
// rough for the first pass's seeds (its cells hold two layers) but is still one wall.
Status addRoughPlanes(const Points& points, const LabelSettings& s, const Progress& progress,
                      segment::PlaneResult& planes) {
  std::vector<std::uint32_t> rest;
  Points restPoints;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (planes.planeId[i] >= 0) continue;
    rest.push_back(i);
    restPoints.push_back(points[i]);
  }
  if (restPoints.size() < s.planes.minCellPoints) return Status::success();
  segment::PlaneSettings ps = s.planes;
  ps.threads = s.threads;
  ps.seedRmsFactor *= s.roughSeedFactor;
  ps.minBand = std::min(ps.threshold, ps.minBand * s.roughSeedFactor);
  auto more = segment::extractPlanes(restPoints, ps, progress);
  if (!more) return more.error();
  const int offset = static_cast<int>(planes.planes.size());
  for (auto p : more->planes) {
    p.id += offset;
    planes.planes.push_back(std::move(p));
  }
  for (std::size_t k = 0; k < rest.size(); ++k) {
    if (more->planeId[k] >= 0) planes.planeId[rest[k]] = more->planeId[k] + offset;
  }
  planes.assigned += more->assigned;
  return Status::success();
}

}  // namespace

segment::PlaneSettings labelPlaneSettings() {
  segment::PlaneSettings s;
  s.minArea = 0.25;
  return s;
}

const char* labelName(Label l) {
  switch (l) {
    case Label::Floor:
      return "floor";
    case Label::Ceiling:
      return "ceiling";
    case Label::Wall:
      return "wall";
    case Label::Pillar:
      return "pillar";
    case Label::Clutter:
      return "clutter";
    case Label::Unknown:
      break;
  }
  return "unknown";
}

int labelIndex(std::uint16_t code) {
  for (std::size_t k = 0; k < kLabels.size(); ++k) {
    if (static_cast<std::uint16_t>(kLabels[k]) == code) return static_cast<int>(k);
  }
  return -1;
}

Status LabelSettings::validate() const {
  TRAVERSE_TRY(planes.validate());
  const std::pair<double, const char*> positive[] = {
      {minLevelArea, "the least level area"},   {minClearHeight, "the least clear height"},
      {maxSlabThickness, "the slab thickness"}, {columnCell, "the column cell"},
      {levelTolerance, "the level tolerance"},  {minWallHeight, "the least wall height"},
      {reachTolerance, "the ceiling reach"},    {minPillarHeight, "the least pillar height"},
      {recessDepth, "the recess depth"},        {attachRadius, "the attach radius"},
      {attachDistance, "the attach distance"}};
  for (const auto& [value, name] : positive) {
    if (!(value > 0) || !std::isfinite(value)) {
      return Error::invalid(std::string(name) + " must be a finite number > 0");
    }
  }
  if (!(maxSlabThickness < minClearHeight)) {
    return Error::invalid("the slab thickness must be smaller than the least clear height");
  }
  if (!(roughSeedFactor >= 1) || !std::isfinite(roughSeedFactor)) {
    return Error::invalid("the rough seed factor must be a finite number >= 1");
  }
  if (threads < 1) return Error::invalid("labelling needs at least one thread");
  return Status::success();
}

Result<LabelResult> labelPoints(const Points& points, const LabelSettings& settings,
                                const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  if (points.empty()) return Error::invalid("the cloud has no points to label");
  if (points.size() < settings.planes.minCellPoints) {
    return Error::invalid("the cloud has " + std::to_string(points.size()) +
                          " points, too few to find a plane in (at least " +
                          std::to_string(settings.planes.minCellPoints) + ")");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      return Error::invalid("point " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  segment::PlaneSettings ps = settings.planes;
  ps.threads = settings.threads;
  auto planes = segment::extractPlanes(points, ps, progress.child(0.0, 0.6));
  if (!planes) return planes.error();
  if (progress.cancelled()) return Error::cancelled();
  LabelResult r;
  r.planes = std::move(*planes);
  TRAVERSE_TRY(addRoughPlanes(points, settings, progress.child(0.6, 0.8), r.planes));
  r.planeLabel.assign(r.planes.planes.size(), Label::Clutter);
  classifyLevels(points, r.planes, settings, r.planeLabel);
  classifyVertical(r.planes, settings, r.planeLabel);
  progress.report(0.85, "labels");
  r.label.assign(points.size(), static_cast<std::uint16_t>(Label::Clutter));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int k = r.planes.planeId[i];
    if (k < 0) continue;
    r.label[i] = static_cast<std::uint16_t>(r.planeLabel[k]);
    ++r.onPlanes;
  }
  if (progress.cancelled()) return Error::cancelled();
  r.attached = attach(points, r.planes, r.planeLabel, settings, r.label);
  if (progress.cancelled()) return Error::cancelled();
  r.pillarObjects = findPillars(points, r.planes, r.planeLabel, settings, r.label);
  for (const auto code : r.label) ++r.counts[static_cast<std::size_t>(labelIndex(code))];
  progress.report(1.0, "labels");
  return r;
}

}  // namespace traverse::labels
