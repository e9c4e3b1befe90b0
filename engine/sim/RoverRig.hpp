#pragma once
// The rover of seed 003: a 22 x 22 cm four-wheeled rover driven at 0.2-0.4 m/s carrying two
// RPLidar A1 on an L-shaped bracket, one horizontal (the XY plane) and one vertical on the
// bracket's front face (the YZ plane), plus wheel odometry from its encoders.
//
// Frames: base_link = the horizontal scanner's frame (x forward, y left, z up, 0.25 m above
// the floor); trajectory_gt.tum is T_world_base_link. The vertical scanner's extrinsics
// follow seed 003 Eq. 5, P_VT = Trans(xV, yV, zV) Rot(Z, thVz) Rot(Y, thVy) P_V, with the
// values of this simulated build (the seed gives the form, not the numbers):
// (0.10, 0, -0.05) m, thVz = 0, thVy = -90 deg, so the scanner's own x axis points up and
// its scan plane is the rover's YZ plane 0.10 m ahead of the horizontal scanner.
//
// RPLidar A1 (SLAMTEC data sheet): 360 beams per revolution, ~5.5 Hz, 0.15-12 m, range
// noise ~1 % of the range, 0.5 mm resolution. Scans are sensor_msgs/LaserScan in ROS's
// convention (counter-clockwise from angle_min = -pi, beam i fired at stamp + i *
// time_increment, no return = +inf); every beam is cast from the pose at its own time.
// Thread-safe: scan() may be called from several threads; deterministic per (seed, index).
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/Result.hpp"
#include "core/Trajectory.hpp"
#include "io/messages/Messages.hpp"
#include "sim/RayCaster.hpp"
#include "sim/WalkingMotion.hpp"

namespace traverse::sim {

struct RplidarSettings {
  int beams = 360;
  double rate = 5.5;           // [Hz] revolutions
  double minRange = 0.15;      // [m]
  double maxRange = 12.0;      // [m]
  double rangeNoise = 0.01;    // 1-sigma, relative to the range
  double resolution = 0.0005;  // [m]
  double glassReturn = 0.3;    // share of beams a pane answers (the rest pass through)
  Status validate() const;
  double scanTime() const { return 1.0 / rate; }
};

struct OdometrySettings {
  double rate = 20.0;          // [Hz]
  double scaleError = 0.02;    // 1-sigma of the wheel scale factor error (drawn once)
  double headingDrift = 0.003; // [rad/s] 1-sigma of the constant heading drift (drawn once)
  double noise = 0.01;         // 1-sigma relative noise on each distance increment
  Status validate() const;
};

// The vertical scanner's mount in seed 003 Eq. 5's form, T_base_vertical = Trans(x, y, z)
// Rot(Z, thVz) Rot(Y, thVy); the defaults are this simulated build's (see above). Another
// mount simulates a rover whose extrinsics differ from the build's (a re-mounted bracket).
struct RoverMountSettings {
  double x = 0.10, y = 0.0, z = -0.05;  // [m] in base_link
  double yawDeg = 0.0;                  // thVz [deg]
  double pitchDeg = -90.0;              // thVy [deg]
  Status validate() const;              // finite, within 1 m of base_link
  Eigen::Isometry3d baseFromVertical() const;
};

// T_base_vertical of this build: RoverMountSettings{}.baseFromVertical().
Eigen::Isometry3d roverVerticalExtrinsics();

// The rover's scanner frames as (frame, T_base_link_frame), as rig.json and /tf_static carry
// them: laser_horizontal (the identity: base_link is that scanner's frame), laser_vertical.
std::vector<std::pair<std::string, Eigen::Isometry3d>> roverFrames(const RoverMountSettings& m);
// The same frames as the /tf_static message of a rover bag: parent base_link, stamp [s].
msg::TFMessage roverTfStatic(const RoverMountSettings& m, double stamp);
constexpr double kRoverScannerHeight = 0.25;  // [m] horizontal scanner above the floor

// The rover's motion: the walk generator with rover speeds, no gait, small vibrations.
WalkSettings roverMotionSettings();

class RplidarModel {
 public:
  RplidarModel(const RayCaster& caster, const Trajectory& world_from_base,
               const Eigen::Isometry3d& base_from_scanner, const RplidarSettings& settings,
               std::uint64_t seed, std::uint64_t stream, double firstScanTime);

  std::size_t scanCount() const;
  // Scan `index` in the scanner's frame `frameId`.
  msg::LaserScan scan(std::size_t index, const std::string& frameId) const;
  // Covered windows [start, end) (ROS time): a beam returns from 0.40-0.50 m with
  // probability `returnShare`, otherwise nothing.
  void setCovered(std::vector<std::pair<double, double>> windows, double returnShare);
  // The noise-free range of beam `beam` of scan `index` (+inf: no return); for tests.
  float trueRange(std::size_t index, int beam) const;

 private:
  Ray beamRay(std::size_t index, int beam) const;
  const RayCaster& caster_;
  const Trajectory& trajectory_;
  Eigen::Isometry3d baseFromScanner_;
  RplidarSettings settings_;
  std::uint64_t seed_, stream_;
  double firstScanTime_;
  std::vector<std::pair<double, double>> covered_;
  double coverReturn_ = 0.0;
};

// Wheel odometry (nav_msgs/Odometry, frame "odom", child "base_link", starting at the
// origin): the true planar increments with a scale error, a heading drift and noise.
std::vector<msg::Odometry> simulateOdometry(const Trajectory& world_from_base,
                                            const OdometrySettings& settings,
                                            std::uint64_t seed);

}  // namespace traverse::sim
