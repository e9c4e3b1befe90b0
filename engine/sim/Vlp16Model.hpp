#pragma once
// Velodyne VLP-16 as the data sheet and the user manual describe it: 16 lasers at
// -15..+15 deg (2 deg apart, fired in the interleaved order -15, 1, -13, 3, ...), one firing
// sequence of all 16 every 55.296 us with 2.304 us between lasers, 0.2 deg of azimuth per
// sequence (so the head spins at ~10 Hz), 100 m range, ~3 cm accuracy (1-sigma range noise
// 1.5 cm), ranges reported in 2 mm units.
//
// Sensor frame (as the ROS velodyne driver): x forward, y left, z up; the head turns
// clockwise seen from above, azimuth 0 along +x. A sweep is 1800 firing sequences; each ray
// is cast from the platform pose interpolated at its own firing time, so a moving sensor
// records a spiral, not a circle (the points are stored in the sensor frame of their own
// firing time, as the real driver does without motion correction).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"
#include "core/Trajectory.hpp"
#include "sim/RayCaster.hpp"

namespace traverse::sim {

struct Vlp16Settings {
  double firingCycle = 55.296e-6;     // [s] one sequence of 16 firings
  double channelSpacing = 2.304e-6;   // [s] between consecutive lasers of a sequence
  int firingsPerSweep = 1800;         // sequences per published sweep (360 deg / 0.2 deg)
  double azimuthStepDeg = 0.2;        // [deg] per sequence
  double rangeNoise = 0.015;          // [m] 1-sigma, Gaussian
  double rangeResolution = 0.002;     // [m] distance units of the packets
  double minRange = 0.4;              // [m] closer returns are dropped (the operator's head)
  double maxRange = 100.0;            // [m]
  // Glass and window panes (seed 000: "double registration" of glass walls). Of the firings
  // that meet a pane, `glassReturn` return from the pane itself, `glassMirror` are reflected
  // and report the mirrored surface at the total path length along the original ray (a
  // ghost behind the glass), and the rest pass through to whatever lies beyond.
  double glassReturn = 0.2;
  double glassMirror = 0.25;
  Status validate() const;

  double sweepDuration() const { return firingsPerSweep * firingCycle; }  // [s]
};

// Elevation [deg] of laser `channel` (firing order 0..15).
double vlp16Elevation(int channel);
// Ring of a channel: 0 = lowest beam (-15 deg) .. 15 = highest.
std::uint16_t vlp16Ring(int channel);

// Unit direction of laser `channel` at `azimuthRad` in the sensor frame.
Eigen::Vector3f vlp16Direction(int channel, double azimuthRad);

struct Sweep {
  std::size_t index = 0;
  double startTime = 0.0;  // [s] firing time of its first laser (the PointCloud2 stamp)
  PointCloud cloud;        // sensor frame; fields intensity, ring, time (from startTime)
  std::vector<SurfaceClass> surfaces;  // per point: what it returned from (Person for people,
                                       // Unknown for a covered sensor); not in the bag
  std::size_t rays = 0;    // rays fired (points + no-returns)
};

// Simulates sweeps of a VLP-16 moving along `world_from_sensor` through the caster's scene.
// Thread-safe and deterministic: sweep(k) depends only on (seed, k).
class Vlp16Model {
 public:
  Vlp16Model(const RayCaster& caster, const Trajectory& world_from_sensor,
             const Vlp16Settings& settings, std::uint64_t seed, double firstSweepTime);

  // Sweeps that fit inside the trajectory's time span.
  std::size_t sweepCount() const;
  Sweep sweep(std::size_t index) const;

  // Covers the sensor during the time windows [start, end) (ROS time [s]): a firing then
  // returns from the cover at 0.40-0.50 m with probability `returnShare`, otherwise nothing.
  // Call before sweeping.
  void setCovered(std::vector<std::pair<double, double>> windows, double returnShare);

  const Vlp16Settings& settings() const { return settings_; }

 private:
  bool isCovered(double t) const;
  const RayCaster& caster_;
  const Trajectory& trajectory_;
  Vlp16Settings settings_;
  std::uint64_t seed_;
  double firstSweepTime_;
  std::vector<std::pair<double, double>> covered_;
  double coverReturn_ = 0.0;
};

// Intensity model shared by the simulated sensors: the surface's reflectivity (0..255,
// VLP-16 calibrated units) scaled by the incidence cosine.
float simulatedIntensity(SurfaceClass surface, float cosIncidence);

}  // namespace traverse::sim
