#include "spatial/PlaneFit.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace traverse::spatial {

double PlaneFit::rms() const {
  return std::sqrt(std::max(0.0, spread.x()));
}

bool PlaneFit::planar(double ratio, double lineRatio) const {
  return valid() && spread.x() <= ratio * spread.y() && spread.y() >= lineRatio * spread.z();
}

void PlaneMoments::add(const Eigen::Vector3d& p) {
  if (count_ == 0) ref_ = p;
  const Eigen::Vector3d q = p - ref_;
  sum_ += q;
  outer_ += q * q.transpose();
  ++count_;
}

void PlaneMoments::add(const PlaneMoments& o) {
  if (o.count_ == 0) return;
  if (count_ == 0) {
    *this = o;
    return;
  }
  // Shift the other's moments to this reference: q' = q + (o.ref - ref).
  const Eigen::Vector3d s = o.ref_ - ref_;
  const double n = static_cast<double>(o.count_);
  outer_ += o.outer_ + o.sum_ * s.transpose() + s * o.sum_.transpose() + n * s * s.transpose();
  sum_ += o.sum_ + n * s;
  count_ += o.count_;
}

PlaneFit PlaneMoments::fit() const {
  PlaneFit f;
  f.count = count_;
  if (count_ < 3) return f;
  const double n = static_cast<double>(count_);
  const Eigen::Vector3d mean = sum_ / n;
  const Eigen::Matrix3d cov = outer_ / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (eig.info() != Eigen::Success) return f;
  f.centroid = mean + ref_;
  f.spread = eig.eigenvalues().cwiseMax(0.0);
  f.normal = eig.eigenvectors().col(0).normalized();
  f.d = f.normal.dot(f.centroid);
  return f;
}

PlaneFit fitPlane(const std::vector<Eigen::Vector3f>& points) {
  PlaneMoments m;
  for (const auto& p : points) m.add(p);
  return m.fit();
}

}  // namespace traverse::spatial
