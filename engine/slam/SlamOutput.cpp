// The outputs of a SLAM run: trajectory.tum, cloud.ply, posetree.json, report.json.
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>

#include "filters/Reflections.hpp"
#include "filters/SweepImages.hpp"
#include "images/ImageSelection.hpp"
#include "io/cloud/CloudFile.hpp"
#include "slam/internal/OutputFiles.hpp"
#include "slam/internal/SlamInternal.hpp"

namespace traverse::slam::internal {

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

namespace {

using nlohmann::json;

// The map cloud, one point per cloudVoxel; sweepOf[i] is the sweep point i was measured in.
Result<PointCloud> buildCloud(const Input& in, const SlamConfig& c, const Trajectory& tr,
                              std::vector<SlamKeyframe>& keyframes,
                              std::vector<std::uint32_t>& sweepOf, filters::SweepImages* images,
                              const Progress& progress) {
  PointCloud cloud;
  cloud.setFields(kIntensity | kPoseId);
  FirstPerVoxel thinning(c.cloudVoxel);
  thinning.reserve(1 << 20);
  const float min2 = static_cast<float>(c.minRange * c.minRange);
  const float max2 = static_cast<float>(c.maxRange * c.maxRange);
  // Sweeps are deskewed and moved into the map frame in parallel batches; the voxel filter
  // (first point per voxel wins) and the keyframe ranges then run in sweep order.
  struct Moved {
    std::size_t k = 0;
    PointCloud raw;
    std::vector<Eigen::Vector3f> points;
    std::vector<float> intensity;
  };
  std::vector<Moved> batch;
  std::size_t kf = 0;
  auto flush = [&]() {
    parallelFor(batch.size(), [&](std::size_t b) {
      auto& m = batch[b];
      SweepPoints s;
      std::vector<std::uint16_t> ring;
      const bool rings = images != nullptr && m.raw.ring.size() == m.raw.size();
      for (std::size_t i = 0; i < m.raw.size(); ++i) {
        const float r2 = m.raw.positions[i].squaredNorm();
        if (r2 < min2 || r2 > max2) continue;
        s.points.push_back(m.raw.positions[i]);
        s.time.push_back(m.raw.time.empty() ? 0.0f : m.raw.time[i]);
        m.intensity.push_back(m.raw.intensity.empty() ? 0.0f : m.raw.intensity[i]);
        if (rings) ring.push_back(m.raw.ring[i]);
      }
      m.raw = PointCloud();
      const auto deskewed = deskew(s, periodMotion(in, tr, m.k), in.period);
      const Eigen::Isometry3f T = tr[m.k].transform().cast<float>();
      if (rings) images->add(m.k, T, deskewed.points, ring);
      m.points.reserve(deskewed.size());
      for (const auto& p : deskewed.points) m.points.push_back(T * p);
    });
    for (const auto& m : batch) {
      while (kf + 1 < keyframes.size() && keyframes[kf + 1].firstSweep <= m.k) {
        keyframes[kf].pointCount = cloud.size() - keyframes[kf].firstPoint;
        keyframes[++kf].firstPoint = cloud.size();
      }
      for (std::size_t i = 0; i < m.points.size(); ++i) {
        const Eigen::Vector3f& p = m.points[i];
        if (!thinning.take(p)) continue;
        cloud.positions.push_back(p);
        cloud.intensity.push_back(m.intensity[i]);
        cloud.poseId.push_back(keyframes[kf].id);
        sweepOf.push_back(static_cast<std::uint32_t>(m.k));
      }
    }
    batch.clear();
  };
  auto st = forEachSweepCloud(in, [&](std::size_t k, const PointCloud& raw) -> Status {
    batch.push_back({k, raw, {}, {}});
    if (batch.size() >= 8) flush();
    return {};
  }, progress.child(0.0, 0.8));
  if (st) flush();
  if (!st) return st.error();
  if (!keyframes.empty()) keyframes[kf].pointCount = cloud.size() - keyframes[kf].firstPoint;
  return cloud;
}

// What reflections.ply and moving.ply hold.
struct Ghosts {
  PointCloud reflections, moving;
};

// Reflection ghosts and moving people (filters/Reflections.hpp) moved out of `cloud`; the
// keyframes' point ranges follow the points that stay.
Ghosts moveReflections(const SlamConfig& c, const Trajectory& tr,
                       const std::vector<std::uint32_t>& sweepOf,
                       const filters::SweepImages& images, PointCloud& cloud,
                       std::vector<SlamKeyframe>& keyframes, SlamReport& report,
                       const Progress& progress) {
  Ghosts out;
  out.reflections.setFields(kIntensity | kPoseId);
  out.moving.setFields(kIntensity | kPoseId);
  std::vector<Eigen::Vector3f> origins;
  origins.reserve(tr.size());
  for (std::size_t k = 0; k < tr.size(); ++k) origins.push_back(tr[k].translation.cast<float>());
  filters::ReflectionSettings rs;
  rs.mirrorTolerance = static_cast<float>(c.reflectionTolerance);
  auto found = filters::findReflections(cloud.positions, origins, sweepOf, rs, progress, &images);
  if (!found) {
    progress.warn("reflection filter: " + found.error().message + "; cloud.ply keeps every point");
    return out;
  }
  report.glass = found->panes;
  report.reflectionPoints = found->reflections;
  report.movingPoints = found->movingPoints;
  // The points that stay move down in place (no second cloud); keptBefore[i] counts the
  // ones before point i.
  out.reflections.reserve(found->reflections);
  out.moving.reserve(found->movingPoints);
  std::vector<std::uint32_t> keptBefore(cloud.size() + 1, 0);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    keptBefore[i] = static_cast<std::uint32_t>(kept);
    const bool stays = !found->reflection[i] && !found->moving[i];
    if (!stays) {
      PointCloud& dst = found->reflection[i] ? out.reflections : out.moving;
      dst.positions.push_back(cloud.positions[i]);
      dst.intensity.push_back(cloud.intensity[i]);
      dst.poseId.push_back(cloud.poseId[i]);
      continue;
    }
    cloud.positions[kept] = cloud.positions[i];
    cloud.intensity[kept] = cloud.intensity[i];
    cloud.poseId[kept] = cloud.poseId[i];
    ++kept;
  }
  keptBefore[cloud.size()] = static_cast<std::uint32_t>(kept);
  cloud.positions.resize(kept);
  cloud.intensity.resize(kept);
  cloud.poseId.resize(kept);
  for (auto& kf : keyframes) {
    const std::size_t first = keptBefore[kf.firstPoint];
    kf.pointCount = keptBefore[kf.firstPoint + kf.pointCount] - first;
    kf.firstPoint = first;
  }
  return out;
}

// Each keyframe's least-blurred frame per camera; its span runs from its first sweep's stamp to
// the end of its last sweep, so consecutive keyframes tile the recording.
Result<std::vector<std::vector<images::ImageChoice>>> chooseKeyframeImages(
    const BagReader& bag, double period, const Trajectory& tr,
    const std::vector<SlamKeyframe>& keyframes, const std::string& outDir,
    const Progress& progress) {
  std::vector<images::KeyframeSpan> spans;
  for (const auto& k : keyframes) {
    spans.push_back({k.id, tr[k.firstSweep].time, tr[k.lastSweep].time + period});
  }
  return images::chooseImages(bag, spans, outDir, {}, progress);
}

// The image choice on a thread of its own, with a bag reader of its own, while the cloud is
// built: both are a pass over the bag and neither needs the other (the choice reads the
// keyframes' sweep ranges, the cloud writes their point ranges). Its progress shows once the
// cloud is done (one bar, not two interleaved); the caller's cancel reaches it in finish().
class ImageJob {
 public:
  ImageJob(const SlamConfig& c, const Input& in, const Trajectory& tr,
           const std::vector<SlamKeyframe>& keyframes, const std::string& outDir,
           const Progress& progress)
      : bar_(progress.child(0.8, 0.9)),
        own_([this](double f, const std::string& stage) {
               if (cloudDone_) bar_.report(f, stage);
             },
             [progress](const std::string& w) { progress.warn(w); }) {
    job_ = std::async(std::launch::async, [this, &c, &in, &tr, &keyframes, outDir] {
      return run(c, in, tr, keyframes, outDir);
    });
  }
  ~ImageJob() {
    if (job_.valid()) {
      own_.cancel();
      job_.wait();
    }
  }

