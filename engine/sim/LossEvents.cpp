#include "sim/LossEvents.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>

#include "sim/Random.hpp"

namespace traverse::sim {
namespace {

constexpr double kTwoPi = 2 * 3.14159265358979323846;
constexpr double kRamp = 0.1;       // [s] spin ramps
constexpr double kLeadIn = 2.0;     // [s] undisturbed recording before the first event
constexpr double kLeadOut = 1.0;    // [s] after the last one

double spinRate(double duration) { return kTwoPi / (duration - kRamp); }

// Extra yaw [rad] `tau` seconds into a spin of `duration`: a trapezoidal rate profile.
double spinYaw(double tau, double duration) {
  const double w = spinRate(duration);
  if (tau <= 0) return 0.0;
  if (tau >= duration) return kTwoPi;
  if (tau < kRamp) return w * tau * tau / (2 * kRamp);
  if (tau < duration - kRamp) return w * kRamp / 2 + w * (tau - kRamp);
  const double left = duration - tau;
  return kTwoPi - w * left * left / (2 * kRamp);
}

// Seconds from t0 until the platform is `distance` (horizontally) from its position at t0;
// < 0 when it never gets there.
double timeToTravel(const Trajectory& traj, double t0, double distance) {
  const auto start = traj.at(t0);
  if (!start) return -1.0;
  for (const auto& p : traj.poses()) {
    if (p.time <= t0) continue;
    if ((p.translation - start->translation).head<2>().norm() >= distance) return p.time - t0;
  }
  return -1.0;
}

const char* unitOf(LossKind kind) {
  switch (kind) {
    case LossKind::Occlusion: return "m";
    case LossKind::Spin: return "rad/s";
    case LossKind::Jump: return "m";
  }
  return "";
}

std::string describe(const LossEvent& e) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  switch (e.kind) {
    case LossKind::Occlusion:
      out << "lidar covered for " << e.duration << " s; returns only from the cover within "
          << e.magnitude << " m";
      break;
    case LossKind::Spin:
      out << "one full extra turn at " << e.magnitude << " rad/s plateau yaw rate over "
          << e.duration << " s";
      break;
    case LossKind::Jump:
      out << "recording skips " << e.duration << " s; the platform moves " << e.magnitude
          << " m between the sweeps around the gap";
      break;
  }
  return out.str();
}

}  // namespace

const char* lossKindName(LossKind kind) {
  switch (kind) {
    case LossKind::Occlusion: return "occlusion";
    case LossKind::Spin: return "spin";
    case LossKind::Jump: return "jump";
  }
  return "unknown";
}

Result<std::vector<LossKind>> parseLossKinds(const std::string& text) {
  std::vector<LossKind> kinds;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item == "occlusion") kinds.push_back(LossKind::Occlusion);
    else if (item == "spin") kinds.push_back(LossKind::Spin);
    else if (item == "jump") kinds.push_back(LossKind::Jump);
    else return Error::invalid("unknown loss '" + item + "' (use occlusion, spin or jump)");
  }
  if (kinds.empty()) return Error::invalid("give a loss: occlusion, spin or jump");
  return kinds;
}

Status LossSettings::validate() const {
  if (!(occlusionDuration > 0) || !(occlusionReturn >= 0 && occlusionReturn <= 1)) {
    return Error::invalid("an occlusion needs a duration > 0 and a return share in [0, 1]");
  }
  if (!(spinDuration > 3 * kRamp)) return Error::invalid("a spin must last more than 0.3 s");
  if (!(jumpDistance > 0)) return Error::invalid("a jump needs a distance > 0 m");
  return Status::success();
}

