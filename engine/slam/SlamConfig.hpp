#pragma once
// The configuration of one SLAM Post-process run (seed 000 Figure 4 plus the algorithm's
// parameters). It is saved in report.json so a run can be repeated exactly.
//
// Times of intervals are seconds from the start of the recording (the bag's first message).
// Intervals select the parts of the recording that are processed; the selected sweeps form
// ONE trajectory in one map frame, and the jump over a gap between two intervals is bridged
// like a loss (re-registration against the map) when loss detection is on.
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::slam {

struct SlamInterval {
  double from = 0.0;  // [s] from the recording start
  double to = 0.0;    // [s] from the recording start, > from
};

struct SlamConfig {
  // --- The window's fields (Figure 4) ---
  std::string processName;          // free text, shown in reports
  std::string bagPath;              // the recording (ROS bag v2.0)
  std::string rigPath;              // rover-2d: rig file naming the scanners' extrinsics
                                    // (docs/rig.md); empty: the bag's /tf_static, else
                                    // rig.json beside the bag, else the seed-003 build's
  std::string profile = "backpack-vlp16";  // rig profile; only backpack-vlp16 is implemented
  std::string topic;                // PointCloud2 topic; empty: the bag's only one
  bool useImu = true;               // gyro-aided prediction and de-skew when the bag has an IMU
  std::string imuTopic;             // sensor_msgs/Imu topic; empty: the bag's only one
  std::vector<SlamInterval> intervals;  // empty: the whole recording
  bool skipFirstInterval = false;   // drop the first interval (after the fixed split)
  double fixedInterval = 0.0;       // [s] split the selection into parts of this length; 0 off
  bool lossDetection = false;       // automatic loss detection and recovery

  // --- Sensor ---
  double minRange = 0.8;   // [m] closer points (the operator, the pole) are dropped
  double maxRange = 60.0;  // [m]

  // --- Step 1: coarse trajectory from per-ring features ---
  int coarseStride = 1;              // use every N-th sweep (1: every sweep, 10 Hz)
  int curvatureHalfWindow = 5;       // points on each side along a ring
  double planarCurvature = 0.02;     // curvature below which a point is a planar candidate
  double angularCurvature = 0.15;    // curvature above which a point is an angular candidate
  int planarNeighbours = 20;         // neighbours that must share the plane (seed: >= 20)
  int featuresPerSector = 12;        // planar features kept per ring sector (6 sectors)
  double normalRadius = 0.8;         // [m] neighbourhood of the PCA normals
  double coarseMapVoxel = 0.5;       // [m] voxel of the feature map
  double coarseMaxCorrespondence = 0.5;  // [m]
  int coarseIterations = 10;

  // --- Step 2: refinement with all points against the local map ---
  double denseVoxel = 0.1;           // [m] sensor-frame downsampling of every sweep
  double refineVoxel = 0.35;         // [m] points registered per sweep (from the dense set)
  double mapVoxel = 0.5;             // [m] voxel of the local map
  int mapPointsPerVoxel = 20;
  double mapRadius = 40.0;           // [m] map voxels farther than this are dropped
  double refineWindow = 5.0;         // [s] refinement window (map pruning, report rows)
  double refineMaxCorrespondence = 0.5;  // [m]
  int refineIterations = 10;
  double robustKernel = 0.1;         // [m] scale of the Geman-McClure weight

  // --- Automatic loss detection ---
  double maxVerticalJump = 0.3;      // [m] between consecutive sweeps
  double maxSpeed = 3.0;             // [m/s] walking operator
  double maxAcceleration = 25.0;     // [m/s^2]
  double maxAngularSpeed = 3.0;      // [rad/s]
  double maxGap = 0.5;               // [s] between consecutive sweeps
  double minConstraint = 0.005;      // smallest eigenvalue of the translation Hessian per match
  double minFitness = 0.5;           // share of points matched within the correspondence gate
  double recoveryMaxCorrespondence = 2.0;  // [m] wider search when re-registering
  int recoveryBufferSweeps = 5;      // lost sweep + the next ones registered together (1: alone)
  double recoveryMaxRange = 25.0;    // [m] passthrough of the lost buffer before recovery
  int recoverySorNeighbours = 8;     // SOR of the lost buffer: neighbours per point
  double recoverySorStdDev = 1.0;    // SOR: drop beyond mean + this many std devs
  double recoveryMlsRadius = 0.3;    // [m] MLS: project onto the plane of neighbours within

  // --- Outputs ---
  bool levelMap = true;              // outputs in a levelled frame, z = 0 on the floor
  double cloudVoxel = 0.02;          // [m] voxel of cloud.ply (one point per voxel)
  // Reflection ghosts (filters/Reflections.hpp): points that are only the mirror image of a
  // surface seen directly, behind glass, go to reflections.ply instead of cloud.ply. Off:
  // cloud.ply keeps every point (the raw cloud).
  bool removeReflections = true;
  double reflectionTolerance = 0.12;  // [m] mirror image to a directly seen point
  double keyframeDistance = 1.0;     // [m] a new pose-tree node after this much motion
  double keyframeAngleDeg = 15.0;    // [deg] or after this much rotation

  Status validate() const;  // one sentence naming the first bad field
};

std::string toJson(const SlamConfig& config);  // pretty-printed JSON object
// Missing keys keep their defaults; unknown keys and wrong types are errors. A whole
// report.json is accepted too: its "parameters" object is read.
Result<SlamConfig> slamConfigFromJson(const std::string& text);

// "12.5:30" -> {12.5, 30}; an Invalid error naming the text otherwise.
Result<SlamInterval> parseInterval(const std::string& text);

}  // namespace traverse::slam
