#include "sim/PanTiltRig.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "sim/Panes.hpp"
#include "sim/Random.hpp"

namespace traverse::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kSampleStep = 0.1;  // [s] between trajectory samples

double wrap(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

// Appends poses of the platform at `height` over the floor, sampled every kSampleStep.
class PoseWriter {
 public:
  PoseWriter(Trajectory& out, double z) : out_(out), z_(z) {}
  // From the last pose to (xy, yaw) over `seconds`, linearly (yaw along the short way).
  void moveTo(double& t, const Eigen::Vector2d& xy, double yaw, double seconds) {
    const Eigen::Vector2d xy0 = xy_;
    const double yaw0 = yaw_, turn = wrap(yaw - yaw_);
    const int n = std::max(1, static_cast<int>(std::ceil(seconds / kSampleStep)));
    for (int k = 1; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      xy_ = xy0 + (xy - xy0) * f;
      yaw_ = yaw0 + turn * f;
      add(t + seconds * f);
    }
    t += seconds;
    yaw_ = yaw;
  }
  void start(double t, const Eigen::Vector2d& xy, double yaw) {
    xy_ = xy;
    yaw_ = yaw;
    add(t);
  }
  Eigen::Isometry3d pose() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(Eigen::Vector3d(xy_.x(), xy_.y(), z_));
    T.rotate(Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()));
    return T;
  }
  double yaw() const { return yaw_; }

 private:
  void add(double t) { out_.add(StampedPose::fromTransform(t, pose())); }
  Trajectory& out_;
  double z_;
  Eigen::Vector2d xy_ = Eigen::Vector2d::Zero();
  double yaw_ = 0.0;
};

}  // namespace

Status PanTiltSettings::validate() const {
  if (!(stepDeg >= 0.1 && stepDeg <= 45))
    return Error::invalid("the pan-tilt step must be 0.1-45 deg");
  if (!(panDeg > 0 && panDeg <= 360) || !(tiltMinDeg >= -90 && tiltMaxDeg <= 90) ||
      !(tiltMaxDeg >= tiltMinDeg)) {
    return Error::invalid(
        "the pan-tilt span needs 0 < pan <= 360 and -90 <= tilt min <= max <= 90");
  }
  if (!(pointRate > 0 && pointRate <= 100000)) return Error::invalid("the point rate must be > 0");
  if (!(minRange >= 0) || !(maxRange > minRange)) {
    return Error::invalid("pan-tilt range limits need 0 <= min < max");
  }
  if (!(rangeNoise >= 0) || !(resolution >= 0) || !(jitterDeg >= 0) || !(height > 0) ||
      !(speed > 0) || !(turnRate > 0) || !(settle >= 0) || !(odometryScaleError >= 0) ||
      !(odometryNoise >= 0) || !(headingNoiseDeg >= 0) || !(glassReturn >= 0 && glassReturn <= 1)) {
    return Error::invalid("pan-tilt noise and motion settings must be >= 0 (height, speeds > 0)");
  }
  return Status::success();
}

int PanTiltSettings::panSteps() const {
  return static_cast<int>(std::floor(panDeg / stepDeg + 1e-9)) + 1;
}

int PanTiltSettings::tiltSteps() const {
  return static_cast<int>(std::floor((tiltMaxDeg - tiltMinDeg) / stepDeg + 1e-9)) + 1;
}

std::string OdometryPacket::line() const {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "O,%.1f,%.1f", distance * 100.0, angle);
  return buffer;
}

