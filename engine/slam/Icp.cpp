#include "slam/Icp.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <thread>
#include <vector>

namespace traverse::slam {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct Accumulator {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  Eigen::Matrix3d Ht = Eigen::Matrix3d::Zero();  // translation block, unweighted
  double squared = 0.0, planarSquared = 0.0;
  std::size_t matches = 0, planar = 0;
  void add(const Accumulator& o) {
    planarSquared += o.planarSquared;
    planar += o.planar;
    H += o.H;
    g += o.g;
    Ht += o.Ht;
    squared += o.squared;
    matches += o.matches;
  }
};

void accumulate(const SweepPoints& source, std::size_t begin, std::size_t end,
                const VoxelMap& map, const Eigen::Isometry3d& T, const IcpSettings& s,
                Accumulator& acc) {
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const double k2 = s.kernel * s.kernel;
  for (std::size_t i = begin; i < end; ++i) {
    const Eigen::Vector3f p = R * source.points[i] + t;
    const auto hit = map.nearest(p, static_cast<float>(s.maxCorrespondence));
    if (!hit.found) continue;
    const Eigen::Vector3d pd = p.cast<double>();
    Eigen::Matrix3d skew;
    skew << 0, -pd.z(), pd.y(), pd.z(), 0, -pd.x(), -pd.y(), pd.x(), 0;
    ++acc.matches;
    if (!hit.normal.isZero()) {  // point to plane
      const Eigen::Vector3d n = hit.normal.cast<double>();
      const double r = n.dot(pd - hit.point.cast<double>());
      Vector6d J;
      J.head<3>() = n;
      J.tail<3>() = -skew.transpose() * n;  // d(n.(p + w x p))/dw = (p x n)
      const double w = k2 / ((k2 + r * r) * (k2 + r * r)) * k2;
      acc.H += w * J * J.transpose();
      acc.g += w * J * r;
      acc.Ht += n * n.transpose();
      acc.squared += r * r;
      acc.planarSquared += r * r;
      ++acc.planar;
    } else if (hit.distance < s.pointGate) {
      const Eigen::Vector3d r = pd - hit.point.cast<double>();
      Eigen::Matrix<double, 3, 6> J;
      J.leftCols<3>().setIdentity();
      J.rightCols<3>() = -skew;
      const double e2 = r.squaredNorm();
      const double w = s.pointWeight * k2 / ((k2 + e2) * (k2 + e2)) * k2;
      acc.H += w * J.transpose() * J;
      acc.g += w * J.transpose() * r;
      acc.squared += e2;
    }
  }
}

Accumulator accumulateAll(const SweepPoints& source, const VoxelMap& map,
                          const Eigen::Isometry3d& T, const IcpSettings& s) {
  const int threads = std::max(1, std::min(s.threads, static_cast<int>(source.size() / 500)));
  std::vector<Accumulator> parts(threads);
  std::vector<std::thread> workers;
  const std::size_t n = source.size();
  for (int k = 1; k < threads; ++k) {
    workers.emplace_back([&, k] {
      accumulate(source, n * k / threads, n * (k + 1) / threads, map, T, s, parts[k]);
    });
  }
  accumulate(source, 0, n / threads, map, T, s, parts[0]);
  for (auto& w : workers) w.join();
  for (int k = 1; k < threads; ++k) parts[0].add(parts[k]);
  return parts[0];
}

// The Gauss-Newton step. Translation directions the planar matches do not constrain (an
// eigenvalue of their mean n n^T below s.minConstraint) are removed from the unknowns.
Vector6d solveStep(const Accumulator& acc, const IcpSettings& s, IcpResult& result) {
  result.degenerateAxes = 0;
  if (s.minConstraint <= 0 || acc.planar == 0) return acc.H.ldlt().solve(-acc.g);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(acc.Ht / static_cast<double>(acc.planar));
  result.weakAxis = eig.eigenvectors().col(0);
  int kept = 0;
  Eigen::Matrix<double, 6, 6> B = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    if (eig.eigenvalues()(i) < s.minConstraint) continue;
    B.block<3, 1>(0, kept++) = eig.eigenvectors().col(i);
  }
  result.degenerateAxes = 3 - kept;
  if (kept == 3) return acc.H.ldlt().solve(-acc.g);
  const int n = kept + 3;
  B.block<3, 3>(3, kept).setIdentity();
  const Eigen::MatrixXd Bn = B.leftCols(n);
  const Eigen::MatrixXd Hr = Bn.transpose() * acc.H * Bn;
  const Eigen::VectorXd gr = Bn.transpose() * acc.g;
  return Bn * Hr.ldlt().solve(-gr);
}

}  // namespace

Eigen::Isometry3d expTwist(const Vector6d& twist) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = twist.tail<3>();
  const double angle = w.norm();
  if (angle > 1e-12) T.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  T.translation() = twist.head<3>();
  return T;
}

IcpResult registerToMap(const SweepPoints& source, const VoxelMap& map,
                        const Eigen::Isometry3d& initial, const IcpSettings& s) {
  IcpResult result;
  result.pose = initial;
  if (source.size() == 0 || map.empty()) return result;
  Accumulator acc;
  bool converged = false;
  for (int it = 0; it < s.maxIterations; ++it) {
    acc = accumulateAll(source, map, result.pose, s);
    result.iterations = it + 1;
    if (acc.matches < 6) break;
    const Vector6d dx = solveStep(acc, s, result);
    if (!dx.allFinite()) break;
    // Left update: points are moved in the map frame (p' = p + w x p + t).
    result.pose = expTwist(dx) * result.pose;
    converged = dx.head<3>().norm() < s.convergence && dx.tail<3>().norm() < s.convergence;
    if (converged) break;
  }
  // Statistics: a converged last step moved the points by less than `convergence`, so its
  // matches stand for the final pose; otherwise match once more.
  if (!converged) acc = accumulateAll(source, map, result.pose, s);
  result.correspondences = acc.matches;
  result.fitness = static_cast<double>(acc.matches) / static_cast<double>(source.size());
  if (acc.planar > 0) {
    result.rmse = std::sqrt(acc.planarSquared / static_cast<double>(acc.planar));
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(acc.Ht / static_cast<double>(acc.planar));
    result.constraint = eig.eigenvalues()(0);
  } else if (acc.matches > 0) {
    result.rmse = std::sqrt(acc.squared / static_cast<double>(acc.matches));
  }
  return result;
}

}  // namespace traverse::slam
