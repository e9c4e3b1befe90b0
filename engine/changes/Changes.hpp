#pragma once
// Change detection between two survey epochs (seed 002's repeated surveys; issue 13 item 5).
//
// Method. B is registered to A on the stable structure (Registration.hpp) and both are
// voxelised on one grid in A's frame (`voxel`, 5 cm by default). A cell is occupied in an
// epoch when at least `minPoints` of its points fall in it. The level of detection is
// lod = registration RMSE + `noise`; a cell occupied in one epoch with an occupied cell of the
// other within ceil(lod / voxel) cells (at least one) is unchanged. The others are candidates,
// and the rays of the other epoch decide what they are: each point's ray from its viewpoint
// (Epoch.hpp) is traced through the grid (3-D DDA) up to `rayMargin` short of the point, or
// to the first cell occupied in its own epoch (beyond it a keyframe's viewpoint, which may
// be half a keyframe spacing off, is not trusted).
//  - occupied in B, not in A, crossed by >= `minRays` rays of A: added (A saw free space);
//  - occupied in B, not in A, crossed by fewer: unobserved (A never looked there: a room
//    behind a door that was closed), never added;
//  - occupied in A, not in B, crossed by >= `minRays` rays of B: removed; crossed by fewer,
//    B did not look again and nothing is said (left out).
// Changed cells are clustered by 26-connectivity per class; a removed and an added cluster
// whose centres lie within `moveDistance` and whose sorted box sides agree within
// `moveShape` (relative, at least two voxels) become one `moved` change (box: where it is
// now, `from`: where it was). Clusters whose volume is below `minVolume` are dropped.
// Volume: the box volume of the cluster's points with each side at least one voxel (a seen
// face of a solid gives its extent, not its interior); `cellVolume` is the occupied-cell
// volume. People walking through: the SLAM moves them out of cloud.ply (moving.ply,
// docs/reflections.md); a cell must also hold `minPoints` points, so a few stray returns
// never make a change.
//
// Deterministic for equal inputs (ray counts are sums); two threads by default; memory about
// 20 bytes per cell of the grid over both clouds and their viewpoints (seminar-epochs at 5 cm:
// 21 x 21 x 3.4 m, 12 M cells, ~240 MB) plus the clouds; cost O(points x ray length / voxel).
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "changes/Epoch.hpp"
#include "changes/Registration.hpp"

namespace traverse::changes {

enum class ChangeClass { Added, Removed, Moved, Unobserved };
const char* changeClassName(ChangeClass c);  // "added", "removed", "moved", "unobserved"

struct ChangeSettings {
  double voxel = 0.05;        // [m] grid cell
  double noise = 0.03;        // [m] the clouds' noise, part of the level of detection
  int minPoints = 2;          // points for a cell to be occupied
  int minRays = 2;            // rays of the other epoch through a cell to call it seen free
  double rayMargin = 0.05;    // [m] a ray stops this far short of its point
  double minVolume = 0.03;    // [m3] smaller clusters are dropped
  double moveDistance = 3.0;  // [m] farthest a moved object's centre may travel
  double moveShape = 0.3;     // relative difference of sorted box sides allowed for a move
  double boxTrim = 0.0;       // share of a change's points left out at each end of each axis
  double maxCells = 2.0e8;    // grid cells allowed (bounds / voxel), against absurd inputs
  int threads = 2;
  RegistrationSettings registration;
  Status validate() const;
};

struct Change {
  ChangeClass changeClass = ChangeClass::Added;
  // [m] box of its points, A's world frame: per axis from the boxTrim to the 1 - boxTrim
  // quantile of the points (a few noisy returns at an edge do not stretch it)
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  Eigen::Vector3d fromMin = Eigen::Vector3d::Zero();  // moved: the box where it was
  Eigen::Vector3d fromMax = Eigen::Vector3d::Zero();
  std::size_t points = 0;   // of the epoch that holds it (A: removed, B: the others)
  std::size_t cells = 0;
  double volume = 0.0;      // [m3] box volume, sides at least one voxel
  double cellVolume = 0.0;  // [m3] occupied cells x voxel^3
};

struct ChangeResult {
  std::vector<Change> changes;  // largest volume first
  Registration registration;
  double levelOfDetection = 0.0;  // [m] rmse + noise
  int tolerance = 1;              // [cells] the lod as grid cells
  // Per point of A and of B: the index into `changes` it belongs to, or -1.
  std::vector<int> changeOfA, changeOfB;
  std::size_t cellsA = 0, cellsB = 0;  // occupied cells of each epoch
};

// `initial`: a coarse T_a_b for the registration (identity: both SLAM results start at the
// same place). Errors: invalid settings, a failed registration, a grid over maxCells,
// cancellation.
Result<ChangeResult> detectChanges(const Epoch& a, const Epoch& b,
                                   const ChangeSettings& settings = {},
                                   const Eigen::Isometry3d& initial = Eigen::Isometry3d::Identity(),
                                   const Progress& progress = Progress::none());

// changes.json text: {"changes": [{"class", "box": {"min", "max"}, "points", "volume",
// "cellVolume", ["from": box]}], "registration": {"rmse", "fitness", "T_a_b": 4x4 rows},
// "levelOfDetection", "voxel", "frame"}; A's world frame, metres.
std::string changesJson(const ChangeResult& result, const ChangeSettings& settings);

// A's points grey (unchanged) or red (removed), then B's changed points in A's frame: green
// added, blue moved (A's old place of a moved object also blue), yellow unobserved.
PointCloud changesCloud(const Epoch& a, const Epoch& b, const ChangeResult& result);

}  // namespace traverse::changes
