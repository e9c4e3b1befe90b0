#pragma once
// Timestamped SE(3) poses of a sensor frame in the world frame: T_world_sensor.
//
// Times are seconds (double; ROS header stamps as sec + nsec*1e-9). Poses are kept sorted by
// time; interpolation is linear in translation and slerp in rotation, and is only defined
// inside [startTime(), endTime()].
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse {

struct StampedPose {
  double time = 0.0;                                         // [s]
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();     // [m], sensor origin in world
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // world_from_sensor

  Eigen::Isometry3d transform() const;  // T_world_sensor
  static StampedPose fromTransform(double time, const Eigen::Isometry3d& T_world_sensor);
};

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<StampedPose> poses);  // sorts by time

  void add(const StampedPose& pose);  // keeps the order (amortised O(1) when appended in order)
  const std::vector<StampedPose>& poses() const { return poses_; }
  std::size_t size() const { return poses_.size(); }
  bool empty() const { return poses_.empty(); }
  const StampedPose& operator[](std::size_t i) const { return poses_[i]; }

  double startTime() const;
  double endTime() const;
  double pathLength() const;  // [m], sum of distances between consecutive poses

  // T_world_sensor at time t; an Invalid error outside [startTime, endTime].
  Result<StampedPose> at(double t) const;

 private:
  std::vector<StampedPose> poses_;
};

// TUM RGB-D format: one pose a line, "t tx ty tz qx qy qz qw"; '#' starts a comment.
Result<Trajectory> readTum(const std::string& path);
Status writeTum(const std::string& path, const Trajectory& trajectory);

// KITTI odometry format: 12 numbers a line (row-major 3x4 T_world_sensor), no times. When
// `timesPath` is given (one time a line, as KITTI's times.txt), times come from it; otherwise
// pose i gets time i * `period`.
Result<Trajectory> readKitti(const std::string& path, const std::string& timesPath = {},
                             double period = 0.1);
Status writeKitti(const std::string& path, const Trajectory& trajectory,
                  const std::string& timesPath = {});

}  // namespace traverse
