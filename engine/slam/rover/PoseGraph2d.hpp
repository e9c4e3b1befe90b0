#pragma once
// Loop closure for the rover's 2D track (a post-process, after the scan-to-map tracker).
//
// The tracker matches each scan against a map built from its own earlier scans, so a slow
// heading or position drift is written into the map it matches on and stays (seed 003's
// lab driven out and back: 2.5 deg, 7 cm). Here the track is cut into keyframes (every
// `keyframeDistance` or `keyframeAngle` of tracked motion); each keyframe owns a submap of the
// trusted scans within `submapWindow` seconds of it, placed by the tracker (drift over a
// second is negligible). Every keyframe within `linkRadius` of it and at least `revisitGap`
// later (the rover came back: a drive without revisits is left as tracked) is re-matched against
// that submap from the tracked relative pose: the match (kept when at least `minFitness` of
// the beams land on the submap and it moved less than `maxCorrection` / `maxYawCorrection`
// from the tracked guess) is a link with the match's information (its point-to-line Hessian
// scaled by `informationScale`, so a corridor's unconstrained axis stays free). Consecutive
// keyframes are also tied by the tracked motion (sigma `odometrySigma` + `odometryPerMetre`
// of the step, `odometryYawSigma`). The pose graph is solved by Gauss-Newton with a Huber
// kernel, the first keyframe fixed (it defines the map frame), and each scan's pose is moved
// by its two surrounding keyframes' corrections, blended by time.
//
// Frames: poses are map_from_scanner at the scans' stamps (metres, radians); scan points in
// the scanner frame (de-skewed). Single-threaded; no state.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "slam/rover/LineMap2d.hpp"

namespace traverse::slam::rover {

struct LoopSettings {
  double keyframeDistance = 0.5;   // [m]
  double keyframeAngle = 0.35;     // [rad] (20 deg)
  double submapWindow = 3.0;       // [s] either side of a keyframe
  double linkRadius = 5.0;         // [m] between keyframes re-matched
  double revisitGap = 10.0;        // [s] ... at least this far apart in time (a revisit)
  double minFitness = 0.6;
  double maxCorrection = 0.3;      // [m] a link moving the tracked guess further is an outlier
  double maxYawCorrection = 0.1;   // [rad]
  double informationScale = 0.01;  // the match Hessian counts every beam as independent
  double odometrySigma = 0.005;    // [m] consecutive keyframes' tracked motion
  double odometryPerMetre = 0.01;  // [m/m]
  double odometryYawSigma = 0.003; // [rad]
  double huber = 3.0;              // [sigma] on the links
  int iterations = 10;
};

struct LoopStats {
  std::size_t keyframes = 0, links = 0, rejected = 0;
  double maxShift = 0.0;     // [m] largest correction of a scan's position
  double maxYawShift = 0.0;  // [rad]
};

struct TrackedScan {
  double stamp = 0.0;
  bool trusted = false;                  // matched and plausible (lost scans only follow)
  std::vector<Eigen::Vector2d> points;   // scanner frame, de-skewed
  std::vector<double> ranges;            // [m] per point (match weights)
};

// The tracked `poses` (one per scan) corrected by the loop-closing pose graph.
std::vector<Pose2> closeLoops(const std::vector<TrackedScan>& scans,
                              const std::vector<Pose2>& poses, const MatchSettings& match,
                              const LoopSettings& settings, LoopStats& stats);

}  // namespace traverse::slam::rover
