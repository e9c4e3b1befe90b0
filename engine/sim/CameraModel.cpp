#include "sim/CameraModel.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "sim/Random.hpp"

namespace traverse::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Base colour (B, G, R in [0, 1]) of a surface class.
Eigen::Vector3f albedo(SurfaceClass c) {
  switch (c) {
    case SurfaceClass::Floor: return {0.35f, 0.45f, 0.55f};
    case SurfaceClass::Ceiling: return {0.85f, 0.85f, 0.85f};
    case SurfaceClass::Wall: return {0.70f, 0.75f, 0.78f};
    case SurfaceClass::Pillar: return {0.55f, 0.60f, 0.62f};
    case SurfaceClass::Door: return {0.20f, 0.35f, 0.55f};
    case SurfaceClass::Window: return {0.80f, 0.70f, 0.55f};
    case SurfaceClass::Glass: return {0.75f, 0.72f, 0.60f};
    case SurfaceClass::Furniture: return {0.25f, 0.40f, 0.60f};
    case SurfaceClass::Person: return {0.30f, 0.30f, 0.70f};
    case SurfaceClass::Unknown: break;
  }
  return {0.5f, 0.5f, 0.5f};
}

float tileHash(std::int64_t a, std::int64_t b, std::uint64_t salt) {
  const auto h = mixSeed(static_cast<std::uint64_t>(a) * 73856093ull ^ salt,
                         static_cast<std::uint64_t>(b) * 19349663ull);
  return static_cast<float>(h >> 40) / static_cast<float>(1ull << 24);
}

// Procedural texture in [0, 1] at world point p on a face with normal n.
float texture(const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  int axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  const float a = p[(axis + 1) % 3], b = p[(axis + 2) % 3];
  const auto salt = static_cast<std::uint64_t>(axis) + static_cast<std::uint64_t>(
                                                           std::floor(p[axis] * 2.0f)) * 7;
  const float fine = tileHash(static_cast<std::int64_t>(std::floor(a / 0.05f)),
                              static_cast<std::int64_t>(std::floor(b / 0.05f)), salt);
  const float coarse = tileHash(static_cast<std::int64_t>(std::floor(a / 0.2f)),
                                static_cast<std::int64_t>(std::floor(b / 0.2f)), salt + 99);
  return 0.6f * fine + 0.4f * coarse;
}

double laplacianVariance(const cv::Mat& bgr) {
  cv::Mat grey, lap;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Laplacian(grey, lap, CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(lap, mean, sd);
  return sd[0] * sd[0];
}

// A normalised linear motion kernel of `length` px along `angle` [rad].
cv::Mat motionKernel(double length, double angle) {
  const int half = static_cast<int>(std::ceil(length / 2)) + 1;
  cv::Mat k = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
  const int samples = std::max(2, static_cast<int>(std::ceil(length * 4)));
  for (int i = 0; i < samples; ++i) {
    const double s = (static_cast<double>(i) / (samples - 1) - 0.5) * length;
    const double x = half + s * std::cos(angle), y = half + s * std::sin(angle);
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
    k.at<float>(y0, x0) += (1 - fx) * (1 - fy);
    k.at<float>(y0, x0 + 1) += fx * (1 - fy);
    k.at<float>(y0 + 1, x0) += (1 - fx) * fy;
    k.at<float>(y0 + 1, x0 + 1) += fx * fy;
  }
  return k / cv::sum(k)[0];
}

Eigen::Isometry3d poseAt(const Trajectory& traj, double t) {
  const auto p = traj.at(t);
  return p ? p->transform() : Eigen::Isometry3d::Identity();
}

}  // namespace

Status CameraSettings::validate() const {
  if (width < 16 || height < 16 || width > 4096 || height > 4096) {
    return Error::invalid("camera images must be 16..4096 pixels on each side");
  }
  if (!(hfovDeg > 5 && hfovDeg < 170)) return Error::invalid("camera HFOV must be 5..170 deg");
  if (!(rate > 0 && rate <= 60)) return Error::invalid("the camera rate must be in (0, 60] Hz");
  if (!(exposure > 0 && exposure < 1.0 / rate)) {
    return Error::invalid("the camera exposure must be > 0 and shorter than a frame");
  }
  if (!(shakeRate >= 0) || !(noise >= 0) || jpegQuality < 1 || jpegQuality > 100) {
    return Error::invalid("camera shake and noise must be >= 0, JPEG quality 1..100");
  }
  return Status::success();
}

double CameraSettings::focalLength() const {
  return 0.5 * width / std::tan(0.5 * hfovDeg * kPi / 180.0);
}

