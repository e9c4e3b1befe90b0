#include "slam/pantilt/PlanarIcp.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace traverse::slam::pantilt {
namespace {

std::uint64_t pack(long x, long y, long z) {
  const auto u = [](long v) { return static_cast<std::uint64_t>(v + (1L << 20)) & 0x1fffff; };
  return (u(x) << 42) | (u(y) << 21) | u(z);
}

Eigen::Isometry3d planarPose(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

struct Pairing {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  // information of (x, y, yaw)
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  Eigen::Matrix2d Hxy = Eigen::Matrix2d::Zero();  // unweighted n n^T of the pairs
  std::size_t pairs = 0;
  double squared = 0.0;
};

Pairing pairUp(const OrientedPoints& source, const OrientedPoints& target,
               const PointGrid& grid, const Eigen::Isometry3d& T, double gate,
               const PlanarIcpSettings& s) {
  Pairing p;
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const double k2 = s.kernel * s.kernel;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3f q = R * source.points[i] + t;
    const long j = grid.nearest(q, static_cast<float>(gate));
    if (j < 0) continue;
    const Eigen::Vector3f& n = target.normals[static_cast<std::size_t>(j)];
    if (n.dot(R * source.normals[i]) < s.normalAgreement) continue;
    const double horizontal = std::hypot(n.x(), n.y());
    if (horizontal < 0.3) continue;  // floor and ceiling say nothing about (x, y, yaw)
    const double r = n.dot(q - target.points[static_cast<std::size_t>(j)]);
    // d r / d(x, y, yaw) for a rotation about the map's z axis through the origin.
    const Eigen::Vector3d J(n.x(), n.y(), n.y() * q.x() - n.x() * q.y());
    const double w = k2 / ((k2 + r * r) * (k2 + r * r)) * k2;  // Geman-McClure
    p.H += w * J * J.transpose();
    p.g += w * J * r;
    p.Hxy += Eigen::Vector2d(n.x(), n.y()) * Eigen::Vector2d(n.x(), n.y()).transpose();
    p.squared += r * r;
    ++p.pairs;
  }
  return p;
}

}  // namespace

PointGrid::PointGrid(const std::vector<Eigen::Vector3f>& points, double cell)
    : points_(points), cell_(cell) {
  cells_.reserve(points.size() / 4 + 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    cells_[keyOf(points[i], 0, 0, 0)].push_back(static_cast<std::uint32_t>(i));
  }
}

std::uint64_t PointGrid::keyOf(const Eigen::Vector3f& p, int dx, int dy, int dz) const {
  return pack(static_cast<long>(std::floor(p.x() / cell_)) + dx,
              static_cast<long>(std::floor(p.y() / cell_)) + dy,
              static_cast<long>(std::floor(p.z() / cell_)) + dz);
}

long PointGrid::nearest(const Eigen::Vector3f& q, float radius) const {
  const int rings = static_cast<int>(std::ceil(radius / cell_));
  float best = radius * radius;
  long index = -1;
  for (int k = 0; k <= rings; ++k) {
    // Points in ring k are at least (k - 1) cells away: stop once the best is closer.
    if (index >= 0 && std::sqrt(best) <= (k - 1) * cell_) break;
    for (int dx = -k; dx <= k; ++dx) {
      for (int dy = -k; dy <= k; ++dy) {
        for (int dz = -k; dz <= k; ++dz) {
          if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != k) continue;
          const auto it = cells_.find(keyOf(q, dx, dy, dz));
          if (it == cells_.end()) continue;
          for (const auto i : it->second) {
            const float d2 = (points_[i] - q).squaredNorm();
            if (d2 < best) {
              best = d2;
              index = static_cast<long>(i);
            }
          }
        }
      }
    }
  }
  return index;
}

void PointGrid::within(const Eigen::Vector3f& q, float radius,
                       std::vector<std::size_t>& out) const {
  out.clear();
  const int rings = static_cast<int>(std::ceil(radius / cell_));
  const float r2 = radius * radius;
  for (int dx = -rings; dx <= rings; ++dx) {
    for (int dy = -rings; dy <= rings; ++dy) {
      for (int dz = -rings; dz <= rings; ++dz) {
        const auto it = cells_.find(keyOf(q, dx, dy, dz));
        if (it == cells_.end()) continue;
        for (const auto i : it->second) {
          if ((points_[i] - q).squaredNorm() <= r2) out.push_back(i);
        }
      }
    }
  }
}

OrientedPoints estimateNormals(const std::vector<Eigen::Vector3f>& points, double radius,
                               const Eigen::Vector3f& viewpoint, double flatness) {
  const PointGrid grid(points, radius);
  OrientedPoints out;
  std::vector<std::size_t> near;
  for (const auto& p : points) {
    grid.within(p, static_cast<float>(radius), near);
    if (near.size() < 6) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (auto i : near) mean += points[i].cast<double>();
    mean /= static_cast<double>(near.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (auto i : near) {
      const Eigen::Vector3d d = points[i].cast<double>() - mean;
      C += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
    const Eigen::Vector3d ev = eig.eigenvalues();
    if (ev(0) > flatness * ev.sum() || ev(1) < 0.05 * ev.sum()) continue;  // not a plane
    Eigen::Vector3f n = eig.eigenvectors().col(0).cast<float>();
    if (n.dot(viewpoint - p) < 0) n = -n;
    out.points.push_back(p);
    out.normals.push_back(n);
  }
  return out;
}

PlanarIcpResult registerPlanar(const OrientedPoints& source, const OrientedPoints& target,
                               const PointGrid& targetGrid, const Eigen::Isometry3d& initial,
                               const PlanarIcpSettings& s) {
  PlanarIcpResult out;
  // Keep the initial pose's height, roll and pitch; estimate (x, y, yaw) on top of it.
  Eigen::Isometry3d T = initial;
  Pairing last;
  for (const double gate : s.gates) {
    // A grid of gate-sized cells answers each look-up from 27 cells: most source points of a
    // station have no partner at all, and a fine grid would search every ring for them.
    const bool own = gate > 2.0 * targetGrid.cell();
    const PointGrid coarse(own ? target.points : std::vector<Eigen::Vector3f>{}, gate);
    const PointGrid& grid = own ? coarse : targetGrid;
    for (int it = 0; it < s.iterationsPerGate; ++it) {
      last = pairUp(source, target, grid, T, gate, s);
      ++out.iterations;
      if (last.pairs < 10) break;
      const Eigen::Vector3d step = last.H.ldlt().solve(-last.g);
      if (!step.allFinite()) break;
      T = planarPose(step(0), step(1), step(2)) * T;
      if (step.head<2>().norm() < s.convergence && std::abs(step(2)) < s.convergence) break;
    }
  }
  last = pairUp(source, target, targetGrid, T, s.gates.back(), s);
  out.pose = T;
  out.correspondences = last.pairs;
  if (last.pairs > 0) {
    const double n = static_cast<double>(last.pairs);
    out.rmse = std::sqrt(last.squared / n);
    out.fitness = n / static_cast<double>(std::max<std::size_t>(1, source.size()));
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(last.Hxy / n);
    out.constraint = eig.eigenvalues()(0);
  }
  return out;
}

}  // namespace traverse::slam::pantilt
