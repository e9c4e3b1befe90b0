#include "bim/FloorPlan.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "bim/internal/PlanParts.hpp"

namespace traverse::bim {
namespace {

Status positive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v)) return Error::invalid(std::string(name) + " must be above 0");
  return Status::success();
}

// The storey's levels: the floor and ceiling planes, area-weighted.
Result<Storey> storeyOf(const segment::PlaneResult& planes,
                        const std::vector<Eigen::Vector3f>& points, double knownFloor,
                        std::vector<std::string>& warnings) {
  double floorSum = 0, floorArea = 0, ceilSum = 0, ceilArea = 0;
  if (std::isfinite(knownFloor)) {
    // A rig that does not see the floor (a pan-tilt scanner tilting up from horizontal):
    // the floor is given; the ceiling is the horizontal planes 1.5 m or more above it (one
    // level, so segment may have classed them floor).
    for (const auto& p : planes.planes) {
      const bool horizontal = p.planeClass == segment::PlaneClass::Floor ||
                              p.planeClass == segment::PlaneClass::Ceiling;
      if (horizontal && p.d > knownFloor + 1.5) ceilSum += p.area * p.d, ceilArea += p.area;
    }
    floorSum = knownFloor, floorArea = 1.0;
  }
  for (const auto& p : std::isfinite(knownFloor) ? std::vector<segment::Plane>{} : planes.planes) {
    if (p.planeClass == segment::PlaneClass::Floor) {
      floorSum += p.area * p.d, floorArea += p.area;
    } else if (p.planeClass == segment::PlaneClass::Ceiling) {
      ceilSum += p.area * p.d, ceilArea += p.area;
    }
  }
  if (floorArea <= 0) {
    return Error::invalid("the cloud has no floor plane (is it levelled, z up?)");
  }
  Storey s;
  s.floor = floorSum / floorArea;
  if (ceilArea > 0) {
    s.ceiling = ceilSum / ceilArea;
  } else {
    std::vector<float> z;
    z.reserve(points.size());
    for (const auto& p : points) z.push_back(p.z());
    const auto k = static_cast<std::size_t>(0.999 * double(z.size() - 1));
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(k), z.end());
    s.ceiling = z[k];
    warnings.push_back("no ceiling plane: the storey's height is its highest points'");
  }
  if (s.ceiling - s.floor < 1.5) {
    return Error::invalid("the cloud's floor and ceiling are under 1.5 m apart");
  }
  return s;
}

Wall finishWall(const internal::WallDraft& d, std::vector<Opening> openings, const Storey& st,
                const Eigen::Vector2d& origin) {
  Wall w;
  w.start = d.at(d.s0) + origin;
  w.end = d.at(d.s1) + origin;
  w.thickness = d.thickness;
  w.thicknessAssumed = d.assumed;
  w.height = st.height();
  const double length = d.s1 - d.s0;
  for (auto& o : openings) {  // inside the joined wall
    const double end = std::min(o.offset + o.width, length);
    o.offset = std::max(0.0, o.offset);
    o.width = end - o.offset;
    if (o.width > 0.1) w.openings.push_back(o);
  }
  return w;
}

}  // namespace

const char* openingKindName(Opening::Kind k) {
  switch (k) {
    case Opening::Kind::Door: return "door";
    case Opening::Kind::Window: return "window";
    case Opening::Kind::Passage: return "passage";
  }
  return "door";
}

Status FloorPlanSettings::validate() const {
  TRAVERSE_TRY(planes.validate());
  for (auto [v, name] : {std::pair{ceilingReach, "ceilingReach"}, {minFaceLength, "minFaceLength"},
                         {minThickness, "minThickness"}, {defaultThickness, "defaultThickness"},
                         {parallelDeg, "parallelDeg"}, {cornerReach, "cornerReach"},
                         {faceBand, "faceBand"}, {openingCell, "openingCell"},
                         {minOpeningWidth, "minOpeningWidth"},
                         {minOpeningHeight, "minOpeningHeight"}, {roomCell, "roomCell"},
                         {minRoomArea, "minRoomArea"}}) {
    TRAVERSE_TRY(positive(v, name));
  }
  if (!(maxThickness > minThickness)) return Error::invalid("maxThickness must exceed minThickness");
  if (!(parallelDeg < 45)) return Error::invalid("parallelDeg must be under 45");
  if (!(mergeGap >= 0)) return Error::invalid("mergeGap must be 0 or more");
  if (!(doorMaxSill >= 0)) return Error::invalid("doorMaxSill must be 0 or more");
  return Status::success();
}

