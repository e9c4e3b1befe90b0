#include "RoomScan.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

namespace traverse::gui::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kRings = 16;
constexpr int kColumns = 900;  // 0.4 degree steps

struct Hit {
  double range = 0.0;
  int axis = 0;       // 0 x-wall, 1 y-wall, 2 floor or ceiling
  bool upper = false;  // the wall at max (or the ceiling)
};

// First face of the room a ray from inside hits.
Hit castRay(const Room& room, const Eigen::Vector3d& from, const Eigen::Vector3d& dir) {
  Hit best{1e9, 0, false};
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(dir[axis]) < 1e-12) continue;
    const bool upper = dir[axis] > 0;
    const double t = ((upper ? room.max[axis] : room.min[axis]) - from[axis]) / dir[axis];
    if (t > 0 && t < best.range) best = {t, axis, upper};
  }
  return best;
}

double surfaceIntensity(const Hit& hit, const Eigen::Vector3d& point) {
  if (hit.axis == 2) return hit.upper ? 70.0 : 12.0;
  // A door frame on the far x wall is retro-reflective tape.
  const bool door = hit.axis == 0 && hit.upper && point.y() > 2.0 && point.y() < 3.0;
  return door ? 200.0 : 35.0;
}

}  // namespace

PointCloud scanRoom(const Room& room, const Eigen::Vector3d& position, double yaw,
                    unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> rangeNoise(0.0, 0.01);
  std::normal_distribution<double> intensityNoise(0.0, 2.0);
  const Eigen::Matrix3d toWorld = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  PointCloud cloud;
  cloud.setFields(kIntensity | kRing | kTime);
  cloud.reserve(kRings * kColumns);
  for (int column = 0; column < kColumns; ++column) {
    const double azimuth = 2.0 * kPi * column / kColumns;
    for (int ring = 0; ring < kRings; ++ring) {
      const double elevation = (-15.0 + 2.0 * ring) * kPi / 180.0;
      const Eigen::Vector3d local(std::cos(elevation) * std::cos(azimuth),
                                  std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      const Eigen::Vector3d dir = toWorld * local;
      const Hit hit = castRay(room, position, dir);
      const double range = hit.range + rangeNoise(rng);
      const double incidence = std::abs(dir[hit.axis]);  // cosine to the face normal
      const double value = surfaceIntensity(hit, position + dir * hit.range) * incidence;
      cloud.positions.push_back((local * range).cast<float>());
      cloud.intensity.push_back(static_cast<float>(std::clamp(value + intensityNoise(rng), 0.0, 255.0)));
      cloud.ring.push_back(static_cast<std::uint16_t>(ring));
      cloud.time.push_back(static_cast<float>(0.1 * column / kColumns));
    }
  }
  return cloud;
}

}  // namespace traverse::gui::test
