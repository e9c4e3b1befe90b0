#pragma once
// Floor plan of one storey from a levelled or any z-up registered cloud (issue 14 item 1):
// the storey's floor and ceiling, walls as axis segments with thickness, openings in each
// wall, rooms as closed polygons and columns, all built on engine/segment's planes.
//
//   auto plan = bim::extractFloorPlan(cloud, viewpoints, settings, progress);
//
// 1. planes (segment::extractPlanes): floor and ceiling give the storey's levels.
// 2. wall faces: vertical planes whose points reach within `ceilingReach` of the ceiling
//    (furniture, cabinets, people's traces and clutter stop below it), at least `minFaceLength`
//    long. Each face knows its seen side (the side with the storey's other points). A face
//    stopping lower with a thin top behind it (at most 30 cm deep, along most of it) is a
//    low wall: a wall of the plan up to its top that bounds no room.
// 3. walls: two parallel faces `minThickness`..`maxThickness` apart, seen from opposite
//    sides and overlapping along the wall, are one wall (axis halfway, thickness measured);
//    a face left alone is a wall of `defaultThickness` behind it (thicknessAssumed). Collinear
//    walls overlapping or less than `mergeGap` apart merge; ends within `cornerReach` of another wall's axis are moved onto
//    it (corners and T-junctions joined), whatever the walls' directions.
// 4. openings: each face is gridded along the wall x up in `openingCell` cells; a cell is
//    open when rays from the viewpoints cross the face there and end behind it (a door leaf
//    set back, a window pane, the room behind an entrance) more often than points lie on it.
//    Connected open regions of at least `minOpeningWidth` x `minOpeningHeight` are openings;
//    their edges are the face's points around them. Cells with no point and no ray that
//    three viewpoints saw unblocked (rays through the cloud's voxels, at the slopes and
//    distances the face's own points were seen at) are open too: openings onto nothing.
//    Flush leaves (within the face's band) show in their depth or reflectivity. Kind: reaching the floor with a leaf
//    inside the wall's thickness = door, reaching the floor with rays passing through =
//    passage, with a sill = window. Without viewpoints only recesses (leaves, panes) are seen.
// 5. rooms: the walls (openings closed) drawn on a `roomCell` grid; free regions enclosed by
//    walls and larger than `minRoomArea` are rooms; their outlines are simplified and each
//    edge snapped onto the wall face it runs along, so areas follow the faces, not the cells.
// 6. columns: pillar faces reaching the ceiling, grouped, as their bounding rectangle.
//
// Frame: the cloud's world frame (origin added), metres, z up; a SLAM result's is levelled
// with z = 0 on the floor. One storey: a cloud of several floors gives the lowest floor to
// the highest ceiling (warned). Deterministic; threads as segment::PlaneSettings::threads.
// Cost: the plane extraction plus O(points x wall faces) for the openings.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "segment/Planes.hpp"

namespace traverse::bim {

inline segment::PlaneSettings floorPlanes() {
  segment::PlaneSettings s;
  s.blurredSeeds = true;
  return s;
}

struct FloorPlanSettings {
  segment::PlaneSettings planes = floorPlanes();  // plane extraction (threshold 10 cm, least
                                   // area 0.5 m2, blurred seeds: walls seen only from far)
  double floor = std::numeric_limits<double>::quiet_NaN();  // [m] z of the floor when the
                                   // cloud does not see it (world frame); NaN: the floor plane
  double ceilingReach = 0.25;      // [m] > 0, a wall face's top within this of the ceiling
  double minFaceLength = 0.5;      // [m] > 0, shorter vertical faces are no wall
  double minThickness = 0.04;      // [m] > 0, thinnest wall from two faces
  double maxThickness = 0.6;       // [m] > minThickness, thickest wall from two faces
  double defaultThickness = 0.2;   // [m] > 0, a wall seen from one side (thicknessAssumed)
  double parallelDeg = 3.0;        // [deg] (0, 45), faces this close in direction are parallel
  double cornerReach = 0.6;        // [m] > 0, a wall end this close to another axis joins it
  double mergeGap = 4.0;           // [m] >= 0, collinear walls this close are one (a pillar
                                   // between them); a passage in the gap is found as an opening
  double faceBand = 0.03;          // [m] > 0, a point this close to a face lies on it
  double openingCell = 0.04;       // [m] > 0, the openings' grid on a face
  double minOpeningWidth = 0.4;    // [m] > 0
  double minOpeningHeight = 0.4;   // [m] > 0
  double doorMaxSill = 0.15;       // [m] >= 0, an opening starting below this reaches the floor
  double roomCell = 0.02;          // [m] > 0, the rooms' grid
  double minRoomArea = 1.0;        // [m2] > 0, smaller enclosed regions are no room
  Status validate() const;
};

struct Storey {
  std::string name = "Storey 0";
  double floor = 0.0;    // [m] z of the floor's top
  double ceiling = 0.0;  // [m] z of the ceiling's underside
  double height() const { return ceiling - floor; }
};

struct Opening {
  enum class Kind { Door, Window, Passage };
  Kind kind = Kind::Door;
  double offset = 0.0;  // [m] along the wall from its start to the opening's near edge
  double width = 0.0;   // [m]
  double height = 0.0;  // [m] clear height of the opening (head - sill)
  double sill = 0.0;    // [m] above the storey's floor (0 for doors and passages)
};
const char* openingKindName(Opening::Kind k);  // "door", "window", "passage"

struct Wall {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  // [m] axis ends (joined at corners)
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  double thickness = 0.2;         // [m]
  bool thicknessAssumed = false;  // one face seen: defaultThickness behind it
  double height = 0.0;            // [m] floor to ceiling, or to a low wall's top
  std::vector<Opening> openings;  // by offset
  double length() const { return (end - start).norm(); }
  Eigen::Vector2d direction() const { return (end - start).normalized(); }
};

struct Room {
  std::string name;
  std::vector<Eigen::Vector2d> polygon;  // [m] counter-clockwise, not closed (last != first)
  double area = 0.0;                     // [m2]
  double perimeter = 0.0;                // [m]
  double height = 0.0;                   // [m]
};

struct Column {
  std::vector<Eigen::Vector2d> polygon;  // [m] counter-clockwise rectangle
  double height = 0.0;                   // [m]
};

struct FloorPlan {
  std::vector<Storey> storeys;  // one for now
  std::vector<Wall> walls;
  std::vector<Room> rooms;
  std::vector<Column> columns;
  std::vector<std::string> warnings;  // one sentence each ("no ceiling plane: ...")
};

// `viewpoints`: per point, where it was measured from (world frame), or empty. A SLAM
// result's cloud.ply gives it through its pose ids and posetree.json (viewpointsOf).
// Errors: invalid settings, an empty cloud, a cloud with no floor or no wall.
Result<FloorPlan> extractFloorPlan(const PointCloud& cloud,
                                   const std::vector<Eigen::Vector3f>& viewpoints,
                                   const FloorPlanSettings& settings = {},
                                   const Progress& progress = Progress::none());

// Per point the position of its pose in posetree.json's keyframes (world frame, relative to
// the cloud's origin); a Format error when the file is unreadable or a pose id is missing.
Result<std::vector<Eigen::Vector3f>> viewpointsOf(const PointCloud& cloud,
                                                  const std::string& poseTreePath);

}  // namespace traverse::bim