Result<FloorPlan> extractFloorPlan(const PointCloud& cloud,
                                   const std::vector<Eigen::Vector3f>& viewpoints,
                                   const FloorPlanSettings& settings, const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  if (cloud.empty()) return Error::invalid("the cloud holds no points to make a floor plan of");
  if (!viewpoints.empty() && viewpoints.size() != cloud.size()) {
    return Error::invalid("there must be one viewpoint per point of the cloud");
  }
  const auto& points = cloud.positions;
  auto planes = segment::extractPlanes(points, settings.planes, progress.child(0.0, 0.6));
  if (!planes) return planes.error();
  FloorPlan plan;
  auto storey = storeyOf(*planes, points, settings.floor - cloud.origin.z(), plan.warnings);
  if (!storey) return storey.error();
  progress.report(0.6, "wall faces");
  const auto faces = internal::wallFaces(points, viewpoints, *planes, *storey, settings);
  if (faces.walls.empty()) return Error::invalid("the cloud has no wall reaching its ceiling");
  auto drafts = internal::wallsFromFaces(faces.walls, settings);
  if (progress.cancelled()) return Error::cancelled();
  progress.report(0.7, "openings");
  auto openings = internal::findOpenings(points, viewpoints, cloud.intensity, drafts, faces.walls, *storey, settings);
  if (progress.cancelled()) return Error::cancelled();
  progress.report(0.9, "rooms");
  auto columns = internal::findColumns(points, drafts, *storey);
  auto rooms = internal::findRooms(drafts, columns, *storey, settings);  // low walls stand in rooms
  auto low = faces.low;
  internal::joinLowWalls(low, drafts, settings);
  if (viewpoints.empty()) {
    plan.warnings.push_back(
        "no viewpoints: openings are found from recesses only (door leaves, window panes), "
        "not open passages");
  }
  // Into the cloud's world frame.
  const Eigen::Vector2d origin = cloud.origin.head<2>();
  Storey st = *storey;
  st.floor += cloud.origin.z();
  st.ceiling += cloud.origin.z();
  plan.storeys.push_back(st);
  for (std::size_t i = 0; i < drafts.size(); ++i) {
    plan.walls.push_back(finishWall(drafts[i], std::move(openings[i]), st, origin));
  }
  for (const auto& d : low) {
    plan.walls.push_back(finishWall(d, {}, st, origin));
    plan.walls.back().height = d.top;
  }
  for (auto& r : rooms) {
    for (auto& p : r.polygon) p += origin;
    plan.rooms.push_back(std::move(r));
  }
  for (auto& c : columns) {
    for (auto& p : c.polygon) p += origin;
    plan.columns.push_back(std::move(c));
  }
  if (plan.rooms.empty()) plan.warnings.push_back("no room is closed by the walls found");
  progress.report(1.0, "floor plan");
  return plan;
}

Result<std::vector<Eigen::Vector3f>> viewpointsOf(const PointCloud& cloud,
                                                  const std::string& poseTreePath) {
  if (!cloud.has(kPoseId)) {
    return Error::format("the cloud has no pose_id field to find its viewpoints by");
  }
  std::ifstream in(poseTreePath);
  if (!in) return Error::io(poseTreePath + ": cannot be read");
  std::map<std::uint32_t, Eigen::Vector3f> pose;
  try {
    const auto j = nlohmann::json::parse(in);
    for (const auto& k : j.at("keyframes")) {
      const auto& p = k.at("position");
      const Eigen::Vector3d world(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
      pose[k.at("id").get<std::uint32_t>()] = (world - cloud.origin).cast<float>();
    }
  } catch (const std::exception&) {
    return Error::format(poseTreePath + ": is not a pose tree (keyframes with id and position)");
  }
  std::vector<Eigen::Vector3f> out(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    auto it = pose.find(cloud.poseId[i]);
    if (it == pose.end()) {
      return Error::format(poseTreePath + ": has no pose " + std::to_string(cloud.poseId[i]) +
                           " of the cloud");
    }
    out[i] = it->second;
  }
  return out;
}

}  // namespace traverse::bim
