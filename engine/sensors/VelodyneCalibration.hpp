#pragma once
// Per-laser calibration of a Velodyne sensor, in the form the ROS velodyne driver stores it
// (velodyne_pointcloud/params/*.yaml: `lasers: - {laser_id, rot_correction, vert_correction,
// dist_correction, dist_correction_x, dist_correction_y, vert_offset_correction,
// horiz_offset_correction, focal_distance, focal_slope, min_intensity, max_intensity}`,
// `num_lasers`, `distance_resolution`).
//
// Units: angles [rad], distances and offsets [m]. `ring` is the laser's rank by elevation
// (0 = lowest beam), computed from vert_correction as the ROS driver does.
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::sensors {

struct LaserCorrection {
  int laserId = 0;
  double rotCorrection = 0.0;         // azimuth offset [rad], subtracted from the azimuth
  double vertCorrection = 0.0;        // elevation [rad], positive up
  double distCorrection = 0.0;        // added to every range [m]
  double distCorrectionX = 0.0;       // two-point correction at 2.40 m / 25.04 m along x [m]
  double distCorrectionY = 0.0;       // two-point correction at 1.93 m / 25.04 m along y [m]
  double vertOffsetCorrection = 0.0;  // vertical offset of the beam origin [m]
  double horizOffsetCorrection = 0.0; // horizontal offset of the beam origin [m]
  double focalDistance = 0.0;         // intensity focal correction (HDL-64E style)
  double focalSlope = 0.0;
  double minIntensity = 0.0;
  double maxIntensity = 255.0;
  bool twoPointCorrection = false;  // the file gave dist_correction_x / _y
  int ring = 0;                     // rank by elevation, 0 = lowest
};

struct VelodyneCalibration {
  std::vector<LaserCorrection> lasers;  // indexed by laser id
  double distanceResolution = 0.002;    // [m] per raw distance unit

  std::size_t laserCount() const { return lasers.size(); }
  // Recomputes LaserCorrection::ring from the elevations (stable for equal elevations).
  void assignRings();
  // Empty when usable: 16 or 32 lasers with ids 0..n-1 in order and a positive resolution.
  Status validate() const;

  // The tables of the user manuals (no per-unit corrections).
  static VelodyneCalibration vlp16();   // -15°, 1°, -13°, 3°, ... 15°
  static VelodyneCalibration hdl32e();  // -30.67° ... 10.67°
  static VelodyneCalibration vlp32c();  // elevations and azimuth offsets of the VLP-32C manual
};

// Parses the ROS driver's calibration YAML text; `name` is used in error messages.
Result<VelodyneCalibration> parseVelodyneCalibration(const std::string& yamlText,
                                                     const std::string& name);
Result<VelodyneCalibration> loadVelodyneCalibration(const std::string& path);

}  // namespace traverse::sensors