std::vector<CameraMount> frontBackCameras(double below) {
  Eigen::Matrix3d opticalInSensor;  // columns: optical x (right), y (down), z (forward)
  opticalInSensor << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  CameraMount front, back;
  front.topic = "/camera/front/image_raw/compressed";
  front.frameId = "camera_front";
  front.sensorFromCamera.linear() = opticalInSensor;
  front.sensorFromCamera.translation() = Eigen::Vector3d(0.15, 0.0, -below);
  back.topic = "/camera/back/image_raw/compressed";
  back.frameId = "camera_back";
  back.sensorFromCamera.linear() =
      Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix() * opticalInSensor;
  back.sensorFromCamera.translation() = Eigen::Vector3d(-0.25, 0.0, -below);
  return {front, back};
}

CameraModel::CameraModel(const RayCaster& caster, const Trajectory& world_from_sensor,
                         const CameraSettings& settings, std::uint64_t seed)
    : caster_(caster), trajectory_(world_from_sensor), settings_(settings), seed_(seed) {}

std::size_t CameraModel::frameCount() const {
  if (trajectory_.empty()) return 0;
  const double span = trajectory_.endTime() - trajectory_.startTime() - settings_.exposure;
  if (span < 0) return 0;
  return static_cast<std::size_t>(std::floor(span * settings_.rate + 1e-9)) + 1;
}

double CameraModel::frameTime(std::size_t index) const {
  return trajectory_.startTime() + 0.5 * settings_.exposure +
         static_cast<double>(index) / settings_.rate;
}

