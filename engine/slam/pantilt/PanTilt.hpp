#pragma once
// SLAM Post-process for the static-pantilt profile (seed 001): stop-and-go scans.
//
//   auto result = slam::pantilt::run(config, "out/", progress);   // runSlam dispatches here
//
// 1. read     the scanner's PointCloud2 messages (one per station, or several per station:
//             messages between which the odometry did not move form one station) and the
//             odometry (nav_msgs/Odometry, else seed 001's "O,<cm>,<deg>" std_msgs/String
//             packets, dead-reckoned as the seed does: x += d cos a, y += d sin a).
// 2. place    each station by dead reckoning: the odometry's motion since the previous
//             station, applied to the previous station's refined pose.
// 3. refine   point-to-plane ICP in (x, y, yaw) of the station's cloud against every station
//             placed before it (PlanarIcp.hpp); a match with too few pairs, an unconstrained
//             direction or an implausible correction keeps the dead-reckoned pose, with a
//             Progress warning and a row in the report. Then two joint passes: every station
//             but the first again against all the others at their current poses (same checks).
// 4. output   trajectory.tum (one pose per station, stamped with the scan's first header
//             time), cloud.ply (all stations, cloudVoxel filter, poseId = station),
//             posetree.json (one node per station), report.json.
// Frames: the map frame is the scanner ("pantilt") frame at the first station; poses are
// T_map_pantilt. Uses config: bagPath, topic, intervals (a station is kept when its scan
// starts inside one), minRange, maxRange, cloudVoxel. Single job per call, one thread.
// Cancel: checked between stations; returns Error::cancelled() and writes nothing.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "slam/Slam.hpp"
#include "slam/SlamConfig.hpp"

namespace traverse::slam::pantilt {

struct StationScan {
  double start = 0.0;  // [s] header stamp of its first message
  double end = 0.0;    // [s] record time of its last message (the scan's end)
  std::size_t messages = 0;
  std::vector<Eigen::Vector3f> points;  // [m] scanner frame, range-filtered
  std::vector<float> intensity;         // per point (0 when the cloud has none)
  Eigen::Isometry3d odomPose = Eigen::Isometry3d::Identity();  // T_odom_pantilt, dead reckoned
};

struct StationInput {
  std::string topic;          // the scans
  std::string odometryTopic;  // empty: no odometry in the bag (stations start where the last
                              // one ended)
  double recordingStart = 0.0, recordingDuration = 0.0;  // [s]
  std::vector<StationScan> stations;  // time order
};

Result<StationInput> readStations(const SlamConfig& config, const Progress& progress);

Result<SlamResult> run(const SlamConfig& config, const std::string& outDir,
                       const Progress& progress = Progress::none());

}  // namespace traverse::slam::pantilt
