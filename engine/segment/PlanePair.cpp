#include "segment/PlanePair.hpp"

#include <algorithm>
#include <cmath>

namespace traverse::segment {

PlanePairDistance planePairDistance(const Eigen::Vector3d& normal1, double d1,
                                    const Eigen::Vector3d& normal2, double d2, double parallelDeg) {
  PlanePairDistance out;
  const double n1 = normal1.norm(), n2 = normal2.norm();
  if (n1 == 0.0 || n2 == 0.0) {
    out.angleDeg = 90.0;
    return out;
  }
  const double cosine = normal1.dot(normal2) / (n1 * n2);
  out.angleDeg = std::acos(std::clamp(std::abs(cosine), 0.0, 1.0)) * 180.0 / M_PI;
  out.parallel = out.angleDeg <= parallelDeg;
  // Offsets scale with the normals' lengths; opposite normals flip the second offset's sign.
  if (out.parallel) out.distance = std::abs(d1 / n1 - (cosine < 0 ? -d2 : d2) / n2);
  return out;
}

}  // namespace traverse::segment
