#pragma once
// Plane extraction (seeds 001 and 003): the planes of a building's cloud with a class each
// (floor, ceiling, wall, pillar, other), their least-squares plane, area and outline.
//
//   auto r = segment::extractPlanes(cloud.positions, settings, progress);
//   // r->planes[k]: normal . x = d; r->planeId[i]: the plane of point i, -1 for none
//
// 1. seeds: the points are bucketed into `seedCell` cubes (spatial::PointGrid), each with
//    its least-squares plane (spatial::PlaneFit); flat cells (planar(), rms below a third
//    of `threshold`) no rougher than `seedRmsFactor` x the median flat cell (the cloud's
//    noise: a cell holding a wall's face and a window pane behind it is rougher) are the
//    hypotheses, largest first: a deterministic RANSAC whose samples are the cells' planes
//    instead of random point triples. With `blurredSeeds`, then the rougher flat cells whose points spread like
//    noise (rms at most 1.5 x their robust sigma; a face with a pane behind it spreads in
//    two layers) seed and take part: a surface seen only from far or blurred by a SLAM's
//    registration, such as a corridor's end wall seen down its length (2 cm rms against the
//    side walls' 0.6 cm), is a plane too, found after the smooth ones took their cells.
// 2. consensus: a hypothesis collects every unused flat cell in the whole cloud whose normal
//    is within `angleDeg` of its own and whose centroid lies within `threshold` of it (so
//    coplanar pieces anywhere are one plane before they are split), and those cells' points
//    within the band; the plane is refitted by least squares on them, three times. The band
//    is `bandSigmas` robust sigmas (1.4826 x the median distance) of the points of the cells
//    on the plane (centroid within the last band; at least `minBand`, at most `threshold`):
//    the 10 cm of seed 001 finds the plane, the narrow band keeps a window pane 9.5 cm
//    behind a wall's face, the other face of a 10 cm wall and clutter out of its fit. A cell
//    is used up only when its centroid lies within the final band.
// 3. merge: planes whose normals lie within `mergeAngleDeg` and whose centroids lie within
//    the wider of their two bands of each other are one plane (no "ghost" a band-width
//    apart).
// 4. split: a plane's points are binned on its in-plane grid of `occupancyCell`; 8-connected
//    occupied cells are one piece; pieces of at least `minArea` are planes (refitted), the
//    points of smaller ones are left without a plane. Area = occupied cells x cell^2.
//    Points in no piece (rough cells: edges, corners) then join the piece whose band and
//    occupied cell they fall in (the nearest plane): they count in its inliers and rms but
//    not in its fit (at a narrow face they lie on one side: the next face's corner strip).
// 5. class by expected normal (seed 003): |n.z| > cos(horizontalDeg) is horizontal: floor
//    (at the lowest large horizontal level), ceiling (the highest), other (tables, sills);
//    |n.z| < sin(horizontalDeg) is vertical: wall when it is tall (at least
//    `minWallHeightShare` of floor-to-ceiling, or `minWallHeight` without both), pillar
//    when such a face is narrower than `pillarMaxWidth`; everything else is other.
// Normals: horizontal planes point up (+z, as seed 003's [0 0 1]); the others have their
// largest component positive, so opposite walls share a normal and their distance is the
// difference of their offsets.
// Outline: the outer boundary of the piece's occupied in-plane cells (concave: an L-shaped
// room gives six corners; up to one cell outside its points; holes not outlined), its corners
// on the refitted plane, counter-clockwise about the split's normal.
//
// Units: metres, the points' frame. Cost: O(n log n) for the grid and the outlines plus
// O(cells x planes) for the consensus. Threads: the cell fits run on `threads` workers;
// everything else is sequential. Deterministic: equal inputs and settings give equal
// results whatever the thread count. Progress: report()/cancelled() between planes; a
// cancel returns Error::cancelled().
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::segment {

enum class PlaneClass { Floor, Ceiling, Wall, Pillar, Other };
const char* planeClassName(PlaneClass c);  // "floor", "ceiling", "wall", "pillar", "other"

struct PlaneSettings {
  double threshold = 0.10;          // [m] > 0, the consensus band (seed 001: 10 cm)
  double minArea = 0.5;             // [m^2] >= 0, smaller pieces are no plane
  double seedCell = 0.25;           // [m] > 0, cubes whose planes are the hypotheses
  std::size_t minCellPoints = 12;   // >= 3, points a seed cell needs
  double seedRmsFactor = 2.0;       // >= 1, a seed's rms at most this x the median cell's
  double angleDeg = 10.0;           // [deg] (0, 90), a cell joins a plane this close in normal
  double bandSigmas = 3.0;          // > 0, the refit band in robust sigmas (see step 2)
  double minBand = 0.02;            // [m] > 0, narrowest refit band (for noise-free clouds)
  double mergeAngleDeg = 3.0;       // [deg] (0, 90), coplanar planes merge within this angle
  double occupancyCell = 0.2;       // [m] > 0, in-plane grid of the split and the area
  double horizontalDeg = 10.0;      // [deg] (0, 45), tilt of a horizontal / vertical plane
  double pillarMaxWidth = 1.0;      // [m] > 0, a tall vertical face narrower than this: pillar
  double minWallHeightShare = 0.6;  // (0, 1], of floor-to-ceiling, a wall's least height
  double minWallHeight = 1.5;       // [m] > 0, a wall's least height without floor and ceiling
  bool blurredSeeds = false;        // the rough flat cells whose roughness is noise seed last
                                    // (step 1; the floor plan's default: end walls seen from far)
  int threads = 2;                  // >= 1
  Status validate() const;
};

struct Plane {
  int id = 0;  // index in PlaneResult::planes, the value of planeId
  PlaneClass planeClass = PlaneClass::Other;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // unit, see the header's orientation
  double d = 0.0;                                      // [m] normal . x = d
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // [m] of its points
  std::size_t inliers = 0;
  double rms = 0.0;     // [m] of its points from the plane
  double area = 0.0;    // [m^2] occupied in-plane cells
  double width = 0.0;   // [m] extent along its horizontal in-plane axis (x-ish when flat)
  double height = 0.0;  // [m] extent along the other in-plane axis (up for vertical planes)
  std::vector<Eigen::Vector3d> hull;  // [m] outline on the plane (cell boundary, concave)
};

struct PlaneResult {
  std::vector<Plane> planes;          // by class, then by decreasing area
  std::vector<std::int32_t> planeId;  // per point: index into planes, -1 for none
  std::size_t assigned = 0;           // points with a plane
};

// Error::invalid for bad settings or an empty cloud.
Result<PlaneResult> extractPlanes(const std::vector<Eigen::Vector3f>& points,
                                  const PlaneSettings& settings = {},
                                  const Progress& progress = Progress::none());

}  // namespace traverse::segment