Result<std::vector<LossEvent>> placeLosses(const LossSettings& s, const Trajectory& traj,
                                           std::uint64_t seed) {
  TRAVERSE_TRY(s.validate());
  std::vector<LossEvent> events;
  if (s.kinds.empty() || traj.empty()) return events;
  const double start = traj.startTime() + kLeadIn, end = traj.endTime() - kLeadOut;
  auto durationAt = [&](LossKind kind, double t) {
    switch (kind) {
      case LossKind::Occlusion: return s.occlusionDuration;
      case LossKind::Spin: return s.spinDuration;
      case LossKind::Jump: return timeToTravel(traj, t, s.jumpDistance);
    }
    return -1.0;
  };
  // Free time left around the events, shared evenly (with a seeded jitter) between them.
  double busy = 0.0;
  const double middle = 0.5 * (start + end);
  for (auto kind : s.kinds) busy += std::max(0.0, durationAt(kind, middle));
  const double n = static_cast<double>(s.kinds.size());
  const double free = end - start - busy;
  std::mt19937_64 rng(mixSeed(seed, 0x1055));
  std::uniform_real_distribution<double> jitter(0.8, 1.2);
  const double gap = free / (n + 1) * jitter(rng);
  auto tooShort = [&](LossKind kind) {
    std::ostringstream msg;
    msg << "the loss '" << lossKindName(kind) << "' does not fit in the " << std::fixed
        << std::setprecision(1) << traj.endTime() - traj.startTime() << " s recording with "
        << s.kinds.size() << " event(s) (record longer with --duration)";
    return Error::invalid(msg.str());
  };
  double cursor = start + std::max(0.0, gap);
  for (auto kind : s.kinds) {
    LossEvent e;
    e.kind = kind;
    e.time = cursor;
    e.duration = durationAt(kind, cursor);
    e.magnitude = kind == LossKind::Occlusion ? 0.5
                  : kind == LossKind::Spin    ? spinRate(s.spinDuration)
                                              : s.jumpDistance;
    if (gap < 0.5 || e.duration <= 0 || e.time + e.duration > end) return tooShort(kind);
    cursor = e.time + e.duration + gap;
    events.push_back(e);
  }
  return events;
}

Trajectory applySpins(const Trajectory& traj, const std::vector<LossEvent>& events) {
  Trajectory out;
  for (auto pose : traj.poses()) {
    double yaw = 0.0;
    for (const auto& e : events) {
      if (e.kind == LossKind::Spin) yaw += spinYaw(pose.time - e.time, e.duration);
    }
    if (yaw != 0.0) {
      pose.rotation = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * pose.rotation)
                          .normalized();
    }
    out.add(pose);
  }
  return out;
}

bool skipped(const std::vector<LossEvent>& events, double t) {
  for (const auto& e : events) {
    if (e.kind == LossKind::Jump && e.covers(t)) return true;
  }
  return false;
}

bool occludedAt(const std::vector<LossEvent>& events, double t) {
  for (const auto& e : events) {
    if (e.kind == LossKind::Occlusion && e.covers(t)) return true;
  }
  return false;
}

std::string lossesJson(const std::string& scene, const std::string& rig, double startTime,
                       const std::vector<LossEvent>& events) {
  std::ostringstream out;
  out << std::setprecision(15);
  out << "{\n  \"scene\": \"" << scene << "\",\n  \"rig\": \"" << rig
      << "\",\n  \"startTime\": " << startTime << ",\n  \"events\": [";
  for (std::size_t i = 0; i < events.size(); ++i) {
    const auto& e = events[i];
    out << (i ? ",\n" : "\n") << "    {\"kind\": \"" << lossKindName(e.kind)
        << "\", \"time\": " << e.time << ", \"duration\": " << e.duration
        << ", \"offset\": " << e.time - startTime << ", \"magnitude\": " << e.magnitude
        << ", \"unit\": \"" << unitOf(e.kind) << "\", \"description\": \"" << describe(e)
        << "\"}";
  }
  out << (events.empty() ? "]\n}\n" : "\n  ]\n}\n");
  return out.str();
}

}  // namespace traverse::sim