CameraFrame CameraModel::render(const CameraMount& mount, std::size_t cameraIndex,
                                std::size_t frameIndex) const {
  const auto& s = settings_;
  CameraFrame out;
  out.topic = mount.topic;
  out.frameId = mount.frameId;
  out.index = frameIndex;
  out.stamp = frameTime(frameIndex);
  const double f = s.focalLength(), cx = 0.5 * s.width, cy = 0.5 * s.height;
  const Eigen::Isometry3d mid = poseAt(trajectory_, out.stamp) * mount.sensorFromCamera;
  const Eigen::Matrix3f R = mid.linear().cast<float>();
  const Eigen::Vector3f origin = mid.translation().cast<float>();

  const std::size_t n = static_cast<std::size_t>(s.width) * s.height;
  std::vector<Ray> rays(n);
  for (int v = 0; v < s.height; ++v) {
    for (int u = 0; u < s.width; ++u) {
      Ray& r = rays[static_cast<std::size_t>(v) * s.width + u];
      r.origin = origin;
      r.direction = (R * Eigen::Vector3f(static_cast<float>((u + 0.5 - cx) / f),
                                         static_cast<float>((v + 0.5 - cy) / f), 1.0f))
                        .normalized();
      r.minRange = 0.05f;
      r.maxRange = 100.0f;
      r.time = out.stamp;  // people where they are at mid-exposure
    }
  }
  std::vector<Hit> hits(n);
  caster_.cast(rays.data(), hits.data(), n);

  cv::Mat sharp(s.height, s.width, CV_8UC3);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f bgr(0.95f, 0.92f, 0.85f);  // daylight through an opening
    if (hits[i].hit()) {
      const auto surface = caster_.surfaceOf(hits[i]);
      const Eigen::Vector3f p = rays[i].origin + rays[i].direction * hits[i].distance;
      const float shade = 0.35f + 0.65f * std::abs(hits[i].normal.dot(rays[i].direction));
      const float fade = 1.0f / (1.0f + 0.02f * hits[i].distance);
      bgr = albedo(surface) * shade * fade * (0.45f + 0.55f * texture(p, hits[i].normal));
    }
    auto* px = sharp.ptr<cv::Vec3b>(static_cast<int>(i / s.width)) + (i % s.width);
    for (int c = 0; c < 3; ++c) {
      (*px)[c] = static_cast<std::uint8_t>(std::clamp(bgr[c] * 255.0f, 0.0f, 255.0f));
    }
  }

  // The blur kernel: where 9 points seen at mid-exposure move over the exposure.
  std::mt19937_64 rng(mixSeed(seed_, 0xca3e000 + cameraIndex * 1000003 + frameIndex));
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Vector3d shake(n01(rng), n01(rng), n01(rng));
  const Eigen::Isometry3d begin =
      poseAt(trajectory_, out.stamp - 0.5 * s.exposure) * mount.sensorFromCamera;
  Eigen::Isometry3d end =
      poseAt(trajectory_, out.stamp + 0.5 * s.exposure) * mount.sensorFromCamera;
  const Eigen::Vector3d shakeAngle = shake * s.shakeRate * s.exposure;
  if (shakeAngle.norm() > 0) {
    end.linear() = end.linear() * Eigen::AngleAxisd(shakeAngle.norm(), shakeAngle.normalized())
                                      .toRotationMatrix();
  }
  auto project = [&](const Eigen::Isometry3d& T, const Eigen::Vector3d& p) {
    const Eigen::Vector3d c = T.inverse() * p;
    return Eigen::Vector2d(f * c.x() / std::max(c.z(), 0.05) + cx,
                           f * c.y() / std::max(c.z(), 0.05) + cy);
  };
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (int gy = 1; gy <= 3; ++gy) {
    for (int gx = 1; gx <= 3; ++gx) {
      const std::size_t i = static_cast<std::size_t>(gy * s.height / 4) * s.width +
                            static_cast<std::size_t>(gx * s.width / 4);
      const float depth = hits[i].hit() ? hits[i].distance : 20.0f;
      const Eigen::Vector3d p = (rays[i].origin + rays[i].direction * depth).cast<double>();
      const Eigen::Vector2d d = project(end, p) - project(begin, p);
      scatter += d * d.transpose() / 9.0;
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  out.blurLength = std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
  const Eigen::Vector2d dir = eig.eigenvectors().col(1);
  double angle = std::atan2(dir.y(), dir.x());
  if (angle < 0) angle += kPi;
  out.blurAngle = angle * 180.0 / kPi;

  cv::Mat optics, blurred;
  cv::GaussianBlur(sharp, optics, cv::Size(0, 0), 0.5);
  if (out.blurLength >= 0.5) {
    cv::filter2D(optics, blurred, -1, motionKernel(out.blurLength, angle), cv::Point(-1, -1), 0,
                 cv::BORDER_REFLECT);
  } else {
    blurred = optics;
  }
  const double sharpVar = laplacianVariance(optics);
  out.sharpness = sharpVar > 0 ? laplacianVariance(blurred) / sharpVar : 1.0;
  out.meanGrey = cv::mean(sharp).val[0] / 3 + cv::mean(sharp).val[1] / 3 +
                 cv::mean(sharp).val[2] / 3;
  if (s.noise > 0) {
    cv::Mat noise(blurred.size(), CV_16SC3);
    cv::RNG noiseRng(mixSeed(seed_, 0x401 + cameraIndex * 7919 + frameIndex));
    noiseRng.fill(noise, cv::RNG::NORMAL, 0, s.noise);
    cv::Mat wide;
    blurred.convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(blurred, CV_8UC3);
  }
  cv::imencode(".jpg", blurred, out.jpeg, {cv::IMWRITE_JPEG_QUALITY, s.jpegQuality});
  return out;
}

std::string imagesJson(const std::vector<CameraMount>& mounts, const CameraSettings& s,
                       const std::vector<CameraFrame>& frames) {
  std::ostringstream out;
  out << std::setprecision(15) << "{\n  \"cameras\": [";
  for (std::size_t i = 0; i < mounts.size(); ++i) {
    const auto& m = mounts[i];
    const Eigen::Quaterniond q(m.sensorFromCamera.linear());
    const auto& t = m.sensorFromCamera.translation();
    out << (i ? ",\n" : "\n") << "    {\"topic\": \"" << m.topic << "\", \"frameId\": \""
        << m.frameId << "\", \"width\": " << s.width << ", \"height\": " << s.height
        << ", \"fx\": " << s.focalLength() << ", \"fy\": " << s.focalLength()
        << ", \"cx\": " << 0.5 * s.width << ", \"cy\": " << 0.5 * s.height
        << ", \"rate\": " << s.rate << ", \"exposure\": " << s.exposure
        << ", \"sensorFromCamera\": {\"translation\": [" << t.x() << ", " << t.y() << ", "
        << t.z() << "], \"quaternion\": [" << q.x() << ", " << q.y() << ", " << q.z() << ", "
        << q.w() << "]}}";
  }
  out << "\n  ],\n  \"frames\": [";
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    out << (i ? ",\n" : "\n") << "    {\"topic\": \"" << f.topic << "\", \"stamp\": " << f.stamp
        << ", \"index\": " << f.index << ", \"blurLength\": " << f.blurLength
        << ", \"blurAngle\": " << f.blurAngle << ", \"sharpness\": " << f.sharpness
        << ", \"meanGrey\": " << f.meanGrey << ", \"bytes\": " << f.jpeg.size() << "}";
  }
  out << (frames.empty() ? "]\n}\n" : "\n  ]\n}\n");
  return out.str();
}

}  // namespace traverse::sim
