#pragma once
// An IMU rigidly fixed to the sensor frame, sampled from the ground-truth trajectory:
// angular velocity (body frame) and specific force (body frame, gravity included: a unit
// at rest reads +9.81 m/s^2 on z), each with white noise and a bias that starts at a random
// value and random-walks. Orientation is not provided (covariance[0] = -1, as ROS says).
// Defaults are those of a consumer MEMS unit (e.g. a Bosch BMI088 class device).
#include <cstdint>
#include <vector>

#include "core/Result.hpp"
#include "core/Trajectory.hpp"
#include "io/messages/Messages.hpp"

namespace traverse::sim {

struct ImuSettings {
  double rate = 200.0;              // [Hz]
  double gyroNoise = 0.003;         // [rad/s] 1-sigma per sample
  double gyroBias = 0.005;          // [rad/s] 1-sigma of the initial bias
  double gyroBiasWalk = 1e-4;       // [rad/s/sqrt(s)]
  double accelNoise = 0.03;         // [m/s^2] 1-sigma per sample
  double accelBias = 0.05;          // [m/s^2] 1-sigma of the initial bias
  double accelBiasWalk = 1e-3;      // [m/s^2/sqrt(s)]
  double gravity = 9.80665;         // [m/s^2]
  Status validate() const;
};

// IMU messages at `rate` over the trajectory's span (frame id `frameId`).
std::vector<msg::Imu> simulateImu(const Trajectory& world_from_sensor, const ImuSettings& s,
                                  std::uint64_t seed, const std::string& frameId);

}  // namespace traverse::sim
