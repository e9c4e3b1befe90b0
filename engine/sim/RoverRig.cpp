#include "sim/RoverRig.hpp"

#include <cmath>
#include <limits>
#include <random>

#include "sim/Random.hpp"
#include "sim/Panes.hpp"
#include "sim/PlanarBeam.hpp"

namespace traverse::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;


double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

Status RplidarSettings::validate() const {
  if (beams < 8 || beams > 8000 || !(rate > 0 && rate <= 50)) {
    return Error::invalid("RPLidar scans need 8..8000 beams at (0, 50] Hz");
  }
  if (!(minRange >= 0) || !(maxRange > minRange)) {
    return Error::invalid("RPLidar range limits need 0 <= min < max");
  }
  if (!(rangeNoise >= 0) || !(resolution >= 0) || !(glassReturn >= 0 && glassReturn <= 1)) {
    return Error::invalid("RPLidar noise, resolution and glass share must be >= 0");
  }
  return Status::success();
}

Status OdometrySettings::validate() const {
  if (!(rate > 0 && rate <= 1000)) return Error::invalid("the odometry rate must be (0, 1000] Hz");
  if (!(scaleError >= 0) || !(headingDrift >= 0) || !(noise >= 0)) {
    return Error::invalid("odometry errors must be >= 0");
  }
  return Status::success();
}

Status RoverMountSettings::validate() const {
  for (double v : {x, y, z, yawDeg, pitchDeg}) {
    if (!std::isfinite(v)) return Error::invalid("the rover's vertical mount must be finite");
  }
  if (Eigen::Vector3d(x, y, z).norm() > 1.0) {
    return Error::invalid("the rover's vertical scanner must be mounted within 1 m of base_link");
  }
  return Status::success();
}

Eigen::Isometry3d RoverMountSettings::baseFromVertical() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(x, y, z));
  T.rotate(Eigen::AngleAxisd(yawDeg * kPi / 180, Eigen::Vector3d::UnitZ()));
  T.rotate(Eigen::AngleAxisd(pitchDeg * kPi / 180, Eigen::Vector3d::UnitY()));
  return T;
}

Eigen::Isometry3d roverVerticalExtrinsics() { return RoverMountSettings{}.baseFromVertical(); }

std::vector<std::pair<std::string, Eigen::Isometry3d>> roverFrames(const RoverMountSettings& m) {
  return {{"laser_horizontal", Eigen::Isometry3d::Identity()},
          {"laser_vertical", m.baseFromVertical()}};
}

msg::TFMessage roverTfStatic(const RoverMountSettings& m, double stamp) {
  msg::TFMessage tf;
  for (const auto& [frame, T] : roverFrames(m)) {
    const Eigen::Quaterniond q(T.linear());
    const Eigen::Vector3d& p = T.translation();
    tf.transforms.push_back({{0, msg::Time::fromSec(stamp), "base_link"}, frame,
                             {{p.x(), p.y(), p.z()}, {q.x(), q.y(), q.z(), q.w()}}});
  }
  return tf;
}

WalkSettings roverMotionSettings() {
  WalkSettings w;
  w.minSpeed = 0.2;
  w.maxSpeed = 0.4;
  w.rampTime = 1.5;
  w.turnRadius = 0.3;
  w.sensorHeight = kRoverScannerHeight;
  w.bounceAmplitude = 0.002;  // rough floor
  w.stepFrequency = 3.0;      // vibration of the four small wheels
  w.swayAmplitude = 0.0;
  w.pitchAmplitudeDeg = 0.3;
  w.rollAmplitudeDeg = 0.3;
  w.yawAmplitudeDeg = 0.2;
  return w;
}

RplidarModel::RplidarModel(const RayCaster& caster, const Trajectory& world_from_base,
                           const Eigen::Isometry3d& base_from_scanner,
                           const RplidarSettings& settings, std::uint64_t seed,
                           std::uint64_t stream, double firstScanTime)
    : caster_(caster),
      trajectory_(world_from_base),
      baseFromScanner_(base_from_scanner),
      settings_(settings),
      seed_(seed),
      stream_(stream),
      firstScanTime_(firstScanTime) {}

std::size_t RplidarModel::scanCount() const {
  if (trajectory_.empty()) return 0;
  const double span = trajectory_.endTime() - firstScanTime_;
  if (span < settings_.scanTime()) return 0;
  return static_cast<std::size_t>(std::floor(span / settings_.scanTime() + 1e-9));
}

void RplidarModel::setCovered(std::vector<std::pair<double, double>> windows,
                              double returnShare) {
  covered_ = std::move(windows);
  coverReturn_ = returnShare;
}

Ray RplidarModel::beamRay(std::size_t index, int beam) const {
  const auto& s = settings_;
  const double t = firstScanTime_ + static_cast<double>(index) * s.scanTime() +
                   beam * s.scanTime() / s.beams;
  return planarBeamRay(trajectory_, t, baseFromScanner_, -kPi + beam * 2 * kPi / s.beams,
                       s.minRange, s.maxRange);
}

float RplidarModel::trueRange(std::size_t index, int beam) const {
  return trueRangeAlong(caster_, beamRay(index, beam));
}

