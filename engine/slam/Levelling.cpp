#include "slam/Levelling.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <unordered_map>
#include <unordered_set>

namespace traverse::slam::internal {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * kRadToDeg;
}

// Up in the map frame from the accelerometer, or the map's z without an IMU.
Eigen::Vector3d imuUp(const std::vector<Eigen::Isometry3d>& poses,
                      const std::vector<double>& stamps, double period, const ImuTrack* imu,
                      bool& found) {
  found = false;
  if (imu == nullptr || imu->empty()) return Eigen::Vector3d::UnitZ();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < poses.size(); ++k) {
    if (!imu->covers(stamps[k], stamps[k] + period, 0.2)) continue;
    sum += poses[k].linear() * imu->meanAccel(stamps[k], stamps[k] + period);
  }
  if (sum.norm() < 1e-6) return Eigen::Vector3d::UnitZ();
  found = true;
  return sum.normalized();
}

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;  // normal . p on the plane
  std::size_t inliers = 0;
};

// Least-squares plane of the points within `band` of `plane`; the normal keeps its side.
Plane refit(const std::vector<Eigen::Vector3d>& pts, const Plane& plane, double band) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  std::size_t n = 0;
  for (const auto& p : pts) {
    if (std::abs(plane.normal.dot(p) - plane.offset) > band) continue;
    mean += p;
    outer += p * p.transpose();
    ++n;
  }
  if (n < 100) return plane;
  mean /= static_cast<double>(n);
  const Eigen::Matrix3d cov = outer / static_cast<double>(n) - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  Plane out;
  out.normal = eig.eigenvectors().col(0);
  if (out.normal.dot(plane.normal) < 0) out.normal = -out.normal;
  out.offset = out.normal.dot(mean);
  out.inliers = n;
  return out;
}


// Planes within kMaxFloorTiltDeg of `up`, found greedily by RANSAC on a subsample of `pts`
// (seeded: the same map levels the same way), largest first, each removed before the next.
// A plane needs kMinPlanePoints inliers; the floor also needs kMinFloorCells of extent. Both
// are far below what a floor seen for a few seconds holds (the 8 s lab walk: ~2,500 points
// over ~160 cells), so the decision does not sit at the count a recording happens to give.
constexpr double kMaxFloorTiltDeg = 5.0;
constexpr double kPlaneBand = 0.03;       // [m] inlier distance of a horizontal plane
constexpr double kExtentCell = 0.5;       // [m] grid of a plane's horizontal extent
constexpr std::size_t kMaxPlanes = 6;
constexpr std::size_t kMinPlanePoints = 200;
constexpr std::size_t kMinFloorCells = 8;  // 2 m^2
constexpr unsigned kTrials = 3;            // independent RANSAC runs (sample sets)

struct Candidate {
  Plane plane;
  std::size_t cells = 0;  // kExtentCell cells of the horizontal grid holding its inliers
};

std::size_t extentCells(const std::vector<Eigen::Vector3d>& pts, const std::vector<char>& in,
                        const Eigen::Vector3d& up) {
  const Eigen::Vector3d u = up.unitOrthogonal(), v = up.cross(u);
  std::unordered_set<std::uint64_t> cells;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!in[i]) continue;
    const auto a = static_cast<int>(std::floor(u.dot(pts[i]) / kExtentCell));
    const auto b = static_cast<int>(std::floor(v.dot(pts[i]) / kExtentCell));
    cells.insert(packVoxel(a, b, 0));
  }
  return cells.size();
}

