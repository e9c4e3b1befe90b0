#include "slam/pantilt/PanTilt.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/cloud/CloudFile.hpp"
#include "slam/VoxelMap.hpp"
#include "slam/internal/OutputFiles.hpp"
#include "slam/pantilt/PlanarIcp.hpp"

namespace traverse::slam::pantilt {
namespace {

using internal::poseTreeJson;
using internal::writeText;

using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr double kRegistrationVoxel = 0.05;  // [m] station clouds registered at this spacing
constexpr double kNormalRadius = 0.25;       // [m]
constexpr double kGridCell = 0.1;            // [m] target look-up grid
constexpr std::size_t kMinPairs = 200;
constexpr double kMinConstraint = 0.02;      // see PlanarIcpResult::constraint
constexpr double kMaxCorrection = 1.0;       // [m] beyond: the match is not trusted
constexpr double kMaxCorrectionDeg = 15.0;
constexpr int kJointPasses = 2;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::vector<Eigen::Vector3f> downsample(const std::vector<Eigen::Vector3f>& points) {
  SweepPoints s;
  s.points = points;
  return voxelDownsample(s, kRegistrationVoxel).points;
}

void append(OrientedPoints& map, const OrientedPoints& station, const Eigen::Isometry3d& T) {
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (std::size_t i = 0; i < station.size(); ++i) {
    map.points.push_back(Tf * station.points[i]);
    map.normals.push_back(Tf.linear() * station.normals[i]);
  }
}

struct Placement {
  std::vector<Eigen::Isometry3d> poses;     // T_map_pantilt per station
  std::vector<Eigen::Isometry3d> reckoned;  // the dead-reckoned prior of each
  std::vector<SlamWindow> rows;             // per station: its registration
};

struct Fit {
  Eigen::Isometry3d pose;
  bool trusted = false;
  std::string why;  // when not trusted
};

// One station against `map` from `initial`; trusted when the match is well paired and
// constrained and moves the station less than the bounds from `prior`.
Fit registerStation(const OrientedPoints& station, const OrientedPoints& map,
                    const Eigen::Isometry3d& initial, const Eigen::Isometry3d& prior,
                    SlamWindow& row) {
  const PointGrid grid(map.points, kGridCell);
  const auto fit = registerPlanar(station, map, grid, initial);
  const Eigen::Isometry3d correction = prior.inverse() * fit.pose;
  const double moveDeg = Eigen::AngleAxisd(correction.linear()).angle() * 180.0 / M_PI;
  row.meanRmse = fit.rmse;
  row.meanFitness = fit.fitness;
  row.minConstraint = fit.constraint;
  Fit out{fit.pose, fit.correspondences >= kMinPairs && fit.constraint >= kMinConstraint &&
                        correction.translation().norm() <= kMaxCorrection &&
                        moveDeg <= kMaxCorrectionDeg, ""};
  if (!out.trusted) {
    out.why = std::to_string(fit.correspondences) + " ICP pairs, constraint " +
              std::to_string(fit.constraint) + ", correction " +
              std::to_string(correction.translation().norm()) + " m";
  }
  return out;
}

// Dead reckoning from the previous refined pose, then ICP against all stations placed.
Status placeInOrder(const StationInput& in, const std::vector<OrientedPoints>& oriented,
                    Placement& out, const Progress& progress) {
  OrientedPoints map;
  for (std::size_t k = 0; k < in.stations.size(); ++k) {
    if (progress.cancelled()) return Error::cancelled();
    progress.report(static_cast<double>(k) / static_cast<double>(in.stations.size()),
                    "registering station " + std::to_string(k + 1));
    const auto& s = in.stations[k];
    SlamWindow row;
    row.from = s.start - in.recordingStart;
    row.to = s.end - in.recordingStart;
    row.sweeps = s.messages;
    if (k == 0) {
      out.poses.push_back(Eigen::Isometry3d::Identity());
      out.reckoned.push_back(Eigen::Isometry3d::Identity());
    } else {
      const auto& prev = in.stations[k - 1];
      const Eigen::Isometry3d prior = out.poses.back() * prev.odomPose.inverse() * s.odomPose;
      out.reckoned.push_back(prior);
      const Fit fit = registerStation(oriented[k], map, prior, prior, row);
      if (!fit.trusted) {
        progress.warn("station " + std::to_string(k + 1) +
                      " keeps its dead-reckoned pose: " + fit.why);
      }
      out.poses.push_back(fit.trusted ? fit.pose : prior);
    }
    append(map, oriented[k], out.poses.back());
    out.rows.push_back(row);
  }
  return Status::success();
}

// Joint passes: every station but the first (the map frame) again, against all the others
// at their current poses, so an early station also sees the stations placed after it.
Status placeJointly(const std::vector<OrientedPoints>& oriented, Placement& out,
                    const Progress& progress) {
  for (int pass = 0; pass < kJointPasses; ++pass) {
    for (std::size_t k = 1; k < oriented.size(); ++k) {
      if (progress.cancelled()) return Error::cancelled();
      progress.report((pass * oriented.size() + k) /
                          static_cast<double>(kJointPasses * oriented.size()),
                      "joint pass " + std::to_string(pass + 1) + ", station " +
                          std::to_string(k + 1));
      OrientedPoints map;
      for (std::size_t j = 0; j < oriented.size(); ++j) {
        if (j != k) append(map, oriented[j], out.poses[j]);
      }
      SlamWindow row = out.rows[k];
      const Fit fit = registerStation(oriented[k], map, out.poses[k], out.reckoned[k], row);
      if (!fit.trusted) continue;  // keeps its pose (warned in order when never placed)
      out.poses[k] = fit.pose;
      out.rows[k] = row;
    }
  }
  return Status::success();
}

Result<Placement> place(const StationInput& in, const Progress& progress) {
  std::vector<OrientedPoints> oriented;
  for (const auto& s : in.stations) {
    oriented.push_back(estimateNormals(downsample(s.points), kNormalRadius,
                                       Eigen::Vector3f::Zero()));
  }
  Placement out;
  TRAVERSE_TRY(placeInOrder(in, oriented, out, progress.child(0.0, 0.5)));
  TRAVERSE_TRY(placeJointly(oriented, out, progress.child(0.5, 1.0)));
  return out;
}

PointCloud buildCloud(const StationInput& in, const std::vector<Eigen::Isometry3d>& poses,
                      double voxel, std::vector<SlamKeyframe>& keyframes) {
  PointCloud cloud;
  cloud.setFields(kIntensity | kPoseId);
  FirstPerVoxel thinning(voxel);
  for (std::size_t k = 0; k < in.stations.size(); ++k) {
    const auto& s = in.stations[k];
    keyframes[k].firstPoint = cloud.size();
    const Eigen::Isometry3f T = poses[k].cast<float>();
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const Eigen::Vector3f p = T * s.points[i];
      if (!thinning.take(p)) continue;
      cloud.positions.push_back(p);
      cloud.intensity.push_back(s.intensity[i]);
      cloud.poseId.push_back(static_cast<std::uint32_t>(k));
    }
    keyframes[k].pointCount = cloud.size() - keyframes[k].firstPoint;
  }
  return cloud;
}

}  // namespace