msg::LaserScan RplidarModel::scan(std::size_t index, const std::string& frameId) const {
  const auto& s = settings_;
  msg::LaserScan out;
  const double start = firstScanTime_ + static_cast<double>(index) * s.scanTime();
  out.header.seq = static_cast<std::uint32_t>(index);
  out.header.stamp = msg::Time::fromSec(start);
  out.header.frameId = frameId;
  out.angleIncrement = static_cast<float>(2 * kPi / s.beams);
  out.angleMin = static_cast<float>(-kPi);
  out.angleMax = static_cast<float>(-kPi + (s.beams - 1) * 2 * kPi / s.beams);
  out.scanTime = static_cast<float>(s.scanTime());
  out.timeIncrement = static_cast<float>(s.scanTime() / s.beams);
  out.rangeMin = static_cast<float>(s.minRange);
  out.rangeMax = static_cast<float>(s.maxRange);
  std::vector<Ray> rays(static_cast<std::size_t>(s.beams));
  for (int b = 0; b < s.beams; ++b) rays[static_cast<std::size_t>(b)] = beamRay(index, b);
  const auto hits = caster_.cast(rays);
  std::mt19937_64 rng(mixSeed(seed_ ^ (stream_ << 32), index));
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const float inf = std::numeric_limits<float>::infinity();
  out.ranges.assign(rays.size(), inf);
  out.intensities.assign(rays.size(), 0.0f);
  for (std::size_t b = 0; b < rays.size(); ++b) {
    const double t = start + static_cast<double>(b) * s.scanTime() / s.beams;
    bool covered = false;
    for (const auto& w : covered_) covered = covered || (t >= w.first && t < w.second);
    if (covered) {
      if (u01(rng) < coverReturn_) {
        out.ranges[b] = static_cast<float>(0.40 + 0.10 * u01(rng));
        out.intensities[b] = 47.0f;
      }
      continue;
    }
    Hit h = hits[b];
    float distance = h.distance;
    if (h.hit() && isPaneSurface(caster_.surfaceOf(h)) &&
        u01(rng) >= s.glassReturn) {
      // Past the pane and its own back face (a pane is a thin box).
      const Hit beyond = castPastPanes(caster_, rays[b], h.distance);
      distance = beyond.hit() ? beyond.distance : -1.0f;
    }
    if (!h.hit() || distance < 0) continue;
    double range = distance * (1.0 + s.rangeNoise * n01(rng));
    if (s.resolution > 0) range = std::round(range / s.resolution) * s.resolution;
    if (range < s.minRange || range > s.maxRange) continue;
    out.ranges[b] = static_cast<float>(range);
    out.intensities[b] = 47.0f;  // the A1's best quality value
  }
  return out;
}

std::vector<msg::Odometry> simulateOdometry(const Trajectory& traj, const OdometrySettings& s,
                                            std::uint64_t seed) {
  std::vector<msg::Odometry> out;
  if (traj.size() < 2) return out;
  std::mt19937_64 rng(mixSeed(seed, 0x0d0));
  std::normal_distribution<double> n01(0.0, 1.0);
  const double scale = 1.0 + s.scaleError * n01(rng);
  const double drift = s.headingDrift * n01(rng);
  const double dt = 1.0 / s.rate;
  double x = 0, y = 0, yaw = 0;
  auto previous = traj.at(traj.startTime());
  std::uint32_t seq = 0;
  for (double t = traj.startTime(); t <= traj.endTime() + 1e-9; t = traj.startTime() + ++seq * dt) {
    const auto now = traj.at(std::min(t, traj.endTime()));
    if (!now || !previous) break;
    const Eigen::Isometry3d delta = previous->transform().inverse() * now->transform();
    const double dx = delta.translation().x(), dy = delta.translation().y();
    const double step = std::hypot(dx, dy) * scale * (1.0 + s.noise * n01(rng));
    const double heading = std::atan2(dy, dx);
    const double dyaw = (seq == 0 ? 0.0 : drift * dt) + wrap(yawOf(delta.linear()));
    x += step * std::cos(yaw + (std::hypot(dx, dy) > 1e-9 ? heading : 0.0));
    y += step * std::sin(yaw + (std::hypot(dx, dy) > 1e-9 ? heading : 0.0));
    yaw = wrap(yaw + dyaw);
    msg::Odometry o;
    o.header.seq = seq;
    o.header.stamp = msg::Time::fromSec(t);
    o.header.frameId = "odom";
    o.childFrameId = "base_link";
    o.position = {x, y, 0.0};
    o.orientation = {0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)};
    o.linearVelocity = {seq == 0 ? 0.0 : step / dt, 0.0, 0.0};
    o.angularVelocity = {0.0, 0.0, seq == 0 ? 0.0 : dyaw / dt};
    for (int i = 0; i < 6; ++i) {
      o.poseCovariance[i * 7] = i < 2 ? 1e-3 : (i == 5 ? 1e-2 : 1e6);
      o.twistCovariance[i * 7] = i == 0 ? 1e-3 : (i == 5 ? 1e-2 : 1e6);
    }
    out.push_back(o);
    previous = now;
  }
  return out;
}

}  // namespace traverse::sim
