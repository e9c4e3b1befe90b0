#pragma once
// Simulated surveys with exact ground truth: the façade of engine/sim.
//
//   auto scene = loadScene("corridor-55m");
//   auto session = Session::create(*scene, settings);   // mesh, BVH, walk
//   session->record("out/", progress);                   // bag + truth files
//
// A Session is the operator walking the scene's path with a rig; sweeps can also be taken
// one by one (tests, benchmarks). Rigs: backpack-vlp16 (walking operator, VLP-16 on a pole,
// IMU, front/back webcams), rover-2d (seed 003's rover, RoverRig.hpp), hokuyo-3 (seed 002's
// robot with three UTM-30LX, HokuyoRig.hpp) and static-pantilt (seed 001's stop-and-go
// LiDAR-Lite scanner, PanTiltRig.hpp). A scene with epochs is surveyed at settings.epoch.
// record(DIR) writes:
//   recording.bag       ROS bag v2.0. backpack-vlp16: /velodyne_points (sensor_msgs/
//                       PointCloud2, frame "velodyne", x y z intensity ring time, stamp =
//                       sweep start, record time = sweep end) and/or /velodyne_packets
//                       (velodyne_msgs/VelodyneScan: a sweep's 75 VLP-16 data packets,
//                       Vlp16Encoder.hpp, each stamped with its first firing; the scan's
//                       stamp is its last packet's, as the ROS driver does), /imu
//                       (sensor_msgs/Imu, frame "velodyne"), /camera/{front,back}/
//                       image_raw/compressed (JPEG).
//                       rover-2d: /scan_horizontal, /scan_vertical (sensor_msgs/LaserScan,
//                       frames laser_horizontal, laser_vertical), /odom (nav_msgs/Odometry),
//                       /imu (frame "base_link"), /tf_static (tf2_msgs/TFMessage, latched,
//                       one message at the recording start: rig.json's two scanner frames).
//                       hokuyo-3: /scan_front, /scan_left, /scan_right (LaserScan), /odom,
//                       /imu (frame "base_link"). static-pantilt: /pantilt/points (one
//                       PointCloud2 per station, frame "pantilt", x y z intensity, stamp =
//                       scan start, record time = scan end), /odom (nav_msgs/Odometry from
//                       the packets) and /odometry_packets (std_msgs/String "O,cm,deg")
//   images.json         per camera frame: topic, stamp, blurLength [px], sharpness
//   losses.json         injected loss events (LossEvents.hpp); an empty list without --loss
//   rig.json            the rig's sensor frames and extrinsics (docs/rig.md)
//   trajectory_gt.tum   T_world_sensor (rover, hokuyo-3: base_link; static-pantilt: pantilt)
//                       at the walk's sample rate (TUM: t x y z qx qy qz qw)
//   truth.json          the scene's named dimensions and epoch changes (see Truth.hpp)
//   stations.json       static-pantilt: each station's scan window and true pose, the packets
//   gt_cloud.ply        dense labelled reference of the visible surfaces (world frame)
// Threading: record() and referenceCloud() use settings.threads workers; sweep() is
// thread-safe. Everything is deterministic for a given seed.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "core/Trajectory.hpp"
#include "sim/CameraModel.hpp"
#include "sim/HokuyoRig.hpp"
#include "sim/ImuModel.hpp"
#include "sim/LossEvents.hpp"
#include "sim/PanTiltRig.hpp"
#include "sim/RayCaster.hpp"
#include "sim/ReferenceCloud.hpp"
#include "sim/RoverRig.hpp"
#include "sim/Scene.hpp"
#include "sim/Truth.hpp"
#include "sim/Vlp16Model.hpp"
#include "sim/WalkingMotion.hpp"