Result<StopAndGo> planStopAndGo(const std::vector<Eigen::Vector2d>& path,
                                const std::vector<std::size_t>& stations, double floorZ,
                                const PanTiltSettings& s, std::uint64_t seed, double startTime,
                                double duration) {
  TRAVERSE_TRY(s.validate());
  if (path.size() < 2) return Error::invalid("a stop-and-go survey needs a path of two points");
  std::vector<bool> stop(path.size(), stations.empty());
  for (const auto v : stations) {
    if (v >= path.size()) return Error::invalid("a station is not a vertex of the path");
    stop[v] = true;
  }
  std::mt19937_64 rng(mixSeed(seed, 0x5107));
  std::normal_distribution<double> n01(0.0, 1.0);
  const double scale = 1.0 + s.odometryScaleError * n01(rng);
  const double end = duration > 0 ? startTime + duration : std::numeric_limits<double>::infinity();
  StopAndGo plan;
  PoseWriter writer(plan.trajectory, floorZ + s.height);
  auto heading = [&](std::size_t leg) {
    const Eigen::Vector2d d = path[leg + 1] - path[leg];
    return std::atan2(d.y(), d.x());
  };
  const double heading0 = heading(0);
  double t = startTime;
  writer.start(t, path[0], heading0);
  for (std::size_t v = 0; v < path.size(); ++v) {
    if (stop[v]) {
      if (t + 2 * s.settle + s.scanTime() > end + 1e-9) break;
      writer.moveTo(t, path[v], writer.yaw(), s.settle);
      plan.stations.push_back({plan.stations.size(), t, t + s.scanTime(), writer.pose()});
      writer.moveTo(t, path[v], writer.yaw(), s.scanTime() + s.settle);
    }
    if (v + 1 == path.size() || t > end) break;
    const double yaw = heading(v);
    writer.moveTo(t, path[v], yaw, std::abs(wrap(yaw - writer.yaw())) / s.turnRate);
    const double length = (path[v + 1] - path[v]).norm();
    writer.moveTo(t, path[v + 1], yaw, length / s.speed);
    OdometryPacket p;
    p.time = t;
    p.trueDistance = length;
    p.trueAngle = wrap(yaw - heading0) / kDeg;
    p.distance = std::round(length * scale * (1 + s.odometryNoise * n01(rng)) * 1000) / 1000;
    p.angle = std::round((p.trueAngle + s.headingNoiseDeg * n01(rng)) * 10) / 10;
    if (t <= end) plan.packets.push_back(p);
  }
  if (plan.stations.empty()) {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.1f", s.scanTime() + 2 * s.settle);
    return Error::invalid("one pan-tilt station takes " + std::string(seconds) +
                          " s; give a longer --duration or a coarser --pantilt-step");
  }
  if (duration > 0) {  // cut the trajectory at the end of the recording
    std::vector<StampedPose> kept;
    for (const auto& p : plan.trajectory.poses()) {
      if (p.time <= end + 1e-9) kept.push_back(p);
    }
    plan.trajectory = Trajectory(std::move(kept));
  }
  return plan;
}

void PanTiltModel::raster(std::size_t i, double& pan, double& tilt, double& offset) const {
  const auto& s = settings_;
  const auto perRow = static_cast<std::size_t>(s.panSteps());
  const std::size_t row = i / perRow, col = i % perRow;
  tilt = std::min(s.tiltMinDeg + static_cast<double>(row) * s.stepDeg, s.tiltMaxDeg) * kDeg;
  const double fromLeft = static_cast<double>(row % 2 == 0 ? col : perRow - 1 - col) * s.stepDeg;
  pan = std::max(s.panDeg / 2 - fromLeft, -s.panDeg / 2) * kDeg;
  offset = static_cast<double>(i) / s.pointRate;
}

float PanTiltModel::trueRange(const Station& station, std::size_t i) const {
  double pan = 0, tilt = 0, offset = 0;
  raster(i, pan, tilt, offset);
  const Eigen::Vector3d d(std::cos(tilt) * std::cos(pan), std::cos(tilt) * std::sin(pan),
                          std::sin(tilt));
  Ray r{station.worldFromScanner.translation().cast<float>(),
        (station.worldFromScanner.linear() * d).cast<float>(),
        static_cast<float>(settings_.maxRange), static_cast<float>(settings_.minRange)};
  r.time = station.start + offset;
  const Hit h = caster_.cast(r);
  return h.hit() ? h.distance : std::numeric_limits<float>::infinity();
}

bool PanTiltModel::isCovered(double t) const {
  for (const auto& w : covered_) {
    if (t >= w.first && t < w.second) return true;
  }
  return false;
}

