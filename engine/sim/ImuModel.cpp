#include "sim/ImuModel.hpp"

#include <cmath>
#include <random>

#include "sim/Random.hpp"

namespace traverse::sim {
Status ImuSettings::validate() const {
  if (!(rate > 0 && rate <= 2000)) return Error::invalid("the IMU rate must be in (0, 2000] Hz");
  if (gyroNoise < 0 || gyroBias < 0 || gyroBiasWalk < 0 || accelNoise < 0 || accelBias < 0 ||
      accelBiasWalk < 0) {
    return Error::invalid("IMU noise and bias figures must be >= 0");
  }
  return Status::success();
}

std::vector<msg::Imu> simulateImu(const Trajectory& traj, const ImuSettings& s,
                                  std::uint64_t seed, const std::string& frameId) {
  std::vector<msg::Imu> out;
  if (traj.size() < 3) return out;
  const double dt = 1.0 / s.rate;
  const double h = 0.005;  // [s] finite-difference step on the (smooth) trajectory
  std::mt19937_64 rng(mixSeed(seed, 0x1a0));
  std::normal_distribution<double> n01(0.0, 1.0);
  auto randomVector = [&](double sigma) -> Eigen::Vector3d {
    return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)) * sigma;
  };
  Eigen::Vector3d gyroBias = randomVector(s.gyroBias), accelBias = randomVector(s.accelBias);
  const double t0 = traj.startTime() + h, t1 = traj.endTime() - h;
  std::uint32_t seq = 0;
  for (double t = t0; t <= t1; t = t0 + dt * ++seq) {
    const auto ra = traj.at(t - h), rb = traj.at(t), rc = traj.at(t + h);
    if (!ra || !rb || !rc) break;
    const StampedPose a = *ra, b = *rb, c = *rc;
    const Eigen::Matrix3d R = b.rotation.toRotationMatrix();
    const Eigen::Vector3d accWorld = (a.translation - 2 * b.translation + c.translation) / (h * h);
    const Eigen::Vector3d force = R.transpose() * (accWorld + Eigen::Vector3d(0, 0, s.gravity));
    const Eigen::AngleAxisd delta(a.rotation.conjugate() * c.rotation);
    const Eigen::Vector3d omega = delta.axis() * (delta.angle() / (2 * h));
    gyroBias += randomVector(s.gyroBiasWalk * std::sqrt(dt));
    accelBias += randomVector(s.accelBiasWalk * std::sqrt(dt));
    const Eigen::Vector3d w = omega + gyroBias + randomVector(s.gyroNoise);
    const Eigen::Vector3d f = force + accelBias + randomVector(s.accelNoise);
    msg::Imu m;
    m.header.seq = seq;
    m.header.stamp = msg::Time::fromSec(t);
    m.header.frameId = frameId;
    m.orientationCovariance[0] = -1.0;
    m.angularVelocity = {w.x(), w.y(), w.z()};
    m.linearAcceleration = {f.x(), f.y(), f.z()};
    for (int i = 0; i < 3; ++i) {
      m.angularVelocityCovariance[i * 4] = s.gyroNoise * s.gyroNoise;
      m.linearAccelerationCovariance[i * 4] = s.accelNoise * s.accelNoise;
    }
    out.push_back(m);
  }
  return out;
}

}  // namespace traverse::sim