Result<SlamResult> run(const SlamConfig& config, const std::string& outDir,
                       const Progress& progress) {
  // runSlam validated the configuration and checked the recording and output folder.
  const auto start = Clock::now();
  SlamResult result;
  SlamReport& report = result.report;

  auto t = Clock::now();
  auto in = readStations(config, progress.child(0.0, 0.3));
  if (!in) return in.error();
  report.timings.push_back({"read", since(t)});
  if (in->odometryTopic.empty()) {
    progress.warn(config.bagPath + " has no odometry: every station starts at the last pose");
  }
  report.topic = in->topic;
  report.recordingStart = in->recordingStart;
  report.recordingDuration = in->recordingDuration;
  report.sweepsProcessed = in->stations.size();

  t = Clock::now();
  auto placed = place(*in, progress.child(0.3, 0.8));
  if (!placed) return placed.error();
  report.timings.push_back({"dead reckoning + ICP", since(t)});
  report.windows = placed->rows;

  t = Clock::now();
  std::error_code ec;
  std::filesystem::create_directories(outDir, ec);
  if (ec) return Error::io(outDir + ": cannot create the output folder (" + ec.message() + ")");
  for (std::size_t k = 0; k < in->stations.size(); ++k) {
    const double stamp = in->stations[k].start;
    result.trajectory.add(StampedPose::fromTransform(stamp, placed->poses[k]));
    result.coarse.add(StampedPose::fromTransform(stamp, placed->reckoned[k]));
    SlamKeyframe kf;
    kf.id = static_cast<std::uint32_t>(k);
    kf.pose = result.trajectory[k];
    kf.firstSweep = kf.lastSweep = k;
    result.keyframes.push_back(kf);
    report.processedDuration += in->stations[k].end - in->stations[k].start;
  }
  report.coarseSweeps = in->stations.size();
  const auto cloud = buildCloud(*in, placed->poses, config.cloudVoxel, result.keyframes);
  const std::string tum = outDir + "/trajectory.tum", ply = outDir + "/cloud.ply",
                    tree = outDir + "/posetree.json";
  TRAVERSE_TRY(writeTum(tum, result.trajectory));
  TRAVERSE_TRY(writeCloudFile(ply, cloud, {}, progress.child(0.8, 1.0)));
  TRAVERSE_TRY(writeText(tree, poseTreeJson(result.keyframes,
                                             {"map (pantilt frame of the first station)",
                                              "T_map_pantilt", in->topic})));
  report.timings.push_back({"outputs", since(t)});

  double rmse = 0, fitness = 0;
  report.minConstraint = report.windows.size() > 1 ? 1e9 : 0.0;
  for (std::size_t k = 1; k < report.windows.size(); ++k) {
    const auto& w = report.windows[k];
    rmse += w.meanRmse;
    fitness += w.meanFitness;
    report.maxRmse = std::max(report.maxRmse, w.meanRmse);
    report.minConstraint = std::min(report.minConstraint, w.minConstraint);
  }
  if (report.windows.size() > 1) {
    report.meanRmse = rmse / static_cast<double>(report.windows.size() - 1);
    report.meanFitness = fitness / static_cast<double>(report.windows.size() - 1);
  }
  report.cloudPoints = cloud.size();
  report.totalSeconds = since(start);
  report.sweepsPerSecond = static_cast<double>(report.sweepsProcessed) / report.totalSeconds;
  report.realTimeFactor = report.processedDuration / report.totalSeconds;
  report.files = {tum, ply, tree, outDir + "/report.json"};
  TRAVERSE_TRY(writeText(outDir + "/report.json", reportJson(report, config)));
  progress.report(1.0, "done");
  return result;
}

}  // namespace traverse::slam::pantilt
