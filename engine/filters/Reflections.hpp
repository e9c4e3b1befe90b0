#pragma once
// Reflection ghosts out of a registered cloud (seed 000's "double registration" of glass
// walls): a LiDAR beam that meets glass or a mirror is partly reflected, and the sensor
// reports the surface the reflected beam met as if it lay straight ahead, behind the glass.
// A walk along a glass wall so gets a complete mirror image of the room beyond the glass.
//
//   auto r = filters::findReflections(points, origins, originOf, settings, progress);
//   // r->reflection[i] == 1: point i is only the mirror image of a surface seen directly
//
// 1. glass: the points are bucketed into `glassCell` cells, each with its least-squares
//    plane. A sample of the beams (sensor origin -> point) is walked through the cells; a
//    beam that crosses a cell's surface and ends more than `beyond` behind it was seen
//    through it. Opaque surfaces stop their beams; a cell that passes at least
//    `minThroughShare` as many sampled beams as end in it (and `minThrough`), and whose own
//    points were measured over `minOriginSpan` origins (not a person passing), is glass.
//    Connected glass cells on one plane, `minPaneArea` or more, are a pane (a glass wall, a
//    window, a mirror); the pane keeps its cells on its plane so holes in a window's returns
//    and the opaque wall around it stay apart.
// 2. mirror test: every point whose beam crosses a pane's cells and ends more than `beyond`
//    behind it is mirrored across the pane's plane; when a point seen directly (through no
//    pane) lies within `mirrorTolerance` of the mirror image, the surfaces there lie alike
//    (mirrored, within 60 deg) and no point seen directly lies at the point itself, the point
//    is a reflection. A point behind glass whose mirror image is empty space, or that other
//    beams saw directly, is what the beam saw through the glass (the street, the next room, a
//    floor that goes on) and stays.
//    A pane behind which less than `minMirrorShare` of the points are mirror images is no
//    mirror (a person's trace that later beams pass, an opening): its points all stay.
// The glass's own returns are in front of nothing: they stay (a floor plan needs the pane).
// 3. what moved: a `movingCell` spot whose points were measured from fewer than
//    `minOriginSpan` distinct origins and that at least `minThrough` sampled beams passed at
//    more than 30 deg to its surface was there only briefly: a person walking through. Brief
//    spots next to one (26 neighbours) that a sampled beam passed are its rim. Their points
//    are flagged `moving` (with `moving` on).
//    With sweep images (filters/SweepImages.hpp: every beam of every sweep, not only those
//    whose point the registered cloud kept), the passes are counted from all the beams of the
//    sweeps around the spot's sightings instead, and a spot needs `sweepPasses` of them and
//    at least as many passes as beams that ended on it (a surface that beams keep meeting
//    stays, whatever passed beside it): a person's trace is met for a few sweeps and passed
//    for many once they walked on.
//
// Units: metres, the cloud's frame; origins are the sensor positions the points were
// measured from (per point, through originOf: a sweep's position serves its points).
// Cost: O(n) for the cells and the mirror test, plus the sampled beams' walk (about 400 k
// beams by default); with sweep images, step 3 instead looks each brief spot up in about
// 2 x sweepWindow images (a few hundred million lookups for a 40 s walk); two threads. Deterministic (the beam sample is every k-th point).
// Progress: report()/cancelled() between stages; a cancel returns Error::cancelled().
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::filters {

class SweepImages;

struct ReflectionSettings {
  float glassCell = 0.2f;             // [m] > 0, cells of the beam-crossing counts
  float beyond = 0.1f;                // [m] > 0, a return this far behind a surface passed it
  std::size_t sampledBeams = 400000;  // beams walked to find the glass (every k-th point)
  float minThroughShare = 0.3f;       // > 0, beams through a glass cell / beams ending in it
  int minThrough = 3;                 // >= 1 sampled beams through a glass cell
  double minPaneArea = 1.0;           // [m^2] > 0, smaller glass is left alone
  // Origins are in time order: a glass cell's own points were measured from origins at least
  // this many apart (1 s of sweeps); a person passing is seen from a few only, and the beams
  // that later pass where they stood are no evidence of glass. 0: no such test.
  std::uint32_t minOriginSpan = 10;
  // Also flag what moved: points on a spot seen from fewer than minOriginSpan origins that
  // later beams passed (people walking through), see ReflectionResult::moving.
  bool moving = true;
  float movingCell = 0.05f;       // [m] > 0, the spots of step 3
  // [m] > 0, a beam passed a spot of step 3 when it ended this much further on: a person
  // stands well in front of what is behind them, a corner's or an edge's spots lie within
  // centimetres of the surface the beams that pass them meet.
  float movingBeyond = 0.3f;
  // Step 3 with sweep images (every beam of every sweep, see findReflections): a brief spot
  // is tested against the beams of its sightings' sweeps and of the `sweepWindow` sweeps
  // before and after them (every `sweepStride`-th; 150 = 15 s of a VLP-16 at 600 rpm).
  std::uint32_t sweepWindow = 150;
  std::uint32_t sweepStride = 1;
  // Screening: a spot that none of every sweepScreen-th sweep of the window passed is not
  // looked up in the others (most spots are walls that every beam near them meets).
  std::uint32_t sweepScreen = 4;
  float sweepLateral = 0.035f;  // [m] > 0, a beam this near a spot's centre tells of it
  // It moved when at least sweepPasses beams passed it and at least sweepEndsRatio times as
  // many passed it as ended on it.
  unsigned sweepPasses = 2;
  float sweepEndsRatio = 1.0f;
  // [m] > 0, see step 2: the noise of both copies, the registration, and the pane's own
  // thickness and tilt (a 1 cm offset of the plane moves the image by 2 cm, a 0.2 deg tilt by
  // 3.5 cm at 10 m behind it). 8 cm left 12 k points of a glass hall's ghosts unmatched
  // (median 13 cm off); 12 cm matches most of them and moves no real surface more.
  float mirrorTolerance = 0.12f;
  float minMirrorShare = 0.3f;    // a pane behind which fewer points are mirror images is none
  int threads = 2;
  Status validate() const;
};

struct GlassPane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // unit, pointing to the side seen most
  double d = 0.0;                                     // [m] normal . x = d
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();  // its box
  double area = 0.0;            // [m^2] of its glass cells
  std::size_t seenThrough = 0;  // points whose beams passed it
  std::size_t reflections = 0;  // of which mirror images
};

struct ReflectionResult {
  std::vector<std::uint8_t> reflection;  // per point: 1 = a reflection
  std::vector<std::uint8_t> moving;      // per point: 1 = something that moved away (a
                                         // person), never also a reflection
  std::vector<std::int32_t> pane;        // per point: the pane its beam passed, -1 none
  std::vector<GlassPane> panes;
  std::size_t reflections = 0;
  std::size_t movingPoints = 0;
};

// points[i] was measured from origins[originOf[i]]. Error::invalid for mismatched sizes or
// an origin index out of range; an empty cloud gives an empty result. `sweeps` (optional,
// one image per origin: filters/SweepImages.hpp) holds every beam of the sweeps the points
// came from; step 3 then tests brief spots against all of them instead of sampled beams.
Result<ReflectionResult> findReflections(const std::vector<Eigen::Vector3f>& points,
                                         const std::vector<Eigen::Vector3f>& origins,
                                         const std::vector<std::uint32_t>& originOf,
                                         const ReflectionSettings& settings = {},
                                         const Progress& progress = Progress::none(),
                                         const SweepImages* sweeps = nullptr);

}  // namespace traverse::filters
