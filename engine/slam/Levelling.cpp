#include "slam/Levelling.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>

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

}  // namespace

Levelling levelMap(const std::vector<const SweepPoints*>& sweeps,
                   const std::vector<Eigen::Isometry3d>& poses, const std::vector<double>& stamps,
                   double period, const ImuTrack* imu) {
  Levelling out;
  if (poses.empty()) return out;
  bool hasImu = false;
  const Eigen::Vector3d up0 = imuUp(poses, stamps, period, imu, hasImu);
  // Candidate floor points: below the lowest sensor position by more than half a metre.
  double lowest = 1e300;
  for (const auto& T : poses) lowest = std::min(lowest, up0.dot(T.translation()));
  std::vector<Eigen::Vector3d> below;
  const std::size_t step = std::max<std::size_t>(1, sweeps.size() / 200);
  for (std::size_t k = 0; k < sweeps.size(); k += step) {
    for (const auto& p : sweeps[k]->points) {
      const Eigen::Vector3d q = poses[k] * p.cast<double>();
      if (up0.dot(q) < lowest - 0.5) below.push_back(q);
    }
  }
  Eigen::Vector3d up = up0;
  Plane floor;
  if (below.size() > 1000) {
    // 10 cm bins of height: the floor is the lowest well-filled one (a table top or a
    // step can be denser in a narrow bin, and a residual tilt spreads the floor over a few).
    std::map<long, std::size_t> bins;
    for (const auto& q : below) ++bins[std::lround(std::floor(up0.dot(q) / 0.1))];
    std::size_t most = 0;
    for (const auto& [bin, count] : bins) most = std::max(most, count);
    long floorBin = bins.begin()->first;
    for (const auto& [bin, count] : bins) {
      if (count >= most * 3 / 10) {
        floorBin = bin;
        break;
      }
    }
    floor.normal = up0;
    floor.offset = (floorBin + 0.5) * 0.1;
    for (double band : {0.30, 0.10, 0.05, 0.03, 0.03}) floor = refit(below, floor, band);
    if (floor.inliers > 1000 && angleDeg(floor.normal, up0) < 5.0) {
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
