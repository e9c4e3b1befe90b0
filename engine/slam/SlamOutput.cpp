// The outputs of a SLAM run: trajectory.tum, cloud.ply, posetree.json, report.json.
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unordered_set>

#include "images/ImageSelection.hpp"
#include "io/cloud/CloudFile.hpp"
#include "slam/internal/SlamInternal.hpp"

namespace traverse::slam::internal {
namespace {

using nlohmann::json;

// Pose-tree nodes: a new keyframe after keyframeDistance metres or keyframeAngleDeg degrees.
std::vector<SlamKeyframe> keyframesOf(const Trajectory& trajectory, const SlamConfig& c) {
  std::vector<SlamKeyframe> out;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const auto& p = trajectory[k];
    if (!out.empty()) {
      const auto& last = out.back().pose;
      const double d = (p.translation - last.translation).norm();
      const double a = p.rotation.angularDistance(last.rotation) * 180.0 / M_PI;
      if (d < c.keyframeDistance && a < c.keyframeAngleDeg) {
        out.back().lastSweep = k;
        continue;
      }
    }
    SlamKeyframe kf;
    kf.id = static_cast<std::uint32_t>(out.size());
    kf.pose = p;
    kf.firstSweep = kf.lastSweep = k;
    out.push_back(kf);
  }
  return out;
}

// Motion over one sweep period at sweep k, from the refined neighbours.
Eigen::Isometry3d periodMotion(const Input& in, const Trajectory& tr, std::size_t k) {
  const auto n = tr.size();
  auto motion = [&](std::size_t a) -> std::optional<Eigen::Isometry3d> {
    const double dt = tr[a + 1].time - tr[a].time;
    if (dt > 1.5 * in.period) return std::nullopt;
    return scaleMotion(tr[a].transform().inverse() * tr[a + 1].transform(), in.period / dt);
  };
  if (k + 1 < n) {
    if (auto m = motion(k)) return *m;
  }
  if (k > 0) {
    if (auto m = motion(k - 1)) return *m;
  }
  return Eigen::Isometry3d::Identity();
}

Result<PointCloud> buildCloud(const Input& in, const SlamConfig& c, const Trajectory& tr,
                              std::vector<SlamKeyframe>& keyframes, const Progress& progress) {
  PointCloud cloud;
  cloud.setFields(kIntensity | kPoseId);
  std::unordered_set<std::uint64_t> occupied;
  occupied.reserve(1 << 20);
  const float min2 = static_cast<float>(c.minRange * c.minRange);
  const float max2 = static_cast<float>(c.maxRange * c.maxRange);
  const double v = c.cloudVoxel;
  std::size_t kf = 0;
  auto st = forEachSweepCloud(in, [&](std::size_t k, const PointCloud& raw) -> Status {
    while (kf + 1 < keyframes.size() && keyframes[kf + 1].firstSweep <= k) {
      keyframes[kf].pointCount = cloud.size() - keyframes[kf].firstPoint;
      keyframes[++kf].firstPoint = cloud.size();
    }
    SweepPoints s;
    std::vector<float> intensity;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const float r2 = raw.positions[i].squaredNorm();
      if (r2 < min2 || r2 > max2) continue;
      s.points.push_back(raw.positions[i]);
      s.time.push_back(raw.time.empty() ? 0.0f : raw.time[i]);
      intensity.push_back(raw.intensity.empty() ? 0.0f : raw.intensity[i]);
    }
    const auto deskewed = deskew(s, periodMotion(in, tr, k), in.period);
    const Eigen::Isometry3f T = tr[k].transform().cast<float>();
    for (std::size_t i = 0; i < deskewed.size(); ++i) {
      const Eigen::Vector3f p = T * deskewed.points[i];
      const auto key = packVoxel(static_cast<int>(std::floor(p.x() / v)),
                                 static_cast<int>(std::floor(p.y() / v)),
                                 static_cast<int>(std::floor(p.z() / v)));
      if (!occupied.insert(key).second) continue;
      cloud.positions.push_back(p);
      cloud.intensity.push_back(intensity[i]);
      cloud.poseId.push_back(keyframes[kf].id);
    }
    return {};
  }, progress.child(0.0, 0.8));
  if (!st) return st.error();
  if (!keyframes.empty()) keyframes[kf].pointCount = cloud.size() - keyframes[kf].firstPoint;
  return cloud;
}

json poseJson(const StampedPose& p) {
  return {{"time", p.time},
          {"position", {p.translation.x(), p.translation.y(), p.translation.z()}},
          {"rotation", {p.rotation.x(), p.rotation.y(), p.rotation.z(), p.rotation.w()}}};
}

// Each keyframe's least-blurred frame per camera; its span runs from its first sweep's stamp to
// the end of its last sweep, so consecutive keyframes tile the recording.
Status chooseKeyframeImages(const Input& in, const Trajectory& tr,
                            std::vector<SlamKeyframe>& keyframes, const std::string& outDir,
                            const Progress& progress) {
  std::vector<images::KeyframeSpan> spans;
  for (const auto& k : keyframes) {
    spans.push_back({k.id, tr[k.firstSweep].time, tr[k.lastSweep].time + in.period});
  }
  auto chosen = images::chooseImages(*in.reader, spans, outDir, {}, progress);
  if (!chosen) return chosen.error();
  for (std::size_t i = 0; i < keyframes.size(); ++i) keyframes[i].images = (*chosen)[i];
  return Status::success();
}

