#include "sim/HokuyoRig.hpp"

#include <cmath>
#include <limits>
#include <random>

#include "sim/Panes.hpp"
#include "sim/PlanarBeam.hpp"
#include "sim/Random.hpp"

namespace traverse::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

Eigen::Isometry3d mountPose(const Eigen::Vector3d& t, double yawDeg, bool vertical) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(t);
  T.rotate(Eigen::AngleAxisd(yawDeg * kDeg, Eigen::Vector3d::UnitZ()));
  if (vertical) T.rotate(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()));
  return T;
}

}  // namespace

Status HokuyoSettings::validate() const {
  if (beams < 8 || beams > 8000 || !(fovDeg > 0 && fovDeg <= 360) || !(rate > 0 && rate <= 100)) {
    return Error::invalid("Hokuyo scans need 8..8000 beams over (0, 360] deg at (0, 100] Hz");
  }
  if (stepsPerRevolution < beams) {
    return Error::invalid("a Hokuyo revolution needs at least as many steps as beams");
  }
  if (!(minRange >= 0) || !(maxRange > minRange)) {
    return Error::invalid("Hokuyo range limits need 0 <= min < max");
  }
  if (!(noiseNear >= 0) || !(noiseFar >= 0) || !(nearLimit > 0) ||
      !(glassReturn >= 0 && glassReturn <= 1)) {
    return Error::invalid("Hokuyo noise must be >= 0 and the glass share within [0, 1]");
  }
  return Status::success();
}

double HokuyoSettings::angleIncrement() const {
  return fovDeg * kDeg / (beams - 1);
}
double HokuyoSettings::angleMin() const {
  return -fovDeg * kDeg / 2;
}

std::vector<LrfMount> hokuyoMounts() {
  return {
      {"front", "/scan_front", "laser_front", mountPose({0.12, 0.0, 0.10}, 0.0, false)},
      {"left", "/scan_left", "laser_left", mountPose({0.0, 0.15, 0.25}, 30.0, true)},
      {"right", "/scan_right", "laser_right", mountPose({0.0, -0.15, 0.25}, -30.0, true)},
  };
}

WalkSettings pioneerMotionSettings() {
  WalkSettings w;
  w.minSpeed = 0.2;
  w.maxSpeed = 0.4;
  w.rampTime = 1.5;
  w.turnRadius = 0.4;
  w.sensorHeight = kPioneerPlateHeight;
  w.bounceAmplitude = 0.001;  // pneumatic wheels on a smooth floor
  w.stepFrequency = 2.0;
  w.swayAmplitude = 0.0;
  w.pitchAmplitudeDeg = 0.15;
  w.rollAmplitudeDeg = 0.15;
  w.yawAmplitudeDeg = 0.1;
  return w;
}

HokuyoModel::HokuyoModel(const RayCaster& caster, const Trajectory& world_from_base, LrfMount mount,
                         const HokuyoSettings& settings, std::uint64_t seed, std::uint64_t stream,
                         double firstScanTime)
    : caster_(caster),
      trajectory_(world_from_base),
      mount_(std::move(mount)),
      settings_(settings),
      seed_(seed),
      stream_(stream),
      firstScanTime_(firstScanTime) {}

std::size_t HokuyoModel::scanCount() const {
  if (trajectory_.empty()) return 0;
  const double span = trajectory_.endTime() - firstScanTime_;
  if (span < settings_.scanTime()) return 0;
  return static_cast<std::size_t>(std::floor(span / settings_.scanTime() + 1e-9));
}

void HokuyoModel::setCovered(std::vector<std::pair<double, double>> windows, double returnShare) {
  covered_ = std::move(windows);
  coverReturn_ = returnShare;
}

Ray HokuyoModel::beamRay(std::size_t index, int beam) const {
  const auto& s = settings_;
  const double t =
      firstScanTime_ + static_cast<double>(index) * s.scanTime() + beam * s.timeIncrement();
  return planarBeamRay(trajectory_, t, mount_.baseFromScanner,
                       s.angleMin() + beam * s.angleIncrement(), s.minRange, s.maxRange);
}

float HokuyoModel::trueRange(std::size_t index, int beam) const {
  return trueRangeAlong(caster_, beamRay(index, beam));
}

msg::LaserScan HokuyoModel::scan(std::size_t index) const {
  const auto& s = settings_;
  msg::LaserScan out;
  const double start = firstScanTime_ + static_cast<double>(index) * s.scanTime();
  out.header.seq = static_cast<std::uint32_t>(index);
  out.header.stamp = msg::Time::fromSec(start);
  out.header.frameId = mount_.frameId;
  out.angleMin = static_cast<float>(s.angleMin());
  out.angleMax = static_cast<float>(-s.angleMin());
  out.angleIncrement = static_cast<float>(s.angleIncrement());
  out.timeIncrement = static_cast<float>(s.timeIncrement());
  out.scanTime = static_cast<float>(s.scanTime());
  out.rangeMin = static_cast<float>(s.minRange);
  out.rangeMax = static_cast<float>(s.maxRange);
  std::vector<Ray> rays(static_cast<std::size_t>(s.beams));
  for (int b = 0; b < s.beams; ++b) rays[static_cast<std::size_t>(b)] = beamRay(index, b);
  const auto hits = caster_.cast(rays);
  std::mt19937_64 rng(mixSeed(seed_ ^ (stream_ << 40), index));
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  out.ranges.assign(rays.size(), std::numeric_limits<float>::infinity());
  out.intensities.assign(rays.size(), 0.0f);
  for (std::size_t b = 0; b < rays.size(); ++b) {
    const double t = start + static_cast<double>(b) * s.timeIncrement();
    bool covered = false;
    for (const auto& w : covered_) covered = covered || (t >= w.first && t < w.second);
    if (covered) {
      if (u01(rng) < coverReturn_) {
        out.ranges[b] = static_cast<float>(0.40 + 0.10 * u01(rng));
        out.intensities[b] = 4000.0f;
      }
      continue;
    }
    const Hit h = hits[b];
    float distance = h.distance;
    float cosine = std::abs(h.normal.dot(rays[b].direction));
    if (h.hit() && isPaneSurface(caster_.surfaceOf(h)) &&
        u01(rng) >= s.glassReturn) {
      const Hit beyond = castPastPanes(caster_, rays[b], h.distance);
      distance = beyond.distance;
      cosine = std::abs(beyond.normal.dot(rays[b].direction));
    }
    if (!h.hit() || distance < 0) continue;
    const double sigma = distance <= s.nearLimit ? s.noiseNear : s.noiseFar;
    const double range = distance + sigma * n01(rng);
    if (range < s.minRange || range > s.maxRange) continue;
    out.ranges[b] = static_cast<float>(range);
    // Returned signal: stronger head-on and near, as the UTM-30LX's intensity channel.
    out.intensities[b] = static_cast<float>(
        std::round(500.0 + 7000.0 * cosine / std::max(1.0, range * range / 4.0)));
  }
  return out;
}

}  // namespace traverse::sim
