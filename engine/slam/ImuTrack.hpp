#pragma once
// The IMU samples of a recording, used by the SLAM to predict and de-skew rotations.
//
// Gyro rates are integrated between two times (piecewise constant between samples, each
// sample's rate holding until the next one) into the rotation R_t0_t1 of the IMU frame, which
// the SLAM takes to be the LiDAR frame rotated by `imuToSensor` (identity when the driver
// publishes both in one frame, as the simulated backpack does). Walking rotates the sensor
// by up to ~2 rad/s, so over a 0.1 s sweep the gyro's bias (~0.005 rad/s for a MEMS unit)
// errs by well under 0.1 mrad: it is not estimated.
#include <Eigen/Geometry>
#include <vector>

namespace traverse::slam {

struct ImuSample {
  double time = 0.0;                          // [s] header stamp
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // [rad/s] body frame
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // [m/s^2] specific force, body frame
};

class ImuTrack {
 public:
  ImuTrack() = default;
  // `samples` in any order; `imuToSensor` rotates IMU-frame vectors into the sensor frame.
  explicit ImuTrack(std::vector<ImuSample> samples,
                    const Eigen::Quaterniond& imuToSensor = Eigen::Quaterniond::Identity());

  bool empty() const { return samples_.empty(); }
  std::size_t size() const { return samples_.size(); }
  // True when samples span [t0, t1] with no hole longer than `maxHole` seconds.
  bool covers(double t0, double t1, double maxHole = 0.05) const;
  // Rotation of the sensor frame at t1 relative to t0 (R_t0_t1), from the gyro. Identity
  // outside the samples' span; call covers() first.
  Eigen::Quaterniond rotation(double t0, double t1) const;
  // Mean specific force over [t0, t1] in the sensor frame (gravity "up" when at rest).
  Eigen::Vector3d meanAccel(double t0, double t1) const;

 private:
  std::vector<ImuSample> samples_;  // time order, rotated into the sensor frame
};

}  // namespace traverse::slam
