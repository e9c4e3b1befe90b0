#include "changes/Registration.hpp"

#include <cmath>

#include "slam/Icp.hpp"
#include "slam/VoxelMap.hpp"

namespace traverse::changes {

Status RegistrationSettings::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(thinning) || thinning > 5) return Error::invalid("registration thinning must be in (0, 5] m");
  if (!positive(mapVoxel) || mapVoxel > 5) return Error::invalid("registration map voxel must be in (0, 5] m");
  if (!positive(coarseGate) || !positive(fineGate) || fineGate > coarseGate) {
    return Error::invalid("registration gates must be positive, the fine one at most the coarse one");
  }
  if (!positive(kernel)) return Error::invalid("registration kernel must be positive");
  if (iterations < 1 || iterations > 1000) return Error::invalid("registration iterations must be 1 to 1000");
  if (!(minFitness >= 0 && minFitness <= 1)) return Error::invalid("registration minimum fitness must be in [0, 1]");
  if (threads < 1) return Error::invalid("registration threads must be at least 1");
  return {};
}

Result<Registration> registerEpochs(const Epoch& a, const Epoch& b,
                                    const Eigen::Isometry3d& initial,
                                    const RegistrationSettings& s, const Progress& progress) {
  if (auto st = s.validate(); !st) return st.error();
  if (a.cloud.empty() || b.cloud.empty()) return Error::invalid("both epochs need points to register");
  // Everything in A's local frame (floats near the data): B's points shifted by the origins.
  const Eigen::Vector3d o = a.cloud.origin;
  const Eigen::Translation3d toLocal(-o), toWorld(o);
  slam::SweepPoints mapPoints;
  mapPoints.points = a.cloud.positions;
  slam::VoxelMap map(s.mapVoxel, 20);
  map.insert(slam::voxelDownsample(mapPoints, s.thinning * 0.5), Eigen::Isometry3d::Identity());
  progress.report(0.3, "registering B to A");
  if (progress.cancelled()) return Error::cancelled();

  slam::SweepPoints source;
  const Eigen::Vector3f shift = (b.cloud.origin - o).cast<float>();
  source.points.reserve(b.cloud.size());
  for (const auto& p : b.cloud.positions) source.points.push_back(p + shift);
  source = slam::voxelDownsample(source, s.thinning);

  slam::IcpSettings icp;
  icp.maxIterations = s.iterations;
  icp.kernel = s.kernel;
  icp.threads = s.threads;
  icp.maxCorrespondence = s.coarseGate;
  icp.pointGate = s.coarseGate;
  Eigen::Isometry3d T = toLocal * initial * toWorld;
  T = slam::registerToMap(source, map, T, icp).pose;
  progress.report(0.6, "registering B to A");
  if (progress.cancelled()) return Error::cancelled();
  icp.maxCorrespondence = s.fineGate;
  icp.pointGate = s.fineGate;
  const auto fine = slam::registerToMap(source, map, T, icp);
  if (fine.fitness < s.minFitness) {
    return Error::invalid("the epochs do not overlap enough to register (" +
                          std::to_string(static_cast<int>(std::lround(100 * fine.fitness))) +
                          " % of B within " + std::to_string(s.fineGate) +
                          " m of A after ICP); are they the same place, and do they start at the same pose?");
  }
  // The RMSE of the stable structure: point-to-plane residuals (point-to-point where A's
  // cell has no plane) of B's points within two kernels of A; changed parts lie farther.
  const Eigen::Matrix3f R = fine.pose.linear().cast<float>();
  const Eigen::Vector3f t = fine.pose.translation().cast<float>();
  const float inlier = static_cast<float>(2 * s.kernel);
  double sum = 0;
  std::size_t n = 0;
  for (const auto& p : source.points) {
    const Eigen::Vector3f q = R * p + t;
    const auto hit = map.nearest(q, inlier);
    if (!hit.found) continue;
    const float d = hit.normal.squaredNorm() > 0.5f ? std::abs(hit.normal.dot(q - hit.point))
                                                   : (q - hit.point).norm();
    if (d > inlier) continue;
    sum += static_cast<double>(d) * d;
    ++n;
  }
  Registration r;
  r.T_a_b = toWorld * fine.pose * toLocal;
  r.rmse = n ? std::sqrt(sum / static_cast<double>(n)) : fine.rmse;
  r.fitness = fine.fitness;
  progress.report(1.0, "registered");
  return r;
}

}  // namespace traverse::changes