std::vector<Candidate> horizontalPlanes(std::vector<Eigen::Vector3d> pts,
                                        const Eigen::Vector3d& up, unsigned seed) {
  std::vector<Candidate> out;
  std::mt19937 rng(seed);
  const double cosMax = std::cos(kMaxFloorTiltDeg / kRadToDeg);
  while (out.size() < kMaxPlanes && pts.size() >= kMinPlanePoints) {
    std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
    // Hypotheses scored on a fixed random subset; the best refitted on all points.
    std::vector<std::size_t> subset(2000);
    for (auto& i : subset) i = pick(rng);
    Plane best;
    std::size_t bestCount = 0;
    for (int it = 0; it < 300; ++it) {
      const Eigen::Vector3d &a = pts[pick(rng)], &b = pts[pick(rng)], &c = pts[pick(rng)];
      Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() < 1e-6) continue;
      n.normalize();
      if (n.dot(up) < 0) n = -n;
      if (n.dot(up) < cosMax) continue;
      const double d = n.dot(a);
      std::size_t count = 0;
      for (std::size_t i : subset) count += std::abs(n.dot(pts[i]) - d) < kPlaneBand;
      if (count > bestCount) bestCount = count, best.normal = n, best.offset = d;
    }
    if (bestCount < 20) break;
    Plane plane = refit(pts, best, kPlaneBand);
    if (plane.inliers < kMinPlanePoints || plane.normal.dot(up) < cosMax) break;
    std::vector<char> in(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      in[i] = std::abs(plane.normal.dot(pts[i]) - plane.offset) < kPlaneBand;
    }
    out.push_back({plane, extentCells(pts, in, up)});
    std::size_t kept = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!in[i]) pts[kept++] = pts[i];
    }
    pts.resize(kept);
  }
  return out;
}

// The points lying on locally horizontal surfaces: per kSurfaceCell voxel, a covariance that
// is flat (thin along its normal), two-dimensional (a laser ring crossing a wall is a line
// at one height: it must not make a horizontal plane) and facing within kMaxFloorTiltDeg of
// `up`.
constexpr double kSurfaceCell = 0.3;  // [m]

std::vector<Eigen::Vector3d> horizontalSurfacePoints(const std::vector<Eigen::Vector3d>& pts,
                                                     const Eigen::Vector3d& up) {
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d c = (pts[i] / kSurfaceCell).array().floor();
    cells[packVoxel(static_cast<int>(c.x()), static_cast<int>(c.y()), static_cast<int>(c.z()))]
        .push_back(i);
  }
  const double cosMax = std::cos(kMaxFloorTiltDeg / kRadToDeg);
  std::vector<char> keep(pts.size(), 0);
  for (const auto& [key, idx] : cells) {
    if (idx.size() < 8) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t i : idx) mean += pts[i];
    mean /= static_cast<double>(idx.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i : idx) cov += (pts[i] - mean) * (pts[i] - mean).transpose();
    cov /= static_cast<double>(idx.size());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(cov);
    const Eigen::Vector3d l = eig.eigenvalues();  // ascending
    const bool flat = l(0) < 0.02 * 0.02 && l(0) < 0.1 * l(1);
    const bool spread = l(1) > 0.05 * 0.05;
    if (!flat || !spread || std::abs(eig.eigenvectors().col(0).dot(up)) < cosMax) continue;
    for (std::size_t i : idx) keep[i] = 1;
  }
  // In the input's order, not the hash table's: the RANSAC after it samples by index.
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (keep[i]) out.push_back(pts[i]);
  }
  return out;
}

// The floor of one RANSAC run: the lowest horizontal plane under `sensor` whose horizontal
// extent is at least 30 % of the widest one's. Table tops and counters can hold more points
// than a floor the lowest laser only reaches far away, but they are higher and rarely wider;
// a density criterion alone picked them. Without a plane the result has no cells.
Candidate lowestLargeFloor(const std::vector<Candidate>& planes, const Eigen::Vector3d& sensor) {
  std::size_t widest = 0;
  for (const auto& c : planes) widest = std::max(widest, c.cells);
  Candidate floor;
  double depth = -1e300;
  for (const auto& c : planes) {
    if (10 * c.cells < 3 * widest) continue;
    const double under = c.plane.normal.dot(sensor) - c.plane.offset;
    if (under > depth) depth = under, floor = c;
  }
  return floor;
}

