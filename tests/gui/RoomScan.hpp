#pragma once
// A VLP-16 sweep inside a box-shaped room, for tests that need a realistic lidar cloud:
// 16 beams from -15 to +15 degrees, 0.4 degree azimuth steps, 1 cm range noise, intensity by
// surface (floor, walls, ceiling, a retro-reflective door frame) falling off with incidence.
#include <Eigen/Core>

#include "core/PointCloud.hpp"

namespace traverse::gui::test {

struct Room {
  Eigen::Vector3d min{0.0, 0.0, 0.0};
  Eigen::Vector3d max{8.0, 5.0, 3.0};  // [m]
};

// The sweep in the sensor frame (x forward, z up) of a sensor at `position` turned by `yaw`
// [rad] about z; fields intensity, ring and time. `seed` picks the noise.
PointCloud scanRoom(const Room& room, const Eigen::Vector3d& position, double yaw,
                    unsigned seed);

}  // namespace traverse::gui::test
