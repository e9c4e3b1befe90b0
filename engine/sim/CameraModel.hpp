#pragma once
// Two webcams on the rig (front and back), rendered by ray casting the scene, with known
// motion blur; and images.json, the per-frame ground truth of that blur.
//
// Pinhole, no distortion: `width` x `height` pixels, horizontal field of view `hfovDeg`,
// optical frame z forward, x right, y down. Each pixel shows the surface class's colour,
// shaded by the incidence angle, times a procedural texture (random grey tiles of 5 cm and
// 20 cm fixed to the surfaces) so sharpness is measurable. A frame's stamp is the middle of
// its exposure. Motion blur is a linear kernel: the image-plane displacement of 9 scene
// points seen across the frame between the exposure's start and end poses (RMS along the
// main direction), plus a random angular shake (1-sigma `shakeRate` per axis and frame);
// then optics (Gaussian, sigma 0.5 px), sensor noise and JPEG.
// Thread-safe: render() may run on several threads; deterministic per (seed, camera, frame).
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "core/Trajectory.hpp"
#include "sim/RayCaster.hpp"

namespace traverse::sim {

struct CameraSettings {
  bool enabled = true;
  int width = 640;
  int height = 480;
  double hfovDeg = 60.0;
  double rate = 5.0;        // [Hz] frames per camera
  double exposure = 0.02;   // [s]
  double shakeRate = 0.05;  // [rad/s] 1-sigma random angular rate during the exposure
  double noise = 2.0;       // [grey levels] 1-sigma sensor noise
  int jpegQuality = 85;
  Status validate() const;
  double focalLength() const;  // [px]
};

struct CameraMount {
  std::string topic;                 // "/camera/front/image_raw/compressed"
  std::string frameId;               // "camera_front" (optical frame)
  Eigen::Isometry3d sensorFromCamera = Eigen::Isometry3d::Identity();
};

// Front and back cameras of a rig whose sensor frame is x forward, y left, z up, placed
// `below` metres under the sensor (the backpack VLP-16 pole: 0.45 m).
std::vector<CameraMount> frontBackCameras(double below);

struct CameraFrame {
  std::string topic;
  std::string frameId;
  std::size_t index = 0;
  double stamp = 0.0;       // [s] ROS time, middle of the exposure
  double blurLength = 0.0;  // [px] length of the linear motion kernel applied
  double blurAngle = 0.0;   // [deg] its direction in the image (0 = +x, 90 = +y down)
  double sharpness = 1.0;   // Laplacian variance of the blurred frame / of the sharp render
  double meanGrey = 0.0;    // [0, 255] of the sharp render
  std::vector<std::uint8_t> jpeg;
};

class CameraModel {
 public:
  CameraModel(const RayCaster& caster, const Trajectory& world_from_sensor,
              const CameraSettings& settings, std::uint64_t seed);

  std::size_t frameCount() const;  // per camera, inside the trajectory's span
  double frameTime(std::size_t index) const;  // [s] middle of the exposure
  CameraFrame render(const CameraMount& mount, std::size_t cameraIndex,
                     std::size_t frameIndex) const;
  const CameraSettings& settings() const { return settings_; }

 private:
  const RayCaster& caster_;
  const Trajectory& trajectory_;
  CameraSettings settings_;
  std::uint64_t seed_;
};

// images.json: {"cameras": [{topic, frameId, width, height, fx, fy, cx, cy, exposure,
// sensorFromCamera: {translation, quaternion xyzw}}], "frames": [{topic, stamp, index,
// blurLength, blurAngle, sharpness, meanGrey, bytes}]}.
std::string imagesJson(const std::vector<CameraMount>& mounts, const CameraSettings& settings,
                       const std::vector<CameraFrame>& frames);

}  // namespace traverse::sim
