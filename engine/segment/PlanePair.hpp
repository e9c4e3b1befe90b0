#pragma once
// The distance between two extracted planes, as a surveyor reads it off two walls: when the
// planes are parallel within `parallelDeg`, the difference of their offsets with the normals
// turned the same way (|d1 - d2|, or |d1 + d2| when the normals are opposite); otherwise
// they meet, and only the angle between them is meaningful.
//
// Units: metres and degrees; both planes in one frame (normal . x = d, unit normals).
// Pure, O(1), thread-safe.
#include <Eigen/Core>

namespace traverse::segment {

struct PlanePairDistance {
  bool parallel = false;
  double angleDeg = 0.0;  // [deg] 0..90, between the planes (not their normals' signs)
  double distance = 0.0;  // [m] offset difference when parallel; 0 when not
};

// Throws nothing; a zero normal gives angle 90 and not parallel.
PlanePairDistance planePairDistance(const Eigen::Vector3d& normal1, double d1,
                                    const Eigen::Vector3d& normal2, double d2,
                                    double parallelDeg = 2.0);

}  // namespace traverse::segment
