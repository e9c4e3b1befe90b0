#include "sim/WalkingMotion.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "sim/Random.hpp"

namespace traverse::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kMaxDuration = 4 * 3600.0;  // [s] a guard against runaway settings

// The path as straight pieces and corner arcs, evaluated by arc length.
class SmoothPath {
 public:
  SmoothPath(const std::vector<Eigen::Vector2d>& p, double radius) {
    const std::size_t n = p.size();
    std::vector<double> trim(n, 0.0);  // tangent length cut at each inner vertex
    std::vector<double> radii(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const Eigen::Vector2d a = p[i] - p[i - 1], b = p[i + 1] - p[i];
      const double turn = std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
      if (turn < 1e-6) continue;
      const double maxTrim = 0.5 * std::min(a.norm(), b.norm());
      trim[i] = std::min(radius * std::tan(turn / 2), maxTrim);
      radii[i] = trim[i] / std::tan(turn / 2);
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const Eigen::Vector2d u = (p[i + 1] - p[i]).normalized();
      const Eigen::Vector2d a = p[i] + u * trim[i], b = p[i + 1] - u * trim[i + 1];
      pieces_.push_back({false, a, u, (b - a).norm(), 0, 0});
      if (i + 2 < n && radii[i + 1] > 0) {
        const Eigen::Vector2d v = (p[i + 2] - p[i + 1]).normalized();
        const double sign = (u.x() * v.y() - u.y() * v.x()) > 0 ? 1.0 : -1.0;
        const double turn = std::acos(std::clamp(u.dot(v), -1.0, 1.0));
        pieces_.push_back({true, b, u, radii[i + 1] * turn, radii[i + 1], sign});
      }
    }
    for (const auto& piece : pieces_) length_ += piece.length;
  }

  double length() const { return length_; }

  // Position and unit tangent at arc length s (clamped to the path).
  void at(double s, Eigen::Vector2d& position, Eigen::Vector2d& tangent) const {
    s = std::clamp(s, 0.0, length_);
    for (const auto& piece : pieces_) {
      if (s <= piece.length || &piece == &pieces_.back()) {
        s = std::min(s, piece.length);
        if (!piece.arc) {
          position = piece.start + piece.direction * s;
          tangent = piece.direction;
          return;
        }
        // Arc: centre to the left (sign +1) or right (-1) of the entry direction.
        const Eigen::Vector2d left(-piece.direction.y(), piece.direction.x());
        const Eigen::Vector2d centre = piece.start + left * piece.sign * piece.radius;
        const double angle = piece.sign * s / piece.radius;
        const Eigen::Rotation2Dd rot(angle);
        position = centre + rot * (piece.start - centre);
        tangent = rot * piece.direction;
        return;
      }
      s -= piece.length;
    }
  }

 private:
  struct Piece {
    bool arc;
    Eigen::Vector2d start;
    Eigen::Vector2d direction;  // entry direction
    double length;
    double radius;
    double sign;  // arcs: +1 turns left, -1 right
  };
  std::vector<Piece> pieces_;
  double length_ = 0.0;
};

}  // namespace

Status WalkSettings::validate() const {
  if (!(minSpeed > 0) || !(maxSpeed >= minSpeed)) {
    return Error::invalid("walking speed needs 0 < min <= max");
  }
  if (!(rampTime > 0) || !(sampleRate >= 10) || !(turnRadius >= 0) || !(sensorHeight > 0)) {
    return Error::invalid("walk settings need ramp > 0, sample rate >= 10 Hz, height > 0");
  }
  if (!(stepFrequency > 0)) return Error::invalid("the step frequency must be > 0");
  return Status::success();
}

Result<Walk> walkPath(const std::vector<Eigen::Vector2d>& path, double floorZ,
                      const WalkSettings& w, std::uint64_t seed, double startTime,
                      double duration) {
  TRAVERSE_TRY(w.validate());
  if (path.size() < 2) return Error::invalid("a walk needs a path of at least two points");
  if (!(duration >= 0) || duration > kMaxDuration) {
    return Error::invalid("the walk's duration must be between 0 and 4 hours");
  }
  const SmoothPath smooth(path, w.turnRadius);
  std::mt19937_64 rng(mixSeed(seed, 0x77a1c));
  std::uniform_real_distribution<double> speedDraw(w.minSpeed, w.maxSpeed);
  std::uniform_real_distribution<double> phaseDraw(0.0, 2 * kPi);
  Walk walk;
  walk.speed = speedDraw(rng);
  const double phase0 = phaseDraw(rng);
  const double accel = walk.speed / w.rampTime;
  const double dt = 1.0 / w.sampleRate;

  double s = 0.0, v = 0.0, phase = phase0;
  bool stopped = false;
  for (std::size_t i = 0;; ++i) {
    const double t = static_cast<double>(i) * dt;
    if (duration > 0 ? t > duration + 1e-9 : (stopped || t > kMaxDuration)) break;
    Eigen::Vector2d p = Eigen::Vector2d::Zero(), u = Eigen::Vector2d::UnitX();
    smooth.at(s, p, u);
    const double gait = v / walk.speed;  // 0 at rest, 1 at cruising speed
    const Eigen::Vector2d left(-u.y(), u.x());
    const Eigen::Vector2d xy = p + left * (w.swayAmplitude * gait * std::sin(phase / 2));
    const double z = floorZ + w.sensorHeight + w.bounceAmplitude * gait * std::sin(phase);
    const double yaw = std::atan2(u.y(), u.x()) +
                       w.yawAmplitudeDeg * kDegToRad * gait * std::sin(phase / 2 + 0.7);
    const double pitch = w.pitchAmplitudeDeg * kDegToRad * gait * std::sin(phase + 0.5);
    const double roll = w.rollAmplitudeDeg * kDegToRad * gait * std::sin(phase / 2 + 0.3);
    StampedPose pose;
    pose.time = startTime + t;
    pose.translation = {xy.x(), xy.y(), z};
    pose.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    walk.trajectory.add(pose);
    if (s >= smooth.length() - 1e-6 && v <= 1e-6 && walk.pathTime == 0.0) walk.pathTime = t;
    stopped = walk.pathTime > 0.0;
    // Speed: ramp up from rest, brake to stop exactly at the path's end.
    const double braking = std::sqrt(std::max(0.0, 2 * accel * (smooth.length() - s)));
    v = std::min({v + accel * dt, walk.speed, braking});
    s = std::min(smooth.length(), s + v * dt);
    if (smooth.length() - s < 1e-4) v = std::min(v, (smooth.length() - s) / dt);
    phase += 2 * kPi * w.stepFrequency * (v / walk.speed) * dt;
  }
  if (walk.pathTime == 0.0) walk.pathTime = walk.trajectory.endTime() - startTime;
  return walk;
}

}  // namespace traverse::sim