// The floor of kTrials RANSAC runs on other sample sets, when most of them find one: the
// median by depth under `sensor`, so one unlucky sample set neither loses nor moves it.
Candidate floorOf(const std::vector<Eigen::Vector3d>& surface, const Eigen::Vector3d& up,
                  const Eigen::Vector3d& sensor) {
  std::vector<std::pair<double, Candidate>> floors;
  for (unsigned trial = 0; trial < kTrials; ++trial) {
    const Candidate c = lowestLargeFloor(horizontalPlanes(surface, up, 7 + trial), sensor);
    if (c.cells < kMinFloorCells) continue;
    floors.push_back({c.plane.normal.dot(sensor) - c.plane.offset, c});
  }
  if (2 * floors.size() <= kTrials) return {};
  std::sort(floors.begin(), floors.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  return floors[floors.size() / 2].second;
}
// Candidate floor points: below the lowest sensor position by more than half a metre, from
// up to 200 sweeps. Each sweep is de-skewed first (its points are raw, each at its own time):
// a carried sensor pitches by a degree or more within one sweep, and the floor, seen from
// 7.5 m on, moved by centimetres in its raw points (a thick, tilted floor that few patches
// passed as flat).
std::vector<Eigen::Vector3d> pointsBelow(const std::vector<const SweepPoints*>& sweeps,
                                         const std::vector<Eigen::Isometry3d>& poses,
                                         const std::vector<Eigen::Isometry3d>& motions,
                                         double period, const Eigen::Vector3d& up) {
  double lowest = 1e300;
  for (const auto& T : poses) lowest = std::min(lowest, up.dot(T.translation()));
  std::vector<Eigen::Vector3d> below;
  const std::size_t step = std::max<std::size_t>(1, sweeps.size() / 200);
  for (std::size_t k = 0; k < sweeps.size(); k += step) {
    for (const auto& p : deskew(*sweeps[k], motions[k], period).points) {
      const Eigen::Vector3d q = poses[k] * p.cast<double>();
      if (up.dot(q) < lowest - 0.5) below.push_back(q);
    }
  }
  return below;
}

}  // namespace

Levelling levelMap(const std::vector<const SweepPoints*>& sweeps,
                   const std::vector<Eigen::Isometry3d>& poses,
                   const std::vector<Eigen::Isometry3d>& motions, const std::vector<double>& stamps,
                   double period, const ImuTrack* imu) {
  Levelling out;
  if (poses.empty()) return out;
  bool hasImu = false;
  const Eigen::Vector3d up0 = imuUp(poses, stamps, period, imu, hasImu);
  const auto below = pointsBelow(sweeps, poses, motions, period, up0);
  Eigen::Vector3d up = up0;
  Plane floor;
  if (below.size() >= kMinPlanePoints) {
    const auto surface = horizontalSurfacePoints(below, up0);
    const Candidate found = floorOf(surface, up0, poses.front().translation());
    if (found.cells > 0) {
      floor = found.plane;
      for (double band : {0.10, 0.05, 0.03, 0.03}) floor = refit(surface, floor, band);
    }
    if (floor.inliers >= kMinPlanePoints && angleDeg(floor.normal, up0) < kMaxFloorTiltDeg) {
      up = floor.normal;
      out.method = "floor";
      out.floorPoints = floor.inliers;
      out.imuToFloorDeg = hasImu ? angleDeg(floor.normal, up0) : 0.0;
    }
  }
  if (out.method.empty()) out.method = hasImu ? "imu" : "none";
  const Eigen::Quaterniond R = Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ());
  out.tiltDeg = angleDeg(up, Eigen::Vector3d::UnitZ());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R.toRotationMatrix();
  const Eigen::Vector3d start = T.linear() * poses.front().translation();
  const double floorZ = out.method == "floor" ? floor.offset : start.z();
  T.translation() = Eigen::Vector3d(-start.x(), -start.y(), -floorZ);
  out.sensorHeight = out.method == "floor" ? start.z() - floorZ : 0.0;
  out.T_level_map = T;
  return out;
}

}  // namespace traverse::slam::internal
