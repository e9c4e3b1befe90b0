// Steps 1 and 2: every sweep through a Tracker (slam/internal/Tracker.hpp), coarse then
// refined.
#include "slam/internal/SlamInternal.hpp"
#include "slam/internal/Tracker.hpp"

namespace traverse::slam::internal {
namespace {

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
