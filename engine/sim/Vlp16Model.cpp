#include "sim/Vlp16Model.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "sim/Random.hpp"

namespace traverse::sim {
namespace {

// Firing order of the VLP-16 (user manual, table 9-1): elevation of channel 0..15.
constexpr std::array<int, 16> kElevationDeg = {-15, 1, -13, 3, -11, 5, -9, 7,
                                                -7, 9, -5, 11, -3, 13, -1, 15};
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

bool isPane(SurfaceClass c) { return c == SurfaceClass::Glass || c == SurfaceClass::Window; }

// What a firing that met a pane reports: the pane, a mirrored ghost or the surface beyond.
// Returns the range along the original ray (< 0: no return) and the surface that answered.
float throughGlass(const RayCaster& caster, const Ray& ray, const Hit& pane, double u,
                   const Vlp16Settings& s, SurfaceClass& surface, Hit& answer) {
  const Eigen::Vector3f at = ray.origin + ray.direction * pane.distance;
  Ray next = ray;
  next.minRange = 0.002f;
  next.maxRange = ray.maxRange - pane.distance;
  if (u < s.glassReturn) return pane.distance;
  if (u < s.glassReturn + s.glassMirror) {
    next.direction = ray.direction - 2.0f * ray.direction.dot(pane.normal) * pane.normal;
  }
  next.origin = at;
  answer = caster.cast(next);
  if (!answer.hit()) return -1.0f;
  surface = caster.surfaceOf(answer);
  if (isPane(surface)) return -1.0f;  // a second pane: too weak to come back
  return pane.distance + answer.distance;
}

}  // namespace

Status Vlp16Settings::validate() const {
  if (!(firingCycle > 0) || !(channelSpacing > 0) || channelSpacing * 16 > firingCycle) {
    return Error::invalid("VLP-16 timing needs 16 channel spacings inside one firing cycle");
  }
  if (firingsPerSweep < 1) return Error::invalid("VLP-16 sweeps need at least one firing");
  if (!(rangeNoise >= 0) || !(rangeResolution >= 0)) {
    return Error::invalid("VLP-16 range noise and resolution must be >= 0");
  }
  if (!(glassReturn >= 0) || !(glassMirror >= 0) || glassReturn + glassMirror > 1) {
    return Error::invalid("VLP-16 glass shares need return + mirror <= 1");
  }
  if (!(minRange >= 0) || !(maxRange > minRange)) {
    return Error::invalid("VLP-16 range limits need 0 <= min < max");
  }
  return Status::success();
}

double vlp16Elevation(int channel) { return kElevationDeg.at(channel); }

std::uint16_t vlp16Ring(int channel) {
  return static_cast<std::uint16_t>((kElevationDeg.at(channel) + 15) / 2);
}

Eigen::Vector3f vlp16Direction(int channel, double azimuthRad) {
  const double w = kElevationDeg.at(channel) * kDegToRad;
  // Clockwise seen from above: azimuth grows from +x towards -y.
  return Eigen::Vector3d(std::cos(w) * std::cos(azimuthRad), -std::cos(w) * std::sin(azimuthRad),
                         std::sin(w))
      .cast<float>();
}

float simulatedIntensity(SurfaceClass surface, float cosIncidence) {
  float reflectivity = 40.0f;
  switch (surface) {
    case SurfaceClass::Floor: reflectivity = 25.0f; break;
    case SurfaceClass::Ceiling: reflectivity = 70.0f; break;
    case SurfaceClass::Wall: reflectivity = 55.0f; break;
    case SurfaceClass::Pillar: reflectivity = 50.0f; break;
    case SurfaceClass::Door: reflectivity = 35.0f; break;
    case SurfaceClass::Window: reflectivity = 8.0f; break;
    case SurfaceClass::Glass: reflectivity = 6.0f; break;
    case SurfaceClass::Furniture: reflectivity = 45.0f; break;
    case SurfaceClass::Person: reflectivity = 20.0f; break;
    case SurfaceClass::Unknown: break;
  }
  return reflectivity * (0.3f + 0.7f * std::abs(cosIncidence));
}

Vlp16Model::Vlp16Model(const RayCaster& caster, const Trajectory& world_from_sensor,
                       const Vlp16Settings& settings, std::uint64_t seed, double firstSweepTime)
    : caster_(caster),
      trajectory_(world_from_sensor),
      settings_(settings),
      seed_(seed),
      firstSweepTime_(firstSweepTime) {}

void Vlp16Model::setCovered(std::vector<std::pair<double, double>> windows, double returnShare) {
  covered_ = std::move(windows);
  coverReturn_ = returnShare;
}

std::size_t Vlp16Model::sweepCount() const {
  if (trajectory_.empty()) return 0;
  const double span = trajectory_.endTime() - firstSweepTime_;
  if (span < settings_.sweepDuration()) return 0;
  return static_cast<std::size_t>(std::floor(span / settings_.sweepDuration() + 1e-9));
}

bool Vlp16Model::isCovered(double t) const {
  for (const auto& w : covered_) {
    if (t >= w.first && t < w.second) return true;
  }
  return false;
}

Sweep Vlp16Model::sweep(std::size_t index) const {
  const auto& s = settings_;
  Sweep out;
  out.index = index;
  out.startTime = firstSweepTime_ + static_cast<double>(index) * s.sweepDuration();
  const std::size_t n = static_cast<std::size_t>(s.firingsPerSweep) * 16;
  const double degPerSecond = s.azimuthStepDeg / s.firingCycle;

  std::vector<Ray> rays(n);
  std::vector<Eigen::Vector3f> localDirs(n);
  std::vector<float> times(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int channel = static_cast<int>(k % 16);
    const double dt = static_cast<double>(k / 16) * s.firingCycle + channel * s.channelSpacing;
    const auto pose = trajectory_.at(out.startTime + dt);
    const auto T = pose ? pose->transform() : Eigen::Isometry3d::Identity();
    localDirs[k] = vlp16Direction(channel, degPerSecond * dt * kDegToRad);
    times[k] = static_cast<float>(dt);
    rays[k].origin = T.translation().cast<float>();
    rays[k].direction = (T.linear().cast<float>() * localDirs[k]).normalized();
    rays[k].minRange = static_cast<float>(s.minRange);
    rays[k].maxRange = static_cast<float>(s.maxRange);
    rays[k].time = out.startTime + dt;
    if (!pose) rays[k].maxRange = rays[k].minRange;  // outside the trajectory: no return
  }
  const auto hits = caster_.cast(rays);

  std::mt19937_64 rng(mixSeed(seed_, index));
  std::normal_distribution<float> noise(0.0f, static_cast<float>(s.rangeNoise));
  std::normal_distribution<float> speckle(0.0f, 1.5f);
  out.rays = n;
  out.cloud.setFields(kIntensity | kRing | kTime);
  out.cloud.reserve(n);
  std::uniform_real_distribution<double> share(0.0, 1.0);
  const double sweepEnd = out.startTime + s.sweepDuration();
  const bool anyCover = std::any_of(covered_.begin(), covered_.end(), [&](const auto& w) {
    return w.first < sweepEnd && w.second > out.startTime;
  });
  for (std::size_t k = 0; k < n; ++k) {
    if (anyCover && isCovered(out.startTime + times[k])) {
      if (share(rng) >= coverReturn_) continue;
      const float range = static_cast<float>(0.40 + 0.10 * share(rng));
      out.cloud.positions.push_back(localDirs[k] * range);
      out.cloud.intensity.push_back(std::clamp(std::round(90.0f + speckle(rng)), 0.0f, 255.0f));
      out.cloud.ring.push_back(vlp16Ring(static_cast<int>(k % 16)));
      out.cloud.time.push_back(times[k]);
      out.surfaces.push_back(SurfaceClass::Unknown);
      continue;
    }
    if (!hits[k].hit()) continue;
    auto surface = caster_.surfaceOf(hits[k]);
    Hit answer = hits[k];
    float distance = hits[k].distance;
    if (isPane(surface)) {
      distance = throughGlass(caster_, rays[k], hits[k], share(rng), s, surface, answer);
      if (distance < 0) continue;
    }
    float range = distance + noise(rng);
    if (s.rangeResolution > 0) {
      range = static_cast<float>(std::round(range / s.rangeResolution) * s.rangeResolution);
    }
    if (range < s.minRange || range > s.maxRange) continue;
    const float cosIncidence = answer.normal.dot(rays[k].direction);
    const float intensity = simulatedIntensity(surface, cosIncidence) + speckle(rng);
    out.cloud.positions.push_back(localDirs[k] * range);
    out.cloud.intensity.push_back(std::clamp(std::round(intensity), 0.0f, 255.0f));
    out.cloud.ring.push_back(vlp16Ring(static_cast<int>(k % 16)));
    out.cloud.time.push_back(times[k]);
    out.surfaces.push_back(surface);
  }
  return out;
}

}  // namespace traverse::sim
