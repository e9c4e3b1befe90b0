#pragma once
// The backpack SLAM's sweep-to-local-map tracker (internal): one step's state, used by
// trackCoarse and trackRefine (Tracking.cpp). Tracker.cpp holds the tracking and loss
// detection, TrackerRecovery.cpp the re-registration of lost sweeps. Not thread-safe.
#include <Eigen/Geometry>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "slam/VoxelMap.hpp"
#include "slam/internal/SlamInternal.hpp"

namespace traverse::slam::internal {

// v with `digits` decimals (for loss reasons).
std::string fixed(double v, int digits);

// `motion` with its rotation replaced by the gyro's over [t0, t1] when the IMU covers it.
Eigen::Isometry3d withGyro(const Input& in, Eigen::Isometry3d motion, double t0, double t1);

struct StepParams {
  bool coarse = true;
  IcpSettings icp;
  double mapVoxel = 0.5;
  int perVoxel = 20;
  int deskewPasses = 1;
};

// One step's state: the local map, the poses so far and the last motion per sweep period.
class Tracker {
 public:
  // `source` gives the points this step registers of a sweep (the lost buffer is made of
  // the same points as the tracked sweeps).
  using Source = std::function<SweepPoints(const Sweep&)>;
  Tracker(const Input& in, const SlamConfig& c, StepParams p, Source source,
          std::vector<SlamLoss>& losses)
      : in_(in), c_(c), p_(p), source_(std::move(source)), losses_(losses),
        map_(p.mapVoxel, p.perVoxel) {}

  // Registers sweep k (raw points `source`) seeded by `seed` (motion from the last tracked
  // sweep) and deskewed with `deskewMotion` (motion over one sweep period).
  IcpResult track(std::size_t k, const SweepPoints& source, const Eigen::Isometry3d& seed,
                  const Eigen::Isometry3d& deskewMotion);
  // Adds the last tracked sweep, deskewed with the motion its registration used.
  void insertIntoMap(const SweepPoints& raw) {
    map_.insert(deskew(raw, usedMotion_, in_.period), lastPose_);
  }

  bool started() const { return started_; }
  const Eigen::Isometry3d& lastPose() const { return lastPose_; }
  const Eigen::Isometry3d& lastMotion() const { return lastMotion_; }
  double lastStamp() const { return lastStamp_; }
  VoxelMap& map() { return map_; }

 private:
  std::string implausible(const Eigen::Isometry3d& pose, double dt, const IcpResult& icp,
                          bool withAcceleration) const;
  IcpResult recover(std::size_t k, const SweepPoints& deskewed, const Eigen::Isometry3d& seed,
                    double dt, std::string& reasonLeft, std::size_t& buffered) const;
  // The lost sweep k (`deskewed`, its middle frame) and the sweeps after it, registered to
  // one another, as one cloud in sweep k's middle frame; `count` sweeps went in.
  SweepPoints lostBuffer(std::size_t k, const SweepPoints& deskewed, std::size_t& count) const;
  std::vector<Eigen::Isometry3d> recoveryGuesses(const SweepPoints& probe,
                                                 const Eigen::Isometry3d& seed,
                                                 double dt) const;
  double overlap(const SweepPoints& mid, const Eigen::Isometry3d& start, float gate) const;
  void noteDegenerate(const Sweep& sweep, const IcpResult& icp);
  // Along a degenerate match's weak axis the pose follows the walking speed of the last
  // trusted sweeps (kSpeedWindow seconds), not the last sweep's motion: one sweep's
  // velocity is noisy (±0.4 m/s in a corridor) and holding it for seconds drifts metres.
  void holdWeakAxis(IcpResult& icp, double dt) const;
  void rememberTrusted(double stamp, const Eigen::Vector3d& position);
  // Mean velocity over the trusted window; none while it spans less than minSpan [s].
  std::optional<Eigen::Vector3d> trustedVelocity(double minSpan) const;
  // A fast turn the gyro measured too is real motion: the rotation from the last pose to
  // `pose` is within 3 degrees of the gyro's over the same time.
  bool gyroAgrees(const Eigen::Isometry3d& pose, double dt) const {
    if (in_.imuTopic.empty() || !in_.imu.covers(lastStamp_, lastStamp_ + dt)) return false;
    const Eigen::Quaterniond measured((lastPose_.inverse() * pose).linear());
    return measured.angularDistance(in_.imu.rotation(lastStamp_, lastStamp_ + dt)) <
           3.0 * M_PI / 180.0;
  }

  // ICP of mid-sweep points from a sweep-start guess; the result is the sweep-start pose.
  IcpResult registerFromStart(const SweepPoints& mid, const Eigen::Isometry3d& start,
                              const IcpSettings& s) const {
    auto r = registerToMap(mid, map_, start * mid_, s);
    r.pose = r.pose * mid_.inverse();
    return r;
  }

  const Input& in_;
  const SlamConfig& c_;
  Eigen::Isometry3d mid_ = Eigen::Isometry3d::Identity();  // sweep start -> middle
  Eigen::Isometry3d usedMotion_ = Eigen::Isometry3d::Identity();  // last deskew motion
  StepParams p_;
  Source source_;
  std::vector<SlamLoss>& losses_;
  VoxelMap map_;
  static constexpr int kWarmUpSweeps = 5;  // a map of fewer sweeps is not judged degenerate
  int tracked_ = 0;
  bool started_ = false;
  bool degenerateLoss_ = false;       // losses_[degenerateIndex_] is an open stretch
  std::size_t degenerateIndex_ = 0;
  double lastDegenerate_ = 0.0;
  static constexpr double kSpeedWindow = 2.0;  // [s]
  // Re-registration search: how far a walker gets (plus a margin), on a grid of kSearchStep.
  static constexpr double kWalkingSpeed = 1.6;      // [m/s]
  static constexpr double kMaxSearchRadius = 6.0;   // [m]
  static constexpr double kSearchStep = 0.5;        // [m]
  static constexpr std::size_t kGridGuesses = 6;
  static constexpr double kRecoveryGate = 0.25;     // [m]
  static constexpr double kTurnRateDeg = 90.0;      // [deg/s] a walker's turn, at most
  static constexpr std::size_t kFinalFits = 5;      // full ICPs from the best-ranked guesses
  std::deque<std::pair<double, Eigen::Vector3d>> trusted_;  // stamp, position
  Eigen::Isometry3d lastPose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d lastMotion_ = Eigen::Isometry3d::Identity();  // over one period
  Eigen::Vector3d lastVelocity_ = Eigen::Vector3d::Zero();          // [m/s]
  double lastStamp_ = 0.0;
};

}  // namespace traverse::slam::internal
