#pragma once
// The parts of the floor plan extraction (not a public API; see bim/FloorPlan.hpp). All in the
// cloud's local frame (positions relative to its origin); the façade adds the origin.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "bim/FloorPlan.hpp"

namespace traverse::bim::internal {

// A vertical face: the 2-D line n . p = c, n pointing to the side it was seen from.
struct Face {
  Eigen::Vector2d n = Eigen::Vector2d::UnitY();
  double c = 0.0;
  double t0 = 0.0, t1 = 0.0;  // [m] extent along u() = n turned -90 deg
  double z0 = 0.0, z1 = 0.0;  // [m]
  std::size_t points = 0;
  Eigen::Vector2d u() const { return {n.y(), -n.x()}; }
  double length() const { return t1 - t0; }
};

// A wall during extraction: axis p0 + s u, s in [s0, s1]; faces on the +n / -n side.
struct WallDraft {
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero();
  Eigen::Vector2d u = Eigen::Vector2d::UnitX();
  double s0 = 0.0, s1 = 0.0;
  double thickness = 0.2;
  bool assumed = false;
  double top = 0.0;        // [m] above the floor: a low wall's top (0: up to the ceiling)
  std::vector<int> faces;  // indices into the faces (none for a low wall)
  Eigen::Vector2d n() const { return {-u.y(), u.x()}; }
  Eigen::Vector2d at(double s) const { return p0 + u * s; }
};

// Faces: the vertical planes' pieces joined per face, reaching the ceiling; `walls` at least
// minFaceLength long, `pillars` under 1 m (a short face may be in both: findColumns decides).
// `seenFrom`: per point its viewpoint, or empty (then the side with more of the storey's
// points is the seen side).
// `low`: walls short of the ceiling (a parapet, an unfinished wall): a face at least 2 m long
// standing on the floor, 1 m tall or more, with a top at most 30 cm deep behind it (its
// thickness, measured on the top's points; a cabinet's or a stack's is deeper).
struct FaceSet {
  std::vector<Face> walls, pillars;
  std::vector<WallDraft> low;
};
FaceSet wallFaces(const std::vector<Eigen::Vector3f>& points,
                  const std::vector<Eigen::Vector3f>& seenFrom,
                  const segment::PlaneResult& planes, const Storey& storey,
                  const FloorPlanSettings& s);

// Pairs faces into walls, merges collinear walls, joins the ends at corners.
std::vector<WallDraft> wallsFromFaces(const std::vector<Face>& faces, const FloorPlanSettings& s);

// Moves the low walls' ends onto the walls' axes as joinCorners does (the walls stay).
void joinLowWalls(std::vector<WallDraft>& low, const std::vector<WallDraft>& walls,
                  const FloorPlanSettings& s);

// The openings of each wall (offsets from s0), from the points and their viewpoints.
// `intensity`: per point, or empty (then flush doors are found by their depth alone).
std::vector<std::vector<Opening>> findOpenings(const std::vector<Eigen::Vector3f>& points,
                                               const std::vector<Eigen::Vector3f>& seenFrom,
                                               const std::vector<float>& intensity,
                                               const std::vector<WallDraft>& walls,
                                               const std::vector<Face>& faces,
                                               const Storey& storey, const FloorPlanSettings& s);

// Rooms enclosed by the walls and columns (polygons snapped onto the walls' faces).
std::vector<Room> findRooms(const std::vector<WallDraft>& walls,
                            const std::vector<Column>& columns, const Storey& storey,
                            const FloorPlanSettings& s);

// Columns: solids from mid height to under the ceiling, away from the walls, no larger than
// 1.2 m each way (see Columns.cpp).
std::vector<Column> findColumns(const std::vector<Eigen::Vector3f>& points,
                                const std::vector<WallDraft>& walls, const Storey& storey);

// Signed area (counter-clockwise positive) and perimeter of a closed polygon.
double polygonArea(const std::vector<Eigen::Vector2d>& poly);
double polygonPerimeter(const std::vector<Eigen::Vector2d>& poly);

}  // namespace traverse::bim::internal
