// Steps 1 and 2: sweep-to-local-map tracking with loss detection and recovery.
#include <algorithm>
#include <cmath>
#include <deque>
#include <iomanip>
#include <optional>
#include <sstream>

#include "slam/RecoveryFilter.hpp"
#include "slam/internal/SlamInternal.hpp"

namespace traverse::slam::internal {
namespace {

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// `motion` with its rotation replaced by the gyro's over [t0, t1] when the IMU covers it.
Eigen::Isometry3d withGyro(const Input& in, Eigen::Isometry3d motion, double t0, double t1) {
  if (in.imuTopic.empty() || !in.imu.covers(t0, t1)) return motion;
  motion.linear() = in.imu.rotation(t0, t1).toRotationMatrix();
  return motion;
}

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

// Initial guesses for re-registering a lost sweep. Extrapolating the last sweep's motion
// over a gap multiplies its noise (the gait's bounce and sway become metres and tens of
// degrees over a second), so the guesses are built from what a walker keeps: the floor (the
// last height), the heading (the gyro's rotation, or the last heading with a fan of turns
// without an IMU), and the walking speed of the last trusted seconds; plus every position
// within reach on a horizontal grid, ranked by how many points land on the map. The step's
// own seed comes first (step 2's is step 1's motion).
std::vector<Eigen::Isometry3d> Tracker::recoveryGuesses(const SweepPoints& probe,
                                                        const Eigen::Isometry3d& seed,
                                                        double dt) const {
  std::vector<Eigen::Isometry3d> guesses = {lastPose_ * seed};
  std::vector<Eigen::Matrix3d> rotations;
  if (!in_.imuTopic.empty() && in_.imu.covers(lastStamp_, lastStamp_ + dt)) {
    rotations.push_back(lastPose_.linear() *
                        in_.imu.rotation(lastStamp_, lastStamp_ + dt).toRotationMatrix());
  } else {
    // The turns a walker can make in dt (a corridor is symmetric: a turned-round pose can
    // match as well as the true one, so no wider fan than needed).
    const double maxTurn = kTurnRateDeg * dt + 15.0;
    for (double yawDeg : {0.0, 15.0, -15.0, 30.0, -30.0, 60.0, -60.0, 90.0, -90.0, 135.0,
                          -135.0, 180.0}) {
      if (std::abs(yawDeg) > maxTurn) continue;
      const Eigen::AngleAxisd yaw(yawDeg * M_PI / 180, Eigen::Vector3d::UnitZ());
      rotations.push_back(lastPose_.linear() * yaw.toRotationMatrix());
    }
  }
  Eigen::Vector3d velocity = trustedVelocity(0.5).value_or(lastVelocity_);
  velocity.z() = 0.0;
  auto at = [&](const Eigen::Vector3d& offset, const Eigen::Matrix3d& R) {
    Eigen::Isometry3d g = Eigen::Isometry3d::Identity();
    g.linear() = R;
    g.translation() = lastPose_.translation() + offset;
    return g;
  };
  for (const auto& R : rotations) {
    for (double share : {1.0, 0.0, 0.5, 1.5}) guesses.push_back(at(share * dt * velocity, R));
  }
  const double reach = std::min(kWalkingSpeed * dt + 0.5, kMaxSearchRadius);
  std::vector<std::pair<double, Eigen::Isometry3d>> ranked;
  for (double dx = -reach; dx <= reach + 1e-9; dx += kSearchStep) {
    for (double dy = -reach; dy <= reach + 1e-9; dy += kSearchStep) {
      if (dx * dx + dy * dy > reach * reach) continue;
      for (const auto& R : rotations) {
        const auto g = at(Eigen::Vector3d(dx, dy, 0.0), R);
        ranked.push_back({overlap(probe, g, static_cast<float>(kSearchStep)), g});
      }
    }
  }
  const std::size_t keep = std::min(kGridGuesses, ranked.size());
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(keep),
                    ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; i < keep; ++i) guesses.push_back(ranked[i].second);
  return guesses;
}

SweepPoints Tracker::lostBuffer(std::size_t k, const SweepPoints& deskewed,
                                std::size_t& count) const {
  SweepPoints merged = deskewed;
  merged.time.clear();
  count = 1;
  if (c_.recoveryBufferSweeps <= 1) return merged;
  VoxelMap local(p_.mapVoxel, p_.perVoxel);
  local.insert(deskewed, Eigen::Isometry3d::Identity());
  // Each next sweep is seeded by the previous one's pose turned by the gyro (no translation:
  // after a loss the last motion is not to be trusted) and must match the buffer so far.
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();  // sweep middle in sweep k's middle
  double previous = in_.sweeps[k].stamp;
  for (std::size_t j = k + 1; j < in_.sweeps.size() &&
                              count < static_cast<std::size_t>(c_.recoveryBufferSweeps);
       ++j) {
    const Sweep& s = in_.sweeps[j];
    if (s.stamp - previous > 1.5 * in_.period) break;  // a gap ends the buffer
    const Eigen::Isometry3d spin =
        withGyro(in_, Eigen::Isometry3d::Identity(), s.stamp, s.stamp + in_.period);
    const SweepPoints mid = deskew(source_(s), spin, in_.period, 0.5);
    const Eigen::Isometry3d turn =
        withGyro(in_, Eigen::Isometry3d::Identity(), previous, s.stamp);
    const auto r = registerToMap(mid, local, M * turn, p_.icp);
    if (r.fitness < c_.minFitness) break;
    M = r.pose;
    local.insert(mid, M);
    const Eigen::Isometry3f Mf = M.cast<float>();
    for (std::size_t i = 0; i < mid.size(); ++i) {
      merged.points.push_back(Mf * mid.points[i]);
      if (!mid.normals.empty()) merged.normals.push_back(Mf.linear() * mid.normals[i]);
    }
    if (merged.normals.size() != merged.points.size()) merged.normals.clear();
    previous = s.stamp;
    ++count;
  }
  return merged;
}

IcpResult Tracker::recover(std::size_t k, const SweepPoints& deskewed,
                           const Eigen::Isometry3d& seed, double dt, std::string& reasonLeft,
                           std::size_t& buffered) const {
  // The lost poses' buffer, filtered (passthrough, SOR and MLS: the search must not lock onto
  // far, stray or noisy points), is searched for against the map of the trusted sweeps.
  const SweepPoints buffer = lostBuffer(k, deskewed, buffered);
  RecoveryFilterSettings f;
  f.maxRange = c_.recoveryMaxRange;
  f.sorNeighbours = c_.recoverySorNeighbours;
  f.sorStdDev = c_.recoverySorStdDev;
  f.mlsRadius = c_.recoveryMlsRadius;
  const SweepPoints filtered = filterForRecovery(buffer, f);
  const SweepPoints coarse = voxelDownsample(filtered, 2 * p_.mapVoxel);
  IcpSettings wide = p_.icp;
  wide.maxCorrespondence = c_.recoveryMaxCorrespondence;
  wide.maxIterations = 15;
  std::vector<std::pair<double, Eigen::Isometry3d>> ranked;
  for (const auto& guess : recoveryGuesses(coarse, seed, dt)) {
    // The wide search's metre-wide pairs let floor points pair with the ceiling: the height
    // stays the guess's (the walker's floor) and is left to the final fit. Results are ranked
    // by the share of points within a tight gate: the wide fitness counts every pair within
    // metres and cannot tell aliases apart.
    auto r = registerFromStart(coarse, guess, wide);
    r.pose.translation().z() = guess.translation().z();
    const double score = overlap(coarse, r.pose, static_cast<float>(kRecoveryGate));
    ranked.push_back({score, r.pose});
  }
  std::sort(ranked.begin(), ranked.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  // The final fit uses every point of the buffer, then of the lost sweep alone (the filters
  // served the search, the buffer the constraint; the pose is the sweep's own); a plausible
  // result beats a better-fitting implausible one.
  IcpResult best;
  best.fitness = -1;
  bool bestPlausible = false;
  for (std::size_t i = 0; i < std::min<std::size_t>(kFinalFits, ranked.size()); ++i) {
    Eigen::Isometry3d start = ranked[i].second;
    if (buffered > 1) start = registerFromStart(buffer, start, p_.icp).pose;
    const auto r = registerFromStart(deskewed, start, p_.icp);
    const bool plausible = implausible(r.pose, dt, r, false).empty();
    if ((plausible && !bestPlausible) ||
        (plausible == bestPlausible && r.fitness - r.rmse > best.fitness - best.rmse)) {
      best = r;
      bestPlausible = plausible;
    }
  }
  reasonLeft = implausible(best.pose, dt, best, false);
  return best;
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

// Step 1 (coarse) registers features against a coarse map with a second de-skew pass; step 2
// registers all points against the dense map once, de-skewed by the coarse trajectory.
StepParams stepParams(const SlamConfig& c, bool coarse) {
  StepParams p;
  p.coarse = coarse;
  p.deskewPasses = coarse ? 1 : 0;
  p.icp.maxCorrespondence = coarse ? c.coarseMaxCorrespondence : c.refineMaxCorrespondence;
  p.icp.maxIterations = coarse ? c.coarseIterations : c.refineIterations;
  p.icp.kernel = c.robustKernel;
  p.icp.minConstraint = c.minConstraint;
  p.mapVoxel = coarse ? c.coarseMapVoxel : c.mapVoxel;
  p.perVoxel = c.mapPointsPerVoxel;
  return p;
}

SweepPoints featurePoints(const Sweep& s) {
  SweepPoints out = s.planar;
  out.points.insert(out.points.end(), s.angular.points.begin(), s.angular.points.end());
  out.time.insert(out.time.end(), s.angular.time.begin(), s.angular.time.end());
  out.normals.insert(out.normals.end(), s.angular.normals.begin(), s.angular.normals.end());
  return out;
}

// Step 2 registers all points (voxel-downsampled) together with the step-1 features.
SweepPoints refineSource(const Sweep& s) {
  SweepPoints out = s.refine;
  out.points.insert(out.points.end(), s.planar.points.begin(), s.planar.points.end());
  out.time.insert(out.time.end(), s.planar.time.begin(), s.planar.time.end());
  out.normals.clear();
  return out;
}

// Motion of the coarse trajectory from t0 to t1, when both are inside it.
bool coarseMotion(const Trajectory& coarse, double t0, double t1, Eigen::Isometry3d& out) {
  auto a = coarse.at(t0), b = coarse.at(t1);
  if (!a || !b) return false;
  out = a->transform().inverse() * b->transform();
  return true;
}

}  // namespace

Result<TrackOutput> trackCoarse(const Input& in, const SlamConfig& c,
                                std::vector<SlamLoss>& losses, const Progress& progress) {
  Tracker tracker(in, c, stepParams(c, true), featurePoints, losses);
  TrackOutput out;
  const std::size_t n = in.sweeps.size();
  out.poses.resize(n, Eigen::Isometry3d::Identity());
  out.tracked.resize(n, false);
  out.icp.resize(n);
  double lastPrune = in.sweeps.front().stamp;
  for (std::size_t k = 0; k < n; ++k) {
    if (k % static_cast<std::size_t>(c.coarseStride) != 0 && k + 1 != n) continue;
    if (progress.cancelled()) return Error::cancelled();
    progress.report(static_cast<double>(k) / static_cast<double>(n), "step 1: coarse trajectory");
    const double dt = tracker.started() ? in.sweeps[k].stamp - tracker.lastStamp() : 0.0;
    const double t = in.sweeps[k].stamp;
    const auto seed =
        withGyro(in, scaleMotion(tracker.lastMotion(), dt / in.period), t - dt, t);
    const auto skew = withGyro(in, tracker.lastMotion(), t, t + in.period);
    out.icp[k] = tracker.track(k, featurePoints(in.sweeps[k]), seed, skew);
    tracker.insertIntoMap(in.sweeps[k].dense);
    out.poses[k] = tracker.lastPose();
    out.tracked[k] = true;
    if (in.sweeps[k].stamp - lastPrune > c.refineWindow) {
      tracker.map().removeFar(tracker.lastPose().translation(), c.mapRadius);
      lastPrune = in.sweeps[k].stamp;
    }
  }
  return out;
}

Result<TrackOutput> trackRefine(const Input& in, const SlamConfig& c, const Trajectory& coarse,
                                std::vector<SlamLoss>& losses, const Progress& progress) {
  Tracker tracker(in, c, stepParams(c, false), refineSource, losses);
  TrackOutput out;
  const std::size_t n = in.sweeps.size();
  out.poses.resize(n);
  out.tracked.resize(n, true);
  out.icp.resize(n);
  SlamWindow window;
  auto closeWindow = [&](double end) {
    if (window.sweeps == 0) return;
    window.to = end - in.recordingStart;
    window.meanRmse /= static_cast<double>(window.sweeps);
    window.meanFitness /= static_cast<double>(window.sweeps);
    out.windows.push_back(window);
    tracker.map().removeFar(tracker.lastPose().translation(), c.mapRadius);
  };
  double windowStart = in.sweeps.front().stamp;
  window.from = windowStart - in.recordingStart;
  window.minConstraint = 1e9;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& s = in.sweeps[k];
    if (s.stamp - windowStart >= c.refineWindow) {
      closeWindow(s.stamp);
      window = SlamWindow{};
      windowStart = s.stamp;
      window.from = s.stamp - in.recordingStart;
      window.minConstraint = 1e9;
    }
    if (progress.cancelled()) return Error::cancelled();
    progress.report(static_cast<double>(k) / static_cast<double>(n), "step 2: refinement");
    Eigen::Isometry3d seed, skew;
    const double dt = tracker.started() ? s.stamp - tracker.lastStamp() : 0.0;
    if (!tracker.started() || !coarseMotion(coarse, tracker.lastStamp(), s.stamp, seed)) {
      seed = scaleMotion(tracker.lastMotion(), dt / in.period);
    }
    if (!coarseMotion(coarse, s.stamp, s.stamp + in.period, skew) &&
        !coarseMotion(coarse, s.stamp - in.period, s.stamp, skew)) {
      skew = tracker.lastMotion();
    }
    skew = withGyro(in, skew, s.stamp, s.stamp + in.period);
    out.icp[k] = tracker.track(k, refineSource(s), seed, skew);
    tracker.insertIntoMap(s.dense);
    out.poses[k] = tracker.lastPose();
    if (k > 0) {
      ++window.sweeps;
      window.meanRmse += out.icp[k].rmse;
      window.meanFitness += out.icp[k].fitness;
      window.minConstraint = std::min(window.minConstraint, out.icp[k].constraint);
    }
  }
  closeWindow(in.sweeps.back().stamp + in.period);
  return out;
}

}  // namespace traverse::slam::internal
