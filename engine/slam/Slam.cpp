#include "slam/Slam.hpp"

#include <chrono>
#include <filesystem>

#include "slam/Levelling.hpp"
#include "slam/internal/SlamInternal.hpp"
#include "slam/pantilt/PanTilt.hpp"
#include "slam/rover/RoverSlam.hpp"

namespace traverse::slam {
namespace internal {
// SlamOutput.cpp
Result<std::vector<SlamKeyframe>> writeOutputs(const Input& in, const SlamConfig& c,
                                               const Trajectory& trajectory,
                                               const std::string& outDir, SlamReport& report,
                                               const Progress& progress);
Status writeReport(const std::string& outDir, const SlamReport& report, const SlamConfig& c);
}  // namespace internal

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

Trajectory toTrajectory(const internal::Input& in, const internal::TrackOutput& t,
                        const Eigen::Isometry3d& T = Eigen::Isometry3d::Identity()) {
  Trajectory out;
  for (std::size_t k = 0; k < in.sweeps.size(); ++k) {
    if (t.tracked[k]) out.add(StampedPose::fromTransform(in.sweeps[k].stamp, T * t.poses[k]));
  }
  return out;
}

// The levelled frame of the outputs (slam/Levelling.hpp), identity when levelling is off.
internal::Levelling level(const internal::Input& in, const internal::TrackOutput& refine,
                          const SlamConfig& config) {
  if (!config.levelMap) return {};
  std::vector<const SweepPoints*> sweeps;
  std::vector<double> stamps;
  std::vector<Eigen::Isometry3d> motions;
  const Trajectory tr = toTrajectory(in, refine);
  for (std::size_t k = 0; k < in.sweeps.size(); ++k) {
    sweeps.push_back(&in.sweeps[k].dense);
    stamps.push_back(in.sweeps[k].stamp);
    motions.push_back(internal::periodMotion(in, tr, k));
  }
  return internal::levelMap(sweeps, refine.poses, motions, stamps, in.period,
                            in.imuTopic.empty() ? nullptr : &in.imu);
}

void summarise(const internal::Input& in, const internal::TrackOutput& refine,
               SlamReport& r) {
  double sum = 0, fit = 0;
  r.minConstraint = 1e9;
  std::size_t n = 0;
  for (std::size_t k = 1; k < refine.icp.size(); ++k, ++n) {
    sum += refine.icp[k].rmse;
    fit += refine.icp[k].fitness;
    r.maxRmse = std::max(r.maxRmse, refine.icp[k].rmse);
    r.minConstraint = std::min(r.minConstraint, refine.icp[k].constraint);
  }
  if (n > 0) {
    r.meanRmse = sum / static_cast<double>(n);
    r.meanFitness = fit / static_cast<double>(n);
  }
  double planar = 0, angular = 0, covered = 0;
  for (std::size_t k = 0; k < in.sweeps.size(); ++k) {
    planar += static_cast<double>(in.sweeps[k].planar.size());
    angular += static_cast<double>(in.sweeps[k].angular.size());
    const double dt = k + 1 < in.sweeps.size() ? in.sweeps[k + 1].stamp - in.sweeps[k].stamp
                                               : in.period;
    covered += std::min(dt, 2 * in.period);  // gaps are not processed recording
  }
  r.planarPerSweep = planar / static_cast<double>(in.sweeps.size());
  r.angularPerSweep = angular / static_cast<double>(in.sweeps.size());
  r.processedDuration = covered;
  for (const auto& l : r.losses) r.lostTrack |= !l.recovered;
}

}  // namespace

