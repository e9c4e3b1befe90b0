#pragma once
// Levelling the SLAM map (internal): the map frame the trackers produce is the first sweep's
// sensor frame, tilted as the operator carried the sensor. The outputs are written in a
// levelled frame instead: z up, z = 0 on the floor under the start, x and y at the first
// pose's position, the first pose's heading kept (the smallest rotation that levels).
//
// Up is found in two stages: the IMU's mean specific force rotated into the map (walking
// accelerations average out; the accelerometer's bias limits it to a few tenths of a degree),
// then the floor: the lowest of the near-horizontal planes (RANSAC) below the sensor that is
// at least 30 % as wide as the widest, the median of three RANSAC runs on other sample sets,
// refined by least-squares plane fits within a shrinking band. Buildings' floors are level
// to better than that bias. The points are the de-skewed sweeps placed by the poses.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "slam/ImuTrack.hpp"
#include "slam/VoxelMap.hpp"

namespace traverse::slam::internal {

struct Levelling {
  Eigen::Isometry3d T_level_map = Eigen::Isometry3d::Identity();
  std::string method;          // "floor", "imu" or "none"
  double tiltDeg = 0.0;        // [deg] rotation applied to level the map
  double imuToFloorDeg = 0.0;  // [deg] between the IMU's up and the floor's normal
  double sensorHeight = 0.0;   // [m] first pose above the floor (0 when no floor)
  std::size_t floorPoints = 0;
};

// `sweeps[k]` (sensor frame, raw: each point at its own time) is de-skewed with `motions[k]`
// (T_start_next over `period`, VoxelMap.hpp deskew) and placed by `poses[k]` (T_map_sensor at
// the sweep start); `stamps` are their header times and `period` the sweep period.
Levelling levelMap(const std::vector<const SweepPoints*>& sweeps,
                   const std::vector<Eigen::Isometry3d>& poses,
                   const std::vector<Eigen::Isometry3d>& motions, const std::vector<double>& stamps,
                   double period, const ImuTrack* imu);

}  // namespace traverse::slam::internal
