#pragma once
// The three-LRF mapping robot of seed 002: a Pioneer 3-DX carrying three Hokuyo UTM-30LX,
// the middle one horizontal, the two others vertical to scan the profiles of the
// surroundings, driven at rover speeds (0.2-0.4 m/s) with wheel odometry.
//
// UTM-30LX (Hokuyo data sheet, seed 002): 270 deg field of view at 0.25 deg (1081 beams,
// angle_min = -135 deg), 40 Hz (one 25 ms revolution of 1440 steps, so time_increment =
// 25 ms / 1440), 0.1-30 m guaranteed range, range noise 1-sigma 1 cm up to 10 m and 3 cm
// beyond, no return = +inf. Every beam is cast from the platform pose at its own time.
//
// Frames: base_link is the robot's top plate centre, 0.30 m above the floor (x forward,
// y left, z up); trajectory_gt.tum is T_world_base_link. The seed gives the configuration,
// not the numbers; this build's extrinsics (T_base_scanner):
//   laser_front  (0.12, 0, 0.10), level: its scan plane is horizontal, 0.40 m up
//   laser_left   (0, +0.15, 0.25), Rz(+30 deg) Ry(-90 deg): scanner x up, the scan plane
//                vertical and turned 30 deg from the cross-section towards the front-left
//   laser_right  (0, -0.15, 0.25), Rz(-30 deg) Ry(-90 deg): the mirror image
// The vertical scanners' 90 deg blind sector points down into the robot.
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

struct HokuyoSettings {
  int beams = 1081;
  double fovDeg = 270.0;
  double rate = 40.0;  // [Hz]
  int stepsPerRevolution = 1440;
  double minRange = 0.1;     // [m]
  double maxRange = 30.0;    // [m]
  double noiseNear = 0.01;   // [m] 1-sigma up to nearLimit
  double noiseFar = 0.03;    // [m] 1-sigma beyond
  double nearLimit = 10.0;   // [m]
  double glassReturn = 0.3;  // share of beams a pane answers (the rest pass through)
  Status validate() const;
  double scanTime() const { return 1.0 / rate; }
  double timeIncrement() const { return scanTime() / stepsPerRevolution; }
  double angleIncrement() const;  // [rad]
  double angleMin() const;        // [rad]
};

struct LrfMount {
  std::string name;     // "front"
  std::string topic;    // "/scan_front"
  std::string frameId;  // "laser_front"
  Eigen::Isometry3d baseFromScanner = Eigen::Isometry3d::Identity();
};

// The three mounts above, in the order front, left, right.
std::vector<LrfMount> hokuyoMounts();
constexpr double kPioneerPlateHeight = 0.30;  // [m] base_link above the floor

// The Pioneer's motion: rover speeds, the plate at kPioneerPlateHeight, small vibrations.
WalkSettings pioneerMotionSettings();

class HokuyoModel {
 public:
  HokuyoModel(const RayCaster& caster, const Trajectory& world_from_base, LrfMount mount,
              const HokuyoSettings& settings, std::uint64_t seed, std::uint64_t stream,
              double firstScanTime);

  const LrfMount& mount() const { return mount_; }
  std::size_t scanCount() const;
  msg::LaserScan scan(std::size_t index) const;  // in the mount's frame
  // Covered windows [start, end) (ROS time): a beam returns from 0.40-0.50 m with
  // probability `returnShare`, otherwise nothing.
  void setCovered(std::vector<std::pair<double, double>> windows, double returnShare);
  // The noise-free range of beam `beam` of scan `index` (+inf: no return); for tests.
  float trueRange(std::size_t index, int beam) const;

 private:
  Ray beamRay(std::size_t index, int beam) const;
  const RayCaster& caster_;
  const Trajectory& trajectory_;
  LrfMount mount_;
  HokuyoSettings settings_;
  std::uint64_t seed_, stream_;
  double firstScanTime_;
  std::vector<std::pair<double, double>> covered_;
  double coverReturn_ = 0.0;
};

}  // namespace traverse::sim