Result<SlamResult> runSlam(const SlamConfig& config, const std::string& outDir,
                           const Progress& progress) {
  TRAVERSE_TRY(config.validate());  // also rejects an unknown profile
  if (config.bagPath.empty()) return Error::invalid("no recording given to the SLAM");
  if (outDir.empty()) return Error::invalid("no output folder given to the SLAM");
  if (!config.rigPath.empty() && config.profile != "rover-2d") {
    progress.warn("the rig file " + config.rigPath + " is only read by the rover-2d profile");
  }
  if (config.profile == "rover-2d") return rover::run(config, outDir, progress);
  if (config.profile == "static-pantilt") return pantilt::run(config, outDir, progress);
  const auto start = Clock::now();
  SlamResult result;
  SlamReport& report = result.report;

  auto t = Clock::now();
  auto input = internal::readInput(config, progress.child(0.0, 0.35));
  if (!input) return input.error();
  report.timings.push_back({"read+features", since(t)});
  report.topic = input->topic;
  report.recordingKind = recordingKindName(input->kind);
  report.warnings = input->recording->info().warnings;
  if (input->imuTopic.empty() && config.useImu) {
    const std::string w =
        input->kind == RecordingKind::Pcap
            ? "a pcap capture holds no IMU: the SLAM tracks on the LiDAR alone (no gyro "
              "prediction, de-skew from the LiDAR motion)"
            : "the recording has no IMU topic used: the SLAM tracks on the LiDAR alone";
    report.warnings.push_back(w);
    progress.warn(w);
  }
  bool cameras = false;
  for (const auto& topic : input->recording->info().topics) {
    cameras |= topic.type == "sensor_msgs/Image" || topic.type == "sensor_msgs/CompressedImage";
  }
  if (cameras && input->kind != RecordingKind::RosBag1) {
    report.warnings.push_back(std::string("images are read from ROS 1 bags only: the ") +
                              recordingKindName(input->kind) + "'s keyframes have no image pair");
  }
  report.recordingStart = input->recordingStart;
  report.recordingDuration = input->recordingDuration;
  report.intervals = input->intervals;
  report.sweepsProcessed = input->sweeps.size();

  t = Clock::now();
  auto coarse = internal::trackCoarse(*input, config, report.losses, progress.child(0.35, 0.5));
  if (!coarse) return coarse.error();
  result.coarse = toTrajectory(*input, *coarse);
  report.coarseSweeps = result.coarse.size();
  report.timings.push_back({"step 1 coarse", since(t)});

  t = Clock::now();
  auto refine = internal::trackRefine(*input, config, result.coarse, report.losses,
                                      progress.child(0.5, 0.75));
  if (!refine) return refine.error();
  const auto levelling = level(*input, *refine, config);
  result.trajectory = toTrajectory(*input, *refine, levelling.T_level_map);
  result.coarse = toTrajectory(*input, *coarse, levelling.T_level_map);
  report.levelling = levelling.method;
  report.levelTiltDeg = levelling.tiltDeg;
  report.imuToFloorDeg = levelling.imuToFloorDeg;
  report.sensorHeight = levelling.sensorHeight;
  report.imuTopic = input->imuTopic;
  report.windows = refine->windows;
  report.timings.push_back({"step 2 refine", since(t)});
  summarise(*input, *refine, report);

  t = Clock::now();
  std::error_code ec;
  std::filesystem::create_directories(outDir, ec);
  if (ec) return Error::io(outDir + ": cannot create the output folder (" + ec.message() + ")");
  auto keyframes = internal::writeOutputs(*input, config, result.trajectory, outDir, report,
                                          progress.child(0.75, 1.0));
  if (!keyframes) return keyframes.error();
  result.keyframes = std::move(*keyframes);
  const std::string coarseTum = outDir + "/trajectory_coarse.tum";
  TRAVERSE_TRY(writeTum(coarseTum, result.coarse));
  report.files.push_back(coarseTum);
  report.timings.push_back({"outputs", since(t)});

  report.totalSeconds = since(start);
  report.sweepsPerSecond = static_cast<double>(report.sweepsProcessed) / report.totalSeconds;
  report.realTimeFactor = report.processedDuration / report.totalSeconds;
  report.files.push_back(outDir + "/report.json");
  TRAVERSE_TRY(internal::writeReport(outDir, report, config));
  progress.report(1.0, "done");
  return result;
}

}  // namespace traverse::slam
