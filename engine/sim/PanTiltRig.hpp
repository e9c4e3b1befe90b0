#pragma once
// The static pan-tilt scanner of seed 001: a LiDAR-Lite on two servos on a four-wheeled
// frame that is pushed from station to station. Stop and go: at each station the platform
// stands still while the scanner rasters pan x tilt (seed: 180 deg yaw x 90 deg pitch in
// 1 deg steps, ~50 points/s, so one station is 181 x 91 = 16471 points in ~5.5 minutes),
// then it moves to the next station (straight legs at `speed`, turning on the spot between
// legs) and its odometry sends one packet per leg: ('O', distance, angle).
//
// Raster: tilt rows from tiltMin up to tiltMax; along each row the pan servo sweeps across
// the span, alternating direction (serpentine); point i is measured at start + i / rate.
// Each measurement has servo jitter (the seed's "jitter case"), so points computed from the
// commanded angles scatter a little on surfaces far away.
//
// Frames: "pantilt" is the scanner's pan/tilt centre at zero pan and tilt (x forward along
// the platform, y left, z up), `height` above the floor; trajectory_gt.tum is
// T_world_pantilt. Points are published in that frame, thresholded to [minRange, maxRange]
// as seed 001 Sec. 4.1 does (0.025-30 m). Direction of (pan p, tilt t):
// (cos t cos p, cos t sin p, sin t); pan is positive to the left.
//
// Odometry packets: distance of the leg in cm as the wheel potentiometer measures it (a
// scale error drawn once, seed: 650 cm read as 640 cm, i.e. ~1.5 %, plus per-leg noise) and
// the IMU heading of the leg in degrees from the first leg's (1-2 deg fluctuation), as the
// line "O,<distance cm>,<angle deg>" (one decimal). Thread-safe after construction.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"
#include "core/Trajectory.hpp"
#include "io/messages/Messages.hpp"
#include "sim/RayCaster.hpp"

namespace traverse::sim {

struct PanTiltSettings {
  double stepDeg = 1.0;       // [deg] pan and tilt step (seed: 1 deg; coarser for quick runs)
  double panDeg = 180.0;      // [deg] pan span, centred on the platform's heading
  double tiltMinDeg = 0.0;    // [deg] lowest row (0 = level)
  double tiltMaxDeg = 90.0;   // [deg] highest row (90 = zenith)
  double pointRate = 50.0;    // [points/s]
  double minRange = 0.025;    // [m] thresholds of seed 001 Sec. 4.1
  double maxRange = 30.0;     // [m]
  double rangeNoise = 0.025;  // [m] 1-sigma (LiDAR-Lite: +-2.5 cm)
  double resolution = 0.01;   // [m]
  double jitterDeg = 0.2;     // [deg] 1-sigma servo jitter per measurement
  double glassReturn = 0.3;   // share of beams a pane answers (the rest pass through)
  double height = 0.40;       // [m] pan/tilt centre above the floor
  double speed = 0.3;         // [m/s] pushed between stations
  double turnRate = 0.5;      // [rad/s] turning on the spot
  double settle = 2.0;        // [s] standing still before and after each scan
  double odometryScaleError = 0.015;  // 1-sigma of the potentiometer's scale (drawn once)
  double odometryNoise = 0.005;       // 1-sigma relative noise per leg
  double headingNoiseDeg = 1.0;       // [deg] 1-sigma IMU heading noise per packet
  Status validate() const;
  int panSteps() const;   // points per row
  int tiltSteps() const;  // rows
  std::size_t pointsPerStation() const {
    return static_cast<std::size_t>(panSteps()) * static_cast<std::size_t>(tiltSteps());
  }
  double scanTime() const { return pointsPerStation() / pointRate; }  // [s]
};

struct Station {
  std::size_t index = 0;
  double start = 0.0;  // [s] ROS time of the first point
  double end = 0.0;    // [s] after the last point
  Eigen::Isometry3d worldFromScanner = Eigen::Isometry3d::Identity();
};

struct OdometryPacket {
  double time = 0.0;      // [s] end of the leg
  double distance = 0.0;  // [m] as measured
  double angle = 0.0;     // [deg] as measured, from the first leg's heading, left positive
  double trueDistance = 0.0, trueAngle = 0.0;
  std::string line() const;  // "O,352.0,90.0"
};

struct StopAndGo {
  Trajectory trajectory;  // T_world_pantilt
  std::vector<Station> stations;
  std::vector<OdometryPacket> packets;
};

// Plans the stops at path vertices `stations` (empty: every vertex), the first at
// `startTime`; a positive `duration` drops what does not end within it (at least one
// station must fit).
Result<StopAndGo> planStopAndGo(const std::vector<Eigen::Vector2d>& path,
                                const std::vector<std::size_t>& stations, double floorZ,
                                const PanTiltSettings& settings, std::uint64_t seed,
                                double startTime, double duration);

struct StationScan {
  PointCloud cloud;  // scanner frame; positions and intensity
  std::size_t rays = 0;
};

class PanTiltModel {
 public:
  PanTiltModel(const RayCaster& caster, const PanTiltSettings& settings, std::uint64_t seed)
      : caster_(caster), settings_(settings), seed_(seed) {}
  StationScan scan(const Station& station) const;
  // The commanded (pan, tilt) [rad] and time offset [s] of point `i` of a station's raster.
  void raster(std::size_t i, double& pan, double& tilt, double& offset) const;
  // The noise-free range of point `i` cast along the commanded angles (+inf: none).
  float trueRange(const Station& station, std::size_t i) const;
  // Covers the scanner during [start, end) (ROS time [s], --loss occlusion): a point then
  // returns from the cover at 0.40-0.50 m with probability `returnShare`, otherwise
  // nothing. Call before scanning.
  void setCovered(std::vector<std::pair<double, double>> windows, double returnShare) {
    covered_ = std::move(windows);
    coverReturn_ = returnShare;
  }

 private:
  bool isCovered(double t) const;
  const RayCaster& caster_;
  PanTiltSettings settings_;
  std::uint64_t seed_;
  std::vector<std::pair<double, double>> covered_;
  double coverReturn_ = 0.0;
};

// nav_msgs/Odometry (frame "odom", child "pantilt") dead-reckoned from the packets: one per
// packet at its time, plus the origin at `startTime`.
std::vector<msg::Odometry> packetOdometry(const std::vector<OdometryPacket>& packets,
                                          double startTime);

}  // namespace traverse::sim