StationScan PanTiltModel::scan(const Station& station) const {
  const auto& s = settings_;
  const std::size_t n = s.pointsPerStation();
  std::mt19937_64 rng(mixSeed(seed_ ^ 0x9a7000ull, station.index));
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Ray> rays(n);
  std::vector<Eigen::Vector3d> commanded(n);
  std::vector<double> times(n);
  const Eigen::Matrix3d R = station.worldFromScanner.linear();
  for (std::size_t i = 0; i < n; ++i) {
    double pan = 0, tilt = 0, offset = 0;
    raster(i, pan, tilt, offset);
    times[i] = station.start + offset;
    commanded[i] = {std::cos(tilt) * std::cos(pan), std::cos(tilt) * std::sin(pan), std::sin(tilt)};
    const double p = pan + s.jitterDeg * kDeg * n01(rng), q = tilt + s.jitterDeg * kDeg * n01(rng);
    const Eigen::Vector3d d(std::cos(q) * std::cos(p), std::cos(q) * std::sin(p), std::sin(q));
    rays[i] = {station.worldFromScanner.translation().cast<float>(), (R * d).cast<float>(),
               static_cast<float>(s.maxRange), static_cast<float>(s.minRange)};
    rays[i].time = station.start + offset;
  }
  const auto hits = caster_.cast(rays);
  StationScan out;
  out.rays = n;
  out.cloud.positions.reserve(n);
  out.cloud.intensity.reserve(n);
  std::mt19937_64 coverRng(mixSeed(seed_ ^ 0xc07e5ull, station.index));
  for (std::size_t i = 0; i < n; ++i) {
    if (!covered_.empty() && isCovered(times[i])) {  // a hand over the lens: 0.4-0.5 m
      if (u01(coverRng) >= coverReturn_) continue;
      const double range = 0.40 + 0.10 * u01(coverRng);
      out.cloud.positions.push_back((commanded[i] * range).cast<float>());
      out.cloud.intensity.push_back(240.0f);
      continue;
    }
    Hit h = hits[i];
    float distance = h.distance;
    if (h.hit() && isPaneSurface(caster_.surfaceOf(h)) &&
        u01(rng) >= s.glassReturn) {
      h = castPastPanes(caster_, rays[i], h.distance);
      distance = h.distance;
    }
    if (!h.hit() || distance < 0) continue;
    double range = distance + s.rangeNoise * n01(rng);
    if (s.resolution > 0) range = std::round(range / s.resolution) * s.resolution;
    if (range < s.minRange || range > s.maxRange) continue;  // seed 001's thresholding
    out.cloud.positions.push_back((commanded[i] * range).cast<float>());
    const double cosine = std::abs(h.normal.dot(rays[i].direction));
    out.cloud.intensity.push_back(static_cast<float>(std::round(40.0 + 200.0 * cosine)));
  }
  return out;
}

std::vector<msg::Odometry> packetOdometry(const std::vector<OdometryPacket>& packets,
                                          double startTime) {
  std::vector<msg::Odometry> out;
  double x = 0, y = 0, yaw = 0, t = startTime;
  for (std::size_t k = 0; k <= packets.size(); ++k) {
    if (k > 0) {
      const auto& p = packets[k - 1];
      yaw = p.angle * kDeg;
      x += p.distance * std::cos(yaw);
      y += p.distance * std::sin(yaw);
      t = p.time;
    }
    msg::Odometry o;
    o.header.seq = static_cast<std::uint32_t>(k);
    o.header.stamp = msg::Time::fromSec(t);
    o.header.frameId = "odom";
    o.childFrameId = "pantilt";
    o.position = {x, y, 0.0};
    o.orientation = {0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)};
    for (int i = 0; i < 6; ++i) {
      o.poseCovariance[i * 7] = i < 2 ? 2.5e-3 : (i == 5 ? 3e-4 : 1e6);
      o.twistCovariance[i * 7] = 1e6;  // the packets carry no velocities
    }
    out.push_back(o);
  }
  return out;
}

}  // namespace traverse::sim