json imagesJson(const std::vector<images::ImageChoice>& choices) {
  json out = json::object();
  for (const auto& c : choices) {
    json candidates = json::array();
    for (const auto& k : c.candidates) {
      candidates.push_back({{"stamp", k.stamp}, {"score", k.score}});
    }
    out[c.camera] = {{"topic", c.topic}, {"stamp", c.stamp}, {"file", c.file},
                     {"score", c.score}, {"candidates", candidates}};
  }
  return out;
}

Status writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text << '\n';
  if (!out) return Error::io(path + ": cannot be written");
  return {};
}

Status writePoseTree(const std::string& path, const std::vector<SlamKeyframe>& keyframes,
                     const Input& in) {
  json nodes = json::array();
  for (const auto& k : keyframes) {
    json node = poseJson(k.pose);
    node["id"] = k.id;
    node["sweeps"] = {{"first", k.firstSweep}, {"last", k.lastSweep}};
    node["points"] = {{"first", k.firstPoint}, {"count", k.pointCount}};
    node["images"] = imagesJson(k.images);
    nodes.push_back(node);
  }
  json j = {{"frame", "map, levelled: z up, z = 0 on the floor under the start (report.json)"},
            {"cloud", "cloud.ply"},
            {"pose", "T_map_sensor, quaternion x y z w"},
            {"topic", in.topic},
            {"keyframes", nodes}};
  return writeText(path, j.dump(1));
}

}  // namespace

Result<std::vector<SlamKeyframe>> writeOutputs(const Input& in, const SlamConfig& c,
                                               const Trajectory& trajectory,
                                               const std::string& outDir, SlamReport& report,
                                               const Progress& progress) {
  auto keyframes = keyframesOf(trajectory, c);
  auto cloud = buildCloud(in, c, trajectory, keyframes, progress);
  if (!cloud) return cloud.error();
  if (progress.cancelled()) return Error::cancelled();
  TRAVERSE_TRY(
      chooseKeyframeImages(in, trajectory, keyframes, outDir, progress.child(0.8, 0.9)));
  const std::string tum = outDir + "/trajectory.tum", ply = outDir + "/cloud.ply",
                    tree = outDir + "/posetree.json";
  TRAVERSE_TRY(writeTum(tum, trajectory));
  TRAVERSE_TRY(writeCloudFile(ply, *cloud, {}, progress.child(0.9, 1.0)));
  TRAVERSE_TRY(writePoseTree(tree, keyframes, in));
  report.cloudPoints = cloud->size();
  report.files = {tum, ply, tree};
  return keyframes;
}

Status writeReport(const std::string& outDir, const SlamReport& report, const SlamConfig& c) {
  return writeText(outDir + "/report.json", reportJson(report, c));
}

}  // namespace traverse::slam::internal

namespace traverse::slam {

std::string reportJson(const SlamReport& r, const SlamConfig& c) {
  using nlohmann::json;
  json timings = json::object();
  for (const auto& t : r.timings) timings[t.step] = t.seconds;
  json losses = json::array();
  for (const auto& l : r.losses) {
    losses.push_back({{"time", l.time}, {"stamp", l.stamp}, {"step", l.step},
                      {"reason", l.reason}, {"recovered", l.recovered},
                      {"fitness", l.fitness}, {"duration", l.duration}});
  }
  json windows = json::array();
  for (const auto& w : r.windows) {
    windows.push_back({{"from", w.from}, {"to", w.to}, {"sweeps", w.sweeps},
                       {"meanRmse", w.meanRmse}, {"meanFitness", w.meanFitness},
                       {"minConstraint", w.minConstraint}});
  }
  json intervals = json::array();
  for (const auto& i : r.intervals) intervals.push_back({{"from", i.from}, {"to", i.to}});
  json j = {
      {"processName", c.processName},
      {"profile", c.profile},
      {"bag", c.bagPath},
      {"topic", r.topic},
      {"recording", {{"start", r.recordingStart}, {"duration", r.recordingDuration}}},
      {"intervals", intervals},
      {"sweeps", {{"processed", r.sweepsProcessed}, {"coarse", r.coarseSweeps}}},
      {"features", {{"planarPerSweep", r.planarPerSweep},
                    {"angularPerSweep", r.angularPerSweep}}},
      {"timing", {{"steps", timings}, {"totalSeconds", r.totalSeconds},
                  {"sweepsPerSecond", r.sweepsPerSecond},
                  {"processedSeconds", r.processedDuration},
                  {"realTimeFactor", r.realTimeFactor}}},
      {"losses", losses},
      {"lostTrack", r.lostTrack},
      {"residuals", {{"meanRmse", r.meanRmse}, {"maxRmse", r.maxRmse},
                     {"meanFitness", r.meanFitness}, {"minConstraint", r.minConstraint},
                     {"windows", windows}}},
      {"imu", r.imuTopic},
      {"levelling", {{"method", r.levelling}, {"tiltDeg", r.levelTiltDeg},
                     {"imuToFloorDeg", r.imuToFloorDeg}, {"sensorHeight", r.sensorHeight}}},
      {"cloudPoints", r.cloudPoints},
      {"files", r.files},
      {"parameters", json::parse(toJson(c))}};
  return j.dump(2);
}

}  // namespace traverse::slam
