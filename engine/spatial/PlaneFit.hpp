#pragma once
// Least-squares planes: the first and second moments of a set of points and the plane of
// least spread through them (PCA). One implementation for the SLAM's map cells, the filters,
// plane extraction and the reflection filter.
//
//   PlaneMoments m;
//   for (auto& p : points) m.add(p);
//   PlaneFit f = m.fit();          // f.normal . x = f.d, |normal| = 1
//
// Units: metres. Moments are accumulated in double relative to the first point added, so a
// cloud far from its origin keeps its precision.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace traverse::spatial {

struct PlaneFit {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, direction of least spread
  double d = 0.0;                                    // [m] normal . x = d on the plane
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d spread = Eigen::Vector3d::Zero();  // [m^2] covariance eigenvalues, ascending
  std::size_t count = 0;
  bool valid() const { return count >= 3 && normal.squaredNorm() > 0.5; }
  double rms() const;  // [m] root mean square distance of the points from the plane
  // Flat: the least spread is below `ratio` of the middle one (not a blob); and not a line:
  // the middle spread is at least `lineRatio` of the largest.
  bool planar(double ratio = 0.1, double lineRatio = 0.02) const;
  double distance(const Eigen::Vector3d& p) const { return normal.dot(p) - d; }  // signed
};

class PlaneMoments {
 public:
  void add(const Eigen::Vector3f& p) { add(Eigen::Vector3d(p.cast<double>())); }
  void add(const Eigen::Vector3d& p);
  void add(const PlaneMoments& other);
  std::size_t count() const { return count_; }
  PlaneFit fit() const;  // invalid (count < 3 or degenerate) when it cannot be fitted

 private:
  Eigen::Vector3d ref_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer_ = Eigen::Matrix3d::Zero();
  std::size_t count_ = 0;
};

PlaneFit fitPlane(const std::vector<Eigen::Vector3f>& points);

}  // namespace traverse::spatial
