#pragma once
// A walking operator carrying a backpack sensor: T_world_sensor over time.
//
// The operator follows the scene's path polyline with rounded corners (arcs of
// `turnRadius`), at a speed drawn in [minSpeed, maxSpeed] from the seed, starting from rest
// (accelerating over `rampTime`) and stopping at the path's end. On top of the path: the
// gait's vertical bounce (`bounceAmplitude` at `stepFrequency`), lateral sway at half the
// step frequency, and small pitch / roll / yaw oscillations of the torso. The sensor frame
// is x forward (along the walk), y left, z up, at `sensorHeight` above the floor.
// Deterministic for a given seed.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/Result.hpp"
#include "core/Trajectory.hpp"

namespace traverse::sim {

struct WalkSettings {
  double minSpeed = 1.0;           // [m/s]
  double maxSpeed = 1.4;           // [m/s]
  double rampTime = 1.0;           // [s] from rest to walking speed
  double turnRadius = 0.6;         // [m] corner arcs (shrunk where segments are short)
  double sensorHeight = 2.0;       // [m] above the floor (VLP-16 on a pole over the head)
  double bounceAmplitude = 0.025;  // [m] half peak-to-peak vertical gait motion
  double stepFrequency = 2.0;      // [Hz] steps per second
  double swayAmplitude = 0.02;     // [m] lateral, at stepFrequency / 2
  double pitchAmplitudeDeg = 1.5;  // [deg] at stepFrequency
  double rollAmplitudeDeg = 1.0;   // [deg] at stepFrequency / 2
  double yawAmplitudeDeg = 1.0;    // [deg] torso twist at stepFrequency / 2
  double sampleRate = 200.0;       // [Hz] of the returned poses
  Status validate() const;
};

struct Walk {
  Trajectory trajectory;  // T_world_sensor sampled at sampleRate
  double speed = 0.0;     // [m/s] cruising speed drawn from the seed
  double pathTime = 0.0;  // [s] to walk the whole path
};

// Walks `path` (floor plane, metres) on a floor at `floorZ`, starting at `startTime` for
// `duration` seconds (0: until the path's end).
Result<Walk> walkPath(const std::vector<Eigen::Vector2d>& path, double floorZ,
                      const WalkSettings& settings, std::uint64_t seed, double startTime,
                      double duration);

}  // namespace traverse::sim
