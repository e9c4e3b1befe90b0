#include "slam/Evaluation.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace traverse::slam {

Result<Eigen::Isometry3d> alignRigid(const std::vector<Eigen::Vector3d>& a,
                                     const std::vector<Eigen::Vector3d>& b) {
  if (a.size() != b.size() || a.size() < 3) {
    return Error::invalid("rigid alignment needs at least 3 point pairs");
  }
  Eigen::Vector3d ma = Eigen::Vector3d::Zero(), mb = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= static_cast<double>(a.size());
  mb /= static_cast<double>(b.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) cov += (b[i] - mb) * (a[i] - ma).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (svd.singularValues()(1) < 1e-12 * std::max(1.0, svd.singularValues()(0))) {
    return Error::invalid("rigid alignment needs points that are not all on one line");
  }
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) S(2, 2) = -1;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixU() * S * svd.matrixV().transpose();
  T.translation() = mb - T.linear() * ma;
  return T;
}

Result<AteResult> absoluteTrajectoryError(const Trajectory& estimate, const Trajectory& truth) {
  std::vector<Eigen::Vector3d> a, b;
  for (const auto& p : estimate.poses()) {
    auto t = truth.at(p.time);
    if (!t) continue;
    a.push_back(p.translation);
    b.push_back(t->translation);
  }
  auto T = alignRigid(a, b);
  if (!T) return T.error();
  AteResult r;
  r.T_truth_estimate = *T;
  r.pairs = a.size();
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = ((*T) * a[i] - b[i]).norm();
    sum += e * e;
    r.max = std::max(r.max, e);
  }
  r.rmse = std::sqrt(sum / static_cast<double>(a.size()));
  return r;
}

}  // namespace traverse::slam
