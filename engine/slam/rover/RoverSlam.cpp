#include "slam/rover/RoverSlam.hpp"

#include <chrono>
#include <cmath>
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

}  // namespace

Result<SlamResult> run(const SlamConfig& config, const std::string& outDir,
                       const Progress& progress, const RoverSettings& s) {
  TRAVERSE_TRY(config.validate());
  if (config.bagPath.empty()) return Error::invalid("no recording given to the SLAM");
  if (outDir.empty()) return Error::invalid("no output folder given to the SLAM");
  if (config.lossDetection) {
    progress.warn("loss detection is not implemented for the rover-2d profile; the run goes on "
                  "without it");
  }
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
  Pose2 odomFrame = previousOdom.inverse();  // map_from_odom of dead reckoning alone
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
    if (!poses.empty()) {
      const Pose2 step = previousOdom.inverse().compose(odom);
      const Pose2 predicted = poses.back().compose(step);
      if (!map.empty() && pts.size() >= 20) {
        const auto m = map.match(pts, ranges, predicted, predicted, std::hypot(step.x, step.y));
        pose = m.pose;
        sumRmse += m.rmse;
        sumFit += m.fitness;
        report.maxRmse = std::max(report.maxRmse, m.rmse);
        report.minConstraint = std::min(report.minConstraint, m.constraint);
        if (m.fitness < 0.3) {
          progress.warn("horizontal scan at " + std::to_string(scan.stamp - in.recordingStart) +
                        " s matched poorly (" + std::to_string(m.fitness) + " of its beams)");
        }
      } else {
        pose = predicted;
      }
    }
    pose.yaw = wrap(pose.yaw);
    poses.push_back(pose);
    previousOdom = odom;
    map.insert(pts, ranges, pose);
  }
  report.timings.push_back({"track", since(t)});
  const std::size_t matched = poses.size() > 1 ? poses.size() - 1 : 1;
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
  AssemblyStats stats;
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
