// The tracker's re-registration of a lost sweep: guesses, the lost buffer, the search.
#include <algorithm>
#include <cmath>

#include "slam/RecoveryFilter.hpp"
#include "slam/internal/Tracker.hpp"

namespace traverse::slam::internal {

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
    for (const auto& q : mid.points) merged.points.push_back(Mf * q);
    for (const auto& n : mid.normals) merged.normals.push_back(Mf.linear() * n);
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

}  // namespace traverse::slam::internal
