#pragma once
// Semantic point labels (issue 13): every point of a levelled indoor cloud (z up: a SLAM
// result's cloud.ply, or any registered z-up cloud) labelled floor, ceiling, wall, pillar or
// clutter, from geometry only (no learned weights):
//
//   auto r = labels::labelPoints(cloud.positions, settings, progress);
//   // r->label[i]: a Label code per point, the `label` field of PointCloud
//
// 1. planes: segment::extractPlanes (settings.planes), then a second extraction on the points
//    no plane took with seeds `roughSeedFactor` x rougher (a wall surveyed twice with a few
//    centimetres of drift between the passes holds two layers: too rough a seed the first
//    time, still one wall).
// 2. levels: horizontal planes (normal within planes.horizontalDeg of z) of at least
//    `minLevelArea` are level surfaces. Each is binned on an xy grid of `columnCell`; in each
//    of its cells the nearest other level surfaces above and below (in that cell) give the
//    gaps. A cell votes floor when the room above is at least `minClearHeight` (or nothing
//    lies above) and below it lies nothing or a slab (at most `maxSlabThickness` down); it
//    votes ceiling the other way round. The plane takes the majority; with no vote (nothing
//    else above or below any of its cells) the cloud's lowest level surface is floor, its
//    highest ceiling. So a mezzanine's top is a floor and the slab's underside below it a
//    ceiling, whatever their height in the whole cloud. Smaller horizontal planes within
//    `levelTolerance` of a floor or ceiling plane's height take its class (floor patches
//    between desks); other horizontal planes (tables, sills, shelves) are clutter.
// 3. vertical planes (normal within planes.horizontalDeg of horizontal) at least
//    `minPillarHeight` tall whose top comes within `reachTolerance` of the ceiling above
//    them (the lowest ceiling plane over their centroid; with no ceiling there: at least
//    `minWallHeight` tall) are walls, or pillars when narrower than planes.pillarMaxWidth: a
//    cupboard's 1.8 m front under a 2.3 m ceiling is clutter. A vertical plane parallel to a
//    wall (within planes.mergeAngleDeg), at most `recessDepth` off it and inside its extent
//    is wall too (a window pane or a door leaf set into the wall). Other planes: clutter.
// 4. off-plane points take a floor, ceiling, wall or pillar plane's label when they lie
//    within `attachDistance` of it and within `attachRadius` of one of its points or of an
//    off-plane point that already took it (a flood from the planes' edges, held to the
//    plane: the sparse top of a far wall joins the wall it continues).
// 5. the rest are clutter; clutter points within attachRadius of each other are one object,
//    and an object narrower than planes.pillarMaxWidth standing from the floor to the
//    ceiling (both within reachTolerance) is a pillar (its faces too narrow for a seed cell).
//
// Units: metres and degrees, the points' frame (z up). Cost: two extractPlanes, plus O(n)
// grid queries. Threads: `threads` workers (the planes and step 4's first ring).
// Deterministic: equal inputs and settings give equal labels whatever the thread count.
// Progress: report() and cancelled() through the steps; a cancel returns Error::cancelled().
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "segment/Planes.hpp"

namespace traverse::labels {

// The codes are the simulator's SurfaceClass values for the same surfaces (sim/Scene.hpp), so
// a labelled reference and a labelled survey compare code by code; clutter is its furniture.
enum class Label : std::uint16_t {
  Unknown = 0,
  Floor = 1,
  Ceiling = 2,
  Wall = 3,
  Pillar = 4,
  Clutter = 8,
};

// The labels labelPoints gives, in this order (for tables and counts).
constexpr std::array<Label, 5> kLabels = {Label::Floor, Label::Ceiling, Label::Wall, Label::Pillar,
                                          Label::Clutter};
const char* labelName(Label l);  // "floor", "ceiling", "wall", "pillar", "clutter", "unknown"
// Index of `l` in kLabels, or -1 (Unknown and codes of no label).
int labelIndex(std::uint16_t code);

// The plane extraction's settings for labels: segment's defaults (seeds 001 and 003) but
// pieces from 0.25 m^2 (a pillar's 0.4 m face seen over 0.6 m of its height is a plane).
segment::PlaneSettings labelPlaneSettings();

struct LabelSettings {
  segment::PlaneSettings planes = labelPlaneSettings();  // the plane extraction
  double roughSeedFactor = 2.0;   // >= 1, the second extraction's seeds this x rougher (step 1)
  double minLevelArea = 2.0;      // [m^2] > 0, a horizontal plane this large is a level surface
  double minClearHeight = 1.8;    // [m] > 0, a room's least clear height (floor to ceiling)
  double maxSlabThickness = 0.6;  // [m] > 0, most ceiling-to-floor-above of a slab
  double columnCell = 0.5;        // [m] > 0, the xy grid of the above / below test
  double levelTolerance = 0.05;   // [m] > 0, a small horizontal plane at a level's height
  double minWallHeight = 1.5;     // [m] > 0, a wall's least height with no ceiling above it
  double reachTolerance = 0.3;    // [m] > 0, a wall's or pillar's top this close to the ceiling
  double minPillarHeight = 1.0;   // [m] > 0, a wall's or pillar's least height
  double recessDepth = 0.3;       // [m] > 0, a pane or door leaf at most this off its wall
  double attachRadius = 0.15;     // [m] > 0, how far an off-plane point looks for a plane
  double attachDistance = 0.05;   // [m] > 0, how close to that plane it must lie
  int threads = 2;                // >= 1 (also the planes' threads)
  Status validate() const;
};

struct LabelResult {
  std::vector<std::uint16_t> label;                  // per point: a Label code (never Unknown)
  std::array<std::size_t, kLabels.size()> counts{};  // points per label, kLabels' order
  std::size_t onPlanes = 0;       // points on a plane, labelled by it (steps 2-3)
  std::size_t attached = 0;       // off-plane points that took a plane's label (step 4)
  std::size_t pillarObjects = 0;  // clutter points found to be pillars (step 5)
  segment::PlaneResult planes;    // both extractions' planes, the first's ids first
                                  // (planeClass as segment gives it: see planeLabel)
  std::vector<Label> planeLabel;  // per plane of `planes`: its label
};

// Error::invalid for bad settings, an empty cloud or a non-finite point (named).
Result<LabelResult> labelPoints(const std::vector<Eigen::Vector3f>& points,
                                const LabelSettings& settings = {},
                                const Progress& progress = Progress::none());

}  // namespace traverse::labels
