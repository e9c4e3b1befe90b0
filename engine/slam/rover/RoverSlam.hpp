#pragma once
// SLAM Post-process for the rover-2d profile (seed 003: a rover with a horizontal and a
// vertical RPLidar A1 and wheel odometry).
//
//   auto result = slam::rover::run(config, "out/", progress);   // config.profile "rover-2d"
//
// 1. read     the horizontal and vertical sensor_msgs/LaserScan topics (by type; the names
//             containing "horizontal" / "vertical", or config.topic for the horizontal one)
//             and the nav_msgs/Odometry topic; the vertical scanner's extrinsics T_h_v
//             between the scans' frames from config.rigPath, else the bag's /tf_static (and
//             unchanging /tf), else rig.json beside the bag, else the seed-003 build's values
//             (a warning says so; RoverExtrinsics.hpp, docs/rig.md).
// 2. track    every horizontal scan de-skewed with the odometry (beam i at stamp + i *
//             time_increment), then point-to-line ICP against the 2D map (LineMap2d), seeded
//             and weakly pulled by the odometry increment; the scan is then added to the map
//             (settled cells take no more points: MatchSettings::settledWeight).
// 2b. loops   with closeLoops, the track is corrected by a pose graph whose links re-match
//             revisited places against the first visit's submaps (PoseGraph2d.hpp): a
//             survey driven out and back in seed 003's lab keeps its heading (0.7 deg, was 2.9).
// 3. assemble every vertical profile segmented by split-and-merge and densified (3 points
//             between neighbouring beams of a segment: 0.25 deg, seed 003 Eq. 3), each beam
//             placed by Eq. 5-7: P = T_map_h(t_beam) T_h_v P_v, with T_map_h(t) the tracked
//             poses interpolated through the odometry; the horizontal scans likewise.
// 4. output   trajectory.tum (T_map_h at the horizontal scans' header stamps [s]), cloud.ply
//             (beams within cloudMaxRange and, of a surface seen from several places, only the
//             near views; voxel centroids at config.cloudVoxel; poseId =
//             keyframe), floorplan.ply (seed 003's 2D floor plan: the horizontal beams,
//             inverse-variance weighted on a 2 cm grid, the near views of a wall kept over
//             the far ones; z = 0, scalar "weight"), posetree.json,
//             report.json (reportJson plus a "rover" object with this profile's settings and
//             "loops": keyframes, links, rejected links, largest correction).
//
// Frames: map = the horizontal scanner at the first processed scan (z up; z = 0 is the scan
// plane). Config fields used: bagPath, rigPath, topic, intervals, cloudVoxel, keyframeDistance,
// keyframeAngleDeg, lossDetection, maxGap, maxAngularSpeed, minFitness (range limits come
// from the scans' own range_min/range_max).
// Loss detection: a scan is flagged for a gap > maxGap since the last, fewer than 20 beams,
// a speed > 1 m/s or yaw rate > min(2 rad/s, maxAngularSpeed) since the last trusted scan, a
// fitness < minFitness, or a match more than 0.15 m (+ 5 % of the motion) or 10 deg from the
// odometry-propagated pose. Consecutive flagged scans are one SlamLoss (step "track", time
// from the recording start, duration to the next plausible scan). With lossDetection the scan
// is re-registered against the trusted map from the odometry-propagated pose and then turns
// and positions within reach ranked by map overlap; if still implausible (the yaw rate is
// accepted when the odometry measured the same turn) it keeps the odometry's pose and stays
// out of the map until a scan re-registers. Without it the match stands, the loss is not
// recovered and report.lostTrack is set. Single-threaded;
// progress reported and cancel checked between scans; a cancelled run writes nothing.
#include <string>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "slam/Slam.hpp"
#include "slam/SlamConfig.hpp"
#include "slam/rover/LineMap2d.hpp"
#include "slam/rover/PoseGraph2d.hpp"
#include "slam/rover/SplitMerge.hpp"

namespace traverse::slam::rover {

struct RoverSettings {
  MatchSettings match;
  LoopSettings loop;
  bool closeLoops = true;      // the pose-graph pass after tracking (PoseGraph2d.hpp)
  SplitMergeSettings splitMerge;
  int inserts = 3;             // densification points between neighbouring beams
  double minRange = 0.15;      // [m] at least the scans' own range_min
  double maxRange = 12.0;      // [m] at most the scans' own range_max
  // [m] beams kept in cloud.ply: the A1's noise grows with range (1 %), so far beams, which
  // nearer scans see better anyway, would blur the surfaces a surveyor measures on.
  double cloudMaxRange = 6.0;
};

Result<SlamResult> run(const SlamConfig& config, const std::string& outDir,
                       const Progress& progress = Progress::none(),
                       const RoverSettings& settings = {});

}  // namespace traverse::slam::rover
