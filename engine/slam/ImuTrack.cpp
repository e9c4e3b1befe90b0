#include "slam/ImuTrack.hpp"

#include <algorithm>

namespace traverse::slam {

ImuTrack::ImuTrack(std::vector<ImuSample> samples, const Eigen::Quaterniond& imuToSensor)
    : samples_(std::move(samples)) {
  std::sort(samples_.begin(), samples_.end(),
            [](const ImuSample& a, const ImuSample& b) { return a.time < b.time; });
  const Eigen::Matrix3d R = imuToSensor.normalized().toRotationMatrix();
  for (auto& s : samples_) {
    s.gyro = R * s.gyro;
    s.accel = R * s.accel;
  }
}

bool ImuTrack::covers(double t0, double t1, double maxHole) const {
  if (samples_.empty() || samples_.front().time > t0 || samples_.back().time < t1) return false;
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t0,
                             [](double t, const ImuSample& s) { return t < s.time; });
  double last = std::prev(it)->time;
  for (; it != samples_.end() && last < t1; ++it) {
    if (it->time - last > maxHole) return false;
    last = it->time;
  }
  return true;
}

Eigen::Quaterniond ImuTrack::rotation(double t0, double t1) const {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  if (samples_.size() < 2 || t1 <= t0) return q;
  // The sample at or before t0 holds until the next one.
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t0,
                             [](double t, const ImuSample& s) { return t < s.time; });
  if (it != samples_.begin()) --it;
  for (; it != samples_.end() && it->time < t1; ++it) {
    const auto next = std::next(it);
    const double a = std::max(t0, it->time);
    const double b = next == samples_.end() ? t1 : std::min(t1, next->time);
    if (b <= a) continue;
    const Eigen::Vector3d w = it->gyro * (b - a);
    const double angle = w.norm();
    if (angle > 1e-15) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle));
  }
  return q.normalized();
}

Eigen::Vector3d ImuTrack::meanAccel(double t0, double t1) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  auto it = std::lower_bound(samples_.begin(), samples_.end(), t0,
                             [](const ImuSample& s, double t) { return s.time < t; });
  for (; it != samples_.end() && it->time <= t1; ++it, ++n) sum += it->accel;
  return n > 0 ? Eigen::Vector3d(sum / n) : sum;
}

}  // namespace traverse::slam