  // Waits for the choice, passing on a cancel of `progress`.
  Result<std::vector<std::vector<images::ImageChoice>>> finish(const Progress& progress) {
    cloudDone_ = true;
    while (job_.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      if (progress.cancelled()) own_.cancel();
    }
    return job_.get();
  }

 private:
  Result<std::vector<std::vector<images::ImageChoice>>> run(
      const SlamConfig& c, const Input& in, const Trajectory& tr,
      const std::vector<SlamKeyframe>& keyframes, const std::string& outDir) {
    if (!in.recording->rosBag1()) {  // images are read from ROS 1 bags only
      return std::vector<std::vector<images::ImageChoice>>(keyframes.size());
    }
    auto bag = BagReader::open(c.bagPath);
    if (!bag) return bag.error();
    return chooseKeyframeImages(*bag, in.period, tr, keyframes, outDir, own_);
  }

  Progress bar_;
  Progress own_;
  std::atomic<bool> cloudDone_{false};
  std::future<Result<std::vector<std::vector<images::ImageChoice>>>> job_;
};

}  // namespace

Result<std::vector<SlamKeyframe>> writeOutputs(const Input& in, const SlamConfig& c,
                                               const Trajectory& trajectory,
                                               const std::string& outDir, SlamReport& report,
                                               const Progress& progress) {
  // The parts' wall times go into the report beside the steps' ("outputs: ..."): the image
  // choice runs beside the cloud and the filter, so "image wait" is only the wait after them.
  auto start = std::chrono::steady_clock::now();
  auto lap = [&](const char* part) {
    const auto now = std::chrono::steady_clock::now();
    report.timings.push_back(
        {std::string("outputs: ") + part, std::chrono::duration<double>(now - start).count()});
    start = now;
  };
  auto keyframes = keyframesOf(trajectory, c);
  ImageJob images(c, in, trajectory, keyframes, outDir, progress);
  std::vector<std::uint32_t> sweepOf;
  // Every beam of every sweep, for the reflection filter's test of brief spots.
  filters::SweepImages sweepImages(c.removeReflections ? trajectory.size() : 0);
  auto cloud = buildCloud(in, c, trajectory, keyframes, sweepOf,
                          c.removeReflections ? &sweepImages : nullptr, progress);
  if (!cloud) return cloud.error();
  if (progress.cancelled()) return Error::cancelled();
  lap("cloud");
  Ghosts ghosts;
  if (c.removeReflections) {
    ghosts = moveReflections(c, trajectory, sweepOf, sweepImages, *cloud, keyframes, report,
                             progress.child(0.8, 0.85));
    if (progress.cancelled()) return Error::cancelled();
    lap("reflection filter");
  }
  auto chosen = images.finish(progress);
  if (!chosen) return chosen.error();
  lap("image wait");
  for (std::size_t i = 0; i < keyframes.size(); ++i) keyframes[i].images = (*chosen)[i];
  const std::string tum = outDir + "/trajectory.tum", ply = outDir + "/cloud.ply",
                    tree = outDir + "/posetree.json";
  TRAVERSE_TRY(writeTum(tum, trajectory));
  TRAVERSE_TRY(writeCloudFile(ply, *cloud, {}, progress.child(0.9, 1.0)));
  if (c.removeReflections) {
    TRAVERSE_TRY(writeCloudFile(outDir + "/reflections.ply", ghosts.reflections));
    TRAVERSE_TRY(writeCloudFile(outDir + "/moving.ply", ghosts.moving));
  }
  TRAVERSE_TRY(writeText(
      tree, poseTreeJson(keyframes, {"map, levelled: z up, z = 0 on the floor under the start "
                                     "(report.json)",
                                     "T_map_sensor", in.topic})));
  lap("files");
  report.cloudPoints = cloud->size();
  report.files = {tum, ply, tree};
  if (c.removeReflections) {
    report.files.push_back(outDir + "/reflections.ply");
    report.files.push_back(outDir + "/moving.ply");
  }
  return keyframes;
}

