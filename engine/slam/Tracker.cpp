// The tracker: registration of each sweep against the local map and loss detection.
#include <cmath>
#include <iomanip>
#include <sstream>

#include "slam/internal/Tracker.hpp"

namespace traverse::slam::internal {

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

Eigen::Isometry3d withGyro(const Input& in, Eigen::Isometry3d motion, double t0, double t1) {
  if (in.imuTopic.empty() || !in.imu.covers(t0, t1)) return motion;
  motion.linear() = in.imu.rotation(t0, t1).toRotationMatrix();
  return motion;
}

std::string Tracker::implausible(const Eigen::Isometry3d& pose, double dt,
                                 const IcpResult& icp, bool withAcceleration) const {
  const Eigen::Vector3d d = pose.translation() - lastPose_.translation();
  const double angle = Eigen::AngleAxisd((lastPose_.inverse() * pose).linear()).angle();
  const Eigen::Vector3d v = d / dt;
  if (std::abs(d.z()) > c_.maxVerticalJump) {
    return "vertical jump of " + fixed(d.z(), 2) + " m between consecutive sweeps";
  }
  if (v.norm() > c_.maxSpeed) return "speed of " + fixed(v.norm(), 1) + " m/s";
  // The first check flags a fast turn; after re-registration, the gyro can confirm it.
  if (angle / dt > c_.maxAngularSpeed && (withAcceleration || !gyroAgrees(pose, dt))) {
    return "rotation rate of " + fixed(angle / dt, 1) + " rad/s";
  }
  if (withAcceleration && (v - lastVelocity_).norm() / dt > c_.maxAcceleration) {
    return "acceleration of " + fixed((v - lastVelocity_).norm() / dt, 1) + " m/s^2";
  }
  if (icp.fitness < c_.minFitness) {
    return "only " + fixed(100 * icp.fitness, 0) + " % of the points matched the map";
  }
  return {};
}

// Share of `mid` (points in the sweep-middle frame) within `gate` of the map when the
// sweep starts at `start`.
double Tracker::overlap(const SweepPoints& mid, const Eigen::Isometry3d& start,
                        float gate) const {
  if (mid.size() == 0) return 0.0;
  const Eigen::Isometry3f T = (start * mid_).cast<float>();
  std::size_t hits = 0;
  for (const auto& p : mid.points) hits += map_.nearest(T * p, gate).found ? 1 : 0;
  return static_cast<double>(hits) / static_cast<double>(mid.size());
}

// A match that leaves a translation axis unconstrained (a featureless corridor's length)
// kept the motion prediction along it. Consecutive such sweeps form one reported stretch.
void Tracker::noteDegenerate(const Sweep& sweep, const IcpResult& icp) {
  const double t = sweep.stamp - in_.recordingStart;
  if (degenerateLoss_ && losses_.size() == degenerateIndex_ + 1 &&
      sweep.stamp - lastDegenerate_ < 1.5 * in_.period) {
    auto& l = losses_[degenerateIndex_];
    l.duration = t - l.time;
    l.fitness = std::min(l.fitness, icp.fitness);
  } else {
    const Eigen::Vector3d a = icp.weakAxis;
    SlamLoss loss;
    loss.stamp = sweep.stamp;
    loss.time = t;
    loss.step = p_.coarse ? "coarse" : "refine";
    loss.reason = "degenerate match: no constraint along (" + fixed(a.x(), 2) + ", " +
                  fixed(a.y(), 2) + ", " + fixed(a.z(), 2) + ") (constraint " +
                  fixed(icp.constraint, 4) + "), held to the motion prediction";
    loss.recovered = true;
    loss.fitness = icp.fitness;
    losses_.push_back(loss);
    degenerateIndex_ = losses_.size() - 1;
    degenerateLoss_ = true;
  }
  lastDegenerate_ = sweep.stamp;
}

std::optional<Eigen::Vector3d> Tracker::trustedVelocity(double minSpan) const {
  if (trusted_.size() < 2) return std::nullopt;
  const auto& [t0, p0] = trusted_.front();
  const auto& [t1, p1] = trusted_.back();
  if (t1 - t0 < minSpan) return std::nullopt;
  return Eigen::Vector3d((p1 - p0) / (t1 - t0));
}

void Tracker::holdWeakAxis(IcpResult& icp, double dt) const {
  const auto velocity = trustedVelocity(0.5 * kSpeedWindow);
  if (!velocity) return;
  const Eigen::Vector3d predicted = lastPose_.translation() + *velocity * dt;
  const Eigen::Vector3d& a = icp.weakAxis;
  icp.pose.translation() += a * a.dot(predicted - icp.pose.translation());
}

void Tracker::rememberTrusted(double stamp, const Eigen::Vector3d& position) {
  trusted_.emplace_back(stamp, position);
  while (trusted_.size() > 2 && stamp - trusted_[1].first > kSpeedWindow) trusted_.pop_front();
}

IcpResult Tracker::track(std::size_t k, const SweepPoints& source, const Eigen::Isometry3d& seed,
                         const Eigen::Isometry3d& deskewMotion) {
  const auto& sweep = in_.sweeps[k];
  // Registration runs in the frame of the sweep's middle; poses are kept at its start.
  mid_ = interpolateMotion(deskewMotion, 0.5);
  usedMotion_ = deskewMotion;
  const SweepPoints deskewed = deskew(source, deskewMotion, in_.period, 0.5);
  IcpResult icp;
  if (!started_) {
    started_ = true;
    lastStamp_ = sweep.stamp;
    rememberTrusted(sweep.stamp, lastPose_.translation());
    icp.fitness = 1;
    icp.constraint = 1;
    return icp;
  }
  const double dt = sweep.stamp - lastStamp_;
  const bool gap = p_.coarse && dt > c_.maxGap;
  std::string reason;
  if (gap) {
    reason = "gap of " + fixed(dt, 2) + " s between consecutive sweeps";
  } else {
    icp = registerFromStart(deskewed, lastPose_ * seed, p_.icp);
    // Second pass: deskew again with the motion just measured (it ends at this sweep's
    // start, half a period from its middle, where the prediction was 1.5 periods old).
    for (int pass = 0; pass < p_.deskewPasses; ++pass) {
      const auto motion = withGyro(in_, scaleMotion(lastPose_.inverse() * icp.pose,
                                                    in_.period / dt),
                                   sweep.stamp, sweep.stamp + in_.period);
      mid_ = interpolateMotion(motion, 0.5);
      usedMotion_ = motion;
      icp = registerFromStart(deskew(source, motion, in_.period, 0.5), icp.pose, p_.icp);
    }
    reason = implausible(icp.pose, dt, icp, true);
  }
  if (!reason.empty()) {
    SlamLoss loss;
    loss.stamp = sweep.stamp;
    loss.time = sweep.stamp - in_.recordingStart;
    loss.step = p_.coarse ? "coarse" : "refine";
    loss.reason = reason;
    if (c_.lossDetection) {
      std::string left;
      std::size_t buffered = 0;
      icp = recover(k, deskewed, seed, dt, left, buffered);
      loss.recovered = left.empty();
      loss.reason += "; re-registered a buffer of " + std::to_string(buffered) + " sweep" +
                     (buffered == 1 ? "" : "s") + " against the trusted map";
      if (loss.recovered && reason.rfind("rotation rate", 0) == 0 &&
          gyroAgrees(icp.pose, dt)) {
        loss.reason += " (the gyro measured the same turn)";
      }
      if (!left.empty()) loss.reason += "; after re-registration: " + left;
    } else if (gap) {
      icp = registerFromStart(deskewed, lastPose_ * seed, p_.icp);
    }
    loss.fitness = icp.fitness;
    losses_.push_back(loss);
    degenerateLoss_ = false;
    trusted_.clear();
  } else if (icp.degenerateAxes > 0 && tracked_ >= kWarmUpSweeps) {
    holdWeakAxis(icp, dt);
    noteDegenerate(sweep, icp);
  } else {
    rememberTrusted(sweep.stamp, icp.pose.translation());
  }
  const Eigen::Isometry3d motion = lastPose_.inverse() * icp.pose;
  lastVelocity_ = (icp.pose.translation() - lastPose_.translation()) / dt;
  lastMotion_ = scaleMotion(motion, in_.period / dt);
  lastPose_ = icp.pose;
  lastStamp_ = sweep.stamp;
  ++tracked_;
  return icp;
}

}  // namespace traverse::slam::internal
