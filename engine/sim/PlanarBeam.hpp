#pragma once
// One beam of a 2D scanner (RPLidar, Hokuyo): the ray at `angle` [rad] about the scanner's
// z axis in its scan plane, cast from the platform pose at the beam's own time `t` [s].
// The ray carries its time, so it meets the scene's people where they are then. Outside
// the trajectory the ray has no reach (maxRange = minRange), so it returns nothing.
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "core/Trajectory.hpp"
#include "sim/RayCaster.hpp"

namespace traverse::sim {

inline Ray planarBeamRay(const Trajectory& trajectory, double t,
                         const Eigen::Isometry3d& baseFromScanner, double angle, double minRange,
                         double maxRange) {
  const auto pose = trajectory.at(t);
  const Eigen::Isometry3d T =
      (pose ? pose->transform() : Eigen::Isometry3d::Identity()) * baseFromScanner;
  Ray r;
  r.origin = T.translation().cast<float>();
  r.direction = (T.linear() * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0)).cast<float>();
  r.minRange = static_cast<float>(minRange);
  r.maxRange = pose ? static_cast<float>(maxRange) : r.minRange;
  r.time = t;
  return r;
}

// Noise-free range along `ray` [m]; +inf where nothing is hit (LaserScan's "no return").
inline float trueRangeAlong(const RayCaster& caster, const Ray& ray) {
  const Hit h = caster.cast(ray);
  return h.hit() ? h.distance : std::numeric_limits<float>::infinity();
}

}  // namespace traverse::sim