Status writeReport(const std::string& outDir, const SlamReport& report, const SlamConfig& c) {
  return writeText(outDir + "/report.json", reportJson(report, c));
}

}  // namespace traverse::slam::internal

namespace traverse::slam {
namespace {

nlohmann::json reflectionsJson(const SlamReport& r, const SlamConfig& c) {
  using nlohmann::json;
  json panes = json::array();
  for (const auto& g : r.glass) {
    panes.push_back({{"normal", {g.normal.x(), g.normal.y(), g.normal.z()}},
                     {"d", g.d},
                     {"min", {g.min.x(), g.min.y(), g.min.z()}},
                     {"max", {g.max.x(), g.max.y(), g.max.z()}},
                     {"area", g.area},
                     {"seenThrough", g.seenThrough},
                     {"reflections", g.reflections}});
  }
  return {{"removed", c.removeReflections}, {"moved", r.reflectionPoints},
          {"file", c.removeReflections ? "reflections.ply" : ""}, {"panes", panes},
          {"moving", {{"moved", r.movingPoints},
                      {"file", c.removeReflections ? "moving.ply" : ""}}}};
}

}  // namespace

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
      {"recordingKind", r.recordingKind},
      {"warnings", r.warnings},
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
      {"reflections", reflectionsJson(r, c)},
      {"files", r.files},
      {"parameters", json::parse(toJson(c))}};
  return j.dump(2);
}

}  // namespace traverse::slam