namespace traverse::sim {

// Rigs this build simulates, in the order they are preferred.
const std::vector<std::string>& simulatedRigs();

struct SimulationSettings {
  std::string rig;                  // empty: the scene's first rig this build simulates
  double duration = 0.0;            // [s] of recording; 0: the whole path
  std::uint64_t seed = 1;
  int epoch = 1;                    // survey epoch of a scene with epochs (seminar-epochs: 1|2)
  double startTime = 1486465301.0;  // [s] ROS time of the first pose (seed 000's bag start)
  int threads = 2;
  bool writeReference = true;       // gt_cloud.ply (the slowest output of a long session)
  bool people = true;               // the scene's moving people walk (false: an empty building)
  // backpack-vlp16's lidar topics: /velodyne_points (PointCloud2) and/or /velodyne_packets
  // (velodyne_msgs/VelodyneScan, one per sweep, the VLP-16's raw data packets).
  bool velodynePoints = true;
  bool velodynePackets = false;
  Vlp16Settings lidar;
  WalkSettings walk;
  ImuSettings imu;
  ReferenceSettings reference;
  LossSettings loss;            // kinds empty: no loss injected
  CameraSettings cameras;       // backpack-vlp16 only
  RplidarSettings rplidar;      // rover-2d
  RoverMountSettings roverMount;  // rover-2d: the vertical scanner's extrinsics
  OdometrySettings odometry;    // rover-2d, hokuyo-3
  HokuyoSettings hokuyo;        // hokuyo-3
  PanTiltSettings pantilt;      // static-pantilt (stepDeg: 1 deg as seed 001; coarser is quicker)
  Status validate() const;
};

struct SimulationReport {
  std::string scene;
  std::string rig;
  double startTime = 0.0;   // [s] ROS time of the first pose
  double duration = 0.0;    // [s] recorded
  double pathLength = 0.0;  // [m] walked
  double speed = 0.0;       // [m/s] cruising speed of the operator
  std::size_t sweeps = 0;
  std::size_t points = 0;
  std::size_t rays = 0;
  std::size_t imuMessages = 0;
  std::size_t referencePoints = 0;
  std::size_t images = 0;            // camera frames (both cameras)
  std::size_t scans = 0;             // LaserScans (both scanners)
  std::size_t odometryMessages = 0;
  std::size_t stations = 0;          // static-pantilt station scans
  std::size_t skippedMessages = 0;   // dropped by jumps
  std::size_t packets = 0;           // VLP-16 data packets on /velodyne_packets
  std::vector<LossEvent> losses;
  double sweepSeconds = 0.0;  // [s] wall time spent simulating sweeps
  std::vector<std::string> files;
};

class Session {
 public:
  static Result<std::unique_ptr<Session>> create(const Scene& scene,
                                                 const SimulationSettings& settings);

  const Scene& scene() const { return scene_; }
  const SimulationSettings& settings() const { return settings_; }
  const std::string& rig() const { return rig_; }
  const Walk& walk() const { return walk_; }
  const Trajectory& groundTruth() const { return walk_.trajectory; }  // T_world_sensor
  const RayCaster& caster() const { return *caster_; }
  const Vlp16Model& lidar() const { return *lidar_; }
  const std::vector<LossEvent>& losses() const { return losses_; }
  bool isRover() const { return rig_ == "rover-2d"; }
  bool hasVlp16() const { return rig_ == "backpack-vlp16"; }
  bool isPanTilt() const { return rig_ == "static-pantilt"; }
  // The frame trajectory_gt.tum and the IMU use: "velodyne", "base_link" or "pantilt".
  std::string trajectoryFrame() const;
  // Cameras (backpack-vlp16 with settings.cameras.enabled; otherwise no mounts).
  const CameraModel& cameras() const { return *cameras_; }
  const std::vector<CameraMount>& cameraMounts() const { return mounts_; }
  // The rover's scanners (rover-2d only; null otherwise).
  const RplidarModel* horizontalScanner() const { return horizontal_.get(); }
  const RplidarModel* verticalScanner() const { return vertical_.get(); }
  // hokuyo-3's scanners in the order front, left, right (empty otherwise).
  const std::vector<std::unique_ptr<HokuyoModel>>& lrfs() const { return lrfs_; }
  // static-pantilt: the stations, odometry packets and the scanner (null otherwise).
  const StopAndGo& stopAndGo() const { return plan_; }
  const PanTiltModel* panTilt() const { return pantilt_.get(); }

  std::size_t sweepCount() const { return lidar_->sweepCount(); }
  Sweep sweep(std::size_t index) const { return lidar_->sweep(index); }

  std::vector<MeasuredDimension> truth() const { return measureTruth(scene_, *caster_); }
  Result<PointCloud> referenceCloud(const Progress& progress = Progress::none()) const;

  // Writes the four outputs into `outDir` (created if missing).
  Result<SimulationReport> record(const std::string& outDir,
                                  const Progress& progress = Progress::none()) const;

 private:
  Session() = default;
  Scene scene_;
  SimulationSettings settings_;
  std::string rig_;
  Walk walk_;
  std::unique_ptr<RayCaster> caster_;
  std::unique_ptr<Vlp16Model> lidar_;
  std::vector<LossEvent> losses_;
  std::unique_ptr<CameraModel> cameras_;
  std::vector<CameraMount> mounts_;
  std::unique_ptr<RplidarModel> horizontal_, vertical_;
  std::vector<std::unique_ptr<HokuyoModel>> lrfs_;
  StopAndGo plan_;
  std::unique_ptr<PanTiltModel> pantilt_;
};

// Session::create + record.
Result<SimulationReport> simulate(const Scene& scene, const std::string& outDir,
                                  const SimulationSettings& settings,
                                  const Progress& progress = Progress::none());

// loadScene, then the above.
Result<SimulationReport> simulate(const std::string& sceneNameOrPath, const std::string& outDir,
                                  const SimulationSettings& settings,
                                  const Progress& progress = Progress::none());

}  // namespace traverse::sim
