#include "slam/rover/RoverSlam.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "slam/rover/RoverInternal.hpp"

namespace traverse::slam::rover {
namespace internal {
// RoverOutput.cpp
Status writeRoverOutputs(const RoverInput& in, const SlamConfig& c, const RoverSettings& s,
                         const std::vector<Pose2>& poses, const std::string& outDir,
                         SlamResult& result, AssemblyStats& stats, const Progress& progress);
Status writeRoverReport(const RoverInput& in, const SlamConfig& c, const RoverSettings& s,
                        const std::string& outDir, const SlamReport& report,
                        const AssemblyStats& stats);
}  // namespace internal

namespace {

using namespace internal;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The horizontal scan's valid beams de-skewed into the scanner frame at its stamp.
void deskewed(const Scan& scan, const std::vector<OdomSample>& odom, const RoverSettings& s,
              std::vector<Eigen::Vector2d>& points, std::vector<double>& ranges) {
  points.clear();
  ranges.clear();
  const double lo = std::max(s.minRange, scan.rangeMin), hi = std::min(s.maxRange, scan.rangeMax);
  const Pose2 inv = odometryAt(odom, scan.stamp).inverse();
  for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
    const double r = scan.ranges[b];
    if (!std::isfinite(r) || r < lo || r > hi) continue;
    const double a = scan.angleMin + static_cast<double>(b) * scan.angleIncrement;
    const Pose2 rel = inv.compose(odometryAt(odom, scan.stamp + b * scan.timeIncrement));
    points.push_back(rel.apply({r * std::cos(a), r * std::sin(a)}));
    ranges.push_back(r);
  }
}

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// What a rover cannot do (seed 003's rover drives at 0.2-0.4 m/s and turns on a ~0.3 m
// radius) and what says the scan match went wrong.
constexpr double kRoverMaxSpeed = 1.0;     // [m/s]
constexpr double kRoverMaxYawRate = 2.0;   // [rad/s]
constexpr double kOdometryTolerance = 0.15;   // [m] match vs odometry, + 5 % of the motion
constexpr double kOdometryYawTolerance = 0.17;  // [rad] (~10 deg)
constexpr std::size_t kMinBeams = 20;

// One scan's verdict: empty when plausible. `from`/`dt`: the last trusted pose and the time
// since it; `odom`: that pose propagated by the odometry to this scan.
std::string implausible(const Pose2& pose, const Pose2& from, const Pose2& odom, double dt,
                        const MatchResult& m, bool matched, std::size_t beams,
                        const SlamConfig& c, bool checkYawRate) {
  if (!matched) return "only " + std::to_string(beams) + " beams returned";
  const double moved = std::hypot(pose.x - from.x, pose.y - from.y);
  if (moved / dt > kRoverMaxSpeed) return "speed of " + fixed(moved / dt, 2) + " m/s";
  const double yawRate = std::abs(wrap(pose.yaw - from.yaw)) / dt;
  if (checkYawRate && yawRate > std::min(kRoverMaxYawRate, c.maxAngularSpeed)) {
    return "yaw rate of " + fixed(yawRate, 1) + " rad/s";
  }
  if (m.fitness < c.minFitness) {
    return "only " + fixed(100 * m.fitness, 0) + " % of the beams matched the map";
  }
  const double off = std::hypot(pose.x - odom.x, pose.y - odom.y);
  const double offYaw = std::abs(wrap(pose.yaw - odom.yaw));
  const double odomMoved = std::hypot(odom.x - from.x, odom.y - from.y);
  if (off > kOdometryTolerance + 0.05 * odomMoved || offYaw > kOdometryYawTolerance) {
    return "odometry disagrees with the scan match by " + fixed(off, 2) + " m and " +
           fixed(offYaw * 180 / M_PI, 1) + " deg";
  }
  return {};
}

// Re-registers a lost scan against the trusted map: the odometry-propagated pose first, then
// turns of it and positions within reach of the last trusted pose, ranked by how many beams
// land on the map; the best of the three best-ranked matches (by fitness) is returned.
MatchResult reRegister(const LineMap2d& map, const std::vector<Eigen::Vector2d>& pts,
                       const std::vector<double>& ranges, const Pose2& odom, double dt) {
  std::vector<std::pair<double, Pose2>> ranked;
  auto consider = [&](const Pose2& g) { ranked.push_back({map.overlap(pts, g, 0.1), g}); };
  consider(odom);
  const double reach = std::min(kRoverMaxSpeed * dt + 0.3, 3.0);
  for (double yawDeg : {0.0, 5.0, -5.0, 15.0, -15.0, 30.0, -30.0}) {
    for (double dx = -reach; dx <= reach + 1e-9; dx += 0.25) {
      for (double dy = -reach; dy <= reach + 1e-9; dy += 0.25) {
        if (dx * dx + dy * dy > reach * reach) continue;
        consider({odom.x + dx, odom.y + dy, wrap(odom.yaw + yawDeg * M_PI / 180)});
      }
    }
  }
  std::stable_sort(ranked.begin() + 1, ranked.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  MatchResult best;
  best.fitness = -1;
  for (std::size_t i = 0; i < std::min<std::size_t>(4, ranked.size()); ++i) {
    // A weak prior: the guess is a search start, not a measurement.
    const auto m = map.match(pts, ranges, ranked[i].second, ranked[i].second, 100.0);
    if (m.fitness - m.rmse > best.fitness - best.rmse) best = m;
  }
  return best;
}

}  // namespace

Result<SlamResult> run(const SlamConfig& config, const std::string& outDir,
                       const Progress& progress, const RoverSettings& s) {
  // runSlam validated the configuration and checked the recording and output folder.
  const auto start = Clock::now();
  SlamResult result;
  SlamReport& report = result.report;
  auto t = Clock::now();
  auto input = readRoverInput(config, progress.child(0.0, 0.2));
  if (!input) return input.error();
  const RoverInput& in = *input;
  report.timings.push_back({"read", since(t)});

  t = Clock::now();
  LineMap2d map(s.match);
  std::vector<Pose2> poses;
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> ranges;
  double sumRmse = 0, sumFit = 0;
  report.minConstraint = 1e9;
  Pose2 previousOdom = odometryAt(in.odometry, in.horizontal.front().stamp);
  Pose2 trustedPose, trustedOdom = previousOdom;
  double trustedStamp = in.horizontal.front().stamp;
  bool lossOpen = false;  // report.losses.back() is a stretch still going on
  std::size_t matchedScans = 0;
  Pose2 odomFrame = previousOdom.inverse();  // map_from_odom of dead reckoning alone
  std::vector<TrackedScan> tracked(in.horizontal.size());
  for (std::size_t k = 0; k < in.horizontal.size(); ++k) {
    if (k % 16 == 0) {
      if (progress.cancelled()) return Error::cancelled();
      progress.child(0.2, 0.6).report(static_cast<double>(k) / in.horizontal.size(),
                                      "matching horizontal scans");
    }
    const Scan& scan = in.horizontal[k];
    deskewed(scan, in.odometry, s, pts, ranges);
    const Pose2 odom = odometryAt(in.odometry, scan.stamp);
    result.coarse.add(StampedPose::fromTransform(
        scan.stamp, [&] {
          const Pose2 p = odomFrame.compose(odom);
          Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
          T.translate(Eigen::Vector3d(p.x, p.y, 0));
          T.rotate(Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()));
          return T;
        }()));
    Pose2 pose;
    bool trusted = true;
    if (!poses.empty()) {
      // The odometry-propagated pose from the last trusted scan (the last scan unless lost).
      const Pose2 predicted = trustedPose.compose(trustedOdom.inverse().compose(odom));
      const Pose2 step = previousOdom.inverse().compose(odom);
      const double dt = scan.stamp - trustedStamp;
      const bool matched = !map.empty() && pts.size() >= kMinBeams;
      MatchResult m;
      pose = predicted;
      if (matched) {
        m = map.match(pts, ranges, predicted, predicted, std::hypot(step.x, step.y));
        pose = m.pose;
      }
      std::string reason = scan.stamp - in.horizontal[k - 1].stamp > config.maxGap
                               ? "gap of " + fixed(scan.stamp - in.horizontal[k - 1].stamp, 2) +
                                     " s between consecutive scans"
                               : implausible(pose, trustedPose, predicted, dt, m, matched,
                                             pts.size(), config, true);
      if (!reason.empty()) {
        bool recovered = false;
        if (config.lossDetection) {
          if (matched) {
            m = reRegister(map, pts, ranges, predicted, dt);
            const std::string left = implausible(m.pose, trustedPose, predicted, dt, m, true,
                                                 pts.size(), config, false);
            recovered = left.empty();
            if (recovered && reason.rfind("yaw rate", 0) == 0) {
              reason += " (the odometry measured the same turn)";
            }
          }
          // A lost scan keeps the odometry's pose and stays out of the trusted map.
          pose = recovered ? m.pose : predicted;
          trusted = recovered;
        }
        if (lossOpen) {
          auto& l = report.losses.back();
          l.duration = scan.stamp - l.stamp;
          l.recovered = recovered;
          l.fitness = std::min(l.fitness, matched ? m.fitness : 0.0);
        } else {
          SlamLoss l;
          l.stamp = scan.stamp;
          l.time = scan.stamp - in.recordingStart;
          l.step = "track";
          l.reason = reason;
          l.recovered = recovered;
          l.fitness = matched ? m.fitness : 0.0;
          report.losses.push_back(l);
        }
        lossOpen = true;  // consecutive flagged scans are one stretch (a spin, a cover)
      } else if (lossOpen) {
        // The first plausible scan after a stretch closes it.
        auto& l = report.losses.back();
        l.duration = scan.stamp - l.stamp;
        l.recovered = config.lossDetection;
        lossOpen = false;
      }
      if (matched && trusted) {
        sumRmse += m.rmse;
        sumFit += m.fitness;
        ++matchedScans;
        report.maxRmse = std::max(report.maxRmse, m.rmse);
        report.minConstraint = std::min(report.minConstraint, m.constraint);
      }
    }
    pose.yaw = wrap(pose.yaw);
    poses.push_back(pose);
    tracked[k] = {scan.stamp, trusted, pts, ranges};
    previousOdom = odom;
    if (trusted) {
      trustedPose = pose;
      trustedOdom = odom;
      trustedStamp = scan.stamp;
      map.insert(pts, ranges, pose);
    }
  }
  report.timings.push_back({"track", since(t)});
  AssemblyStats stats;
  if (s.closeLoops) {
    t = Clock::now();
    poses = closeLoops(tracked, poses, s.match, s.loop, stats.loop);
    report.timings.push_back({"close loops", since(t)});
  }
  tracked = {};
  for (const auto& l : report.losses) report.lostTrack |= !l.recovered;
  const std::size_t matched = std::max<std::size_t>(1, matchedScans);
  report.meanRmse = sumRmse / static_cast<double>(matched);
  report.meanFitness = sumFit / static_cast<double>(matched);
  if (report.minConstraint > 1e8) report.minConstraint = 0;

  report.topic = in.horizontalTopic;
  report.recordingStart = in.recordingStart;
  report.recordingDuration = in.recordingDuration;
  report.intervals = in.intervals;
  report.sweepsProcessed = in.horizontal.size();
  report.coarseSweeps = in.horizontal.size();
  report.processedDuration = in.horizontal.back().stamp - in.horizontal.front().stamp;

  t = Clock::now();
  std::error_code ec;
  std::filesystem::create_directories(outDir, ec);
  if (ec) return Error::io(outDir + ": cannot create the output folder (" + ec.message() + ")");
  TRAVERSE_TRY(writeRoverOutputs(in, config, s, poses, outDir, result, stats,
                                 progress.child(0.6, 1.0)));
  report.timings.push_back({"assemble+outputs", since(t)});
  report.totalSeconds = since(start);
  report.sweepsPerSecond = static_cast<double>(report.sweepsProcessed) / report.totalSeconds;
  report.realTimeFactor = report.processedDuration / report.totalSeconds;
  report.files.push_back(outDir + "/report.json");
  TRAVERSE_TRY(writeRoverReport(in, config, s, outDir, report, stats));
  progress.report(1.0, "done");
  return result;
}

}  // namespace traverse::slam::rover
