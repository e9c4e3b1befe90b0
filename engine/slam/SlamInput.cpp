// Reading the recording: topic choice, intervals, decoding and per-sweep features.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <future>
#include <thread>

#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"
#include "io/recording/Recording.hpp"
#include "slam/PacketSweeps.hpp"
#include "slam/internal/SlamInternal.hpp"

namespace traverse::slam::internal {
namespace {

constexpr const char* kCloudType = "sensor_msgs/PointCloud2";

std::string fileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

Result<std::string> chooseTopic(const Recording& bag, const SlamConfig& c) {
  std::vector<std::string> clouds, packets;
  for (const auto& t : bag.info().topics) {
    if (t.type == kCloudType) clouds.push_back(t.topic);
    if (t.type == kVelodyneScanType) packets.push_back(t.topic);
  }
  if (clouds.empty()) clouds = packets;  // raw VLP-16 packets, decoded into sweeps
  const auto name = fileName(c.bagPath);
  if (!c.topic.empty()) {
    for (const auto& t : bag.info().topics) {
      if (t.topic != c.topic) continue;
      if (!isSweepType(t.type)) {
        return Error::unsupported(name + ": topic " + c.topic + " holds " + t.type +
                                  ", the SLAM reads " + kCloudType + " or " +
                                  kVelodyneScanType + " sweeps");
      }
      return c.topic;
    }
    return Error::invalid(name + " has no topic " + c.topic);
  }
  if (clouds.size() == 1) return clouds.front();
  if (clouds.empty()) {
    return Error::unsupported(name + " has no " + kCloudType + " or " + kVelodyneScanType +
                              " topic");
  }
  std::string list;
  for (const auto& t : clouds) list += (list.empty() ? "" : ", ") + t;
  return Error::invalid(name + " has several " + kCloudType + " topics (" + list +
                        "): choose one with --topic");
}

// The processed intervals: the configured ones (or the whole recording), split into
// fixedInterval-second parts, the first dropped when asked.
Result<std::vector<SlamInterval>> resolveIntervals(const SlamConfig& c, double duration) {
  std::vector<SlamInterval> base = c.intervals;
  if (base.empty()) base.push_back({0.0, std::max(duration, 0.0) + 1.0});
  std::vector<SlamInterval> out;
  for (const auto& i : base) {
    if (i.from > duration) {
      return Error::invalid("interval " + std::to_string(i.from) + ":" + std::to_string(i.to) +
                            " starts after the end of the recording (" +
                            std::to_string(duration) + " s)");
    }
    if (c.fixedInterval <= 0) {
      out.push_back(i);
      continue;
    }
    for (double from = i.from; from < std::min(i.to, duration + 1e-9); from += c.fixedInterval) {
      out.push_back({from, std::min(i.to, from + c.fixedInterval)});
    }
  }
  if (c.skipFirstInterval && !out.empty()) out.erase(out.begin());
  if (out.empty()) return Error::invalid("no interval is left to process after skipping the first");
  return out;
}

int intervalOf(const std::vector<SlamInterval>& intervals, double t) {
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    if (t >= intervals[i].from && t < intervals[i].to) return static_cast<int>(i);
  }
  return -1;
}

SweepPoints refinePoints(const SweepFeatures& f, const SlamConfig& c) {
  return voxelDownsample(f.dense, c.refineVoxel);  // the map's planes give the normals
}

constexpr const char* kImuType = "sensor_msgs/Imu";
constexpr std::size_t kMinSweepPoints = 200;  // fewer (after the range cut): sensor covered
constexpr std::size_t kBatch = 8;              // sweeps whose features are extracted together

// The IMU topic to use: the configured one, or the bag's only sensor_msgs/Imu topic; empty
// when the IMU is off or the bag has none (or several and none is named: a warning).
Result<std::string> chooseImuTopic(const Recording& bag, const SlamConfig& c,
                                   const Progress& progress) {
  if (!c.useImu) return std::string();
  std::vector<std::string> imus;
  for (const auto& t : bag.info().topics) {
    if (t.type == kImuType) imus.push_back(t.topic);
    if (!c.imuTopic.empty() && t.topic == c.imuTopic && t.type != kImuType) {
      return Error::unsupported(fileName(c.bagPath) + ": topic " + c.imuTopic + " holds " +
                                t.type + ", not " + kImuType);
    }
  }
  if (!c.imuTopic.empty()) {
    if (std::find(imus.begin(), imus.end(), c.imuTopic) == imus.end()) {
      return Error::invalid(fileName(c.bagPath) + " has no topic " + c.imuTopic);
    }
    return c.imuTopic;
  }
  if (imus.size() > 1) {
    progress.warn(fileName(c.bagPath) + " has several IMU topics; none is used (name one "
                  "with --imu-topic)");
    return std::string();
  }
  return imus.empty() ? std::string() : imus.front();
}

Status readImu(Input& in, const SlamConfig& c, const Progress& progress) {
  if (in.imuTopic.empty()) return {};
  std::vector<ImuSample> samples;
  std::size_t bad = 0;
  auto st = in.recording->read({in.imuTopic}, [&](const RecordingMessage& m) -> Status {
    if (progress.cancelled()) return Error::cancelled();
    auto imu = decodeImu(m);
    if (!imu) {
      ++bad;
      return {};
    }
    ImuSample s;
    s.time = imu->header.stamp.toSec();
    s.gyro = {imu->angularVelocity.x, imu->angularVelocity.y, imu->angularVelocity.z};
    s.accel = {imu->linearAcceleration.x, imu->linearAcceleration.y,
               imu->linearAcceleration.z};
    if (s.gyro.allFinite() && s.accel.allFinite()) samples.push_back(s);
    return {};
  });
  if (!st) return st;
  if (bad > 0) {
    progress.warn(fileName(c.bagPath) + ": " + std::to_string(bad) + " IMU message(s) on " +
                  in.imuTopic + " could not be decoded and were skipped");
  }
  in.imu = ImuTrack(std::move(samples));
  if (in.imu.size() < 2) in.imuTopic.clear();
  return {};
}

}  // namespace

FeatureSettings featureSettings(const SlamConfig& c) {
  FeatureSettings s;
  s.minRange = c.minRange;
  s.maxRange = c.maxRange;
  s.halfWindow = c.curvatureHalfWindow;
  s.planarCurvature = c.planarCurvature;
  s.angularCurvature = c.angularCurvature;
  s.planarNeighbours = c.planarNeighbours;
  s.perSector = c.featuresPerSector;
  s.normalRadius = c.normalRadius;
  s.denseVoxel = c.denseVoxel;
  return s;
}

Eigen::Isometry3d scaleMotion(const Eigen::Isometry3d& m, double s) {
  const Eigen::AngleAxisd aa(m.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(aa.angle() * s, aa.axis()).toRotationMatrix();
  out.translation() = m.translation() * s;
  return out;
}

Status forEachSweepCloud(const Input& input,
                         const std::function<Status(std::size_t, const PointCloud&)>& fn,
                         const Progress& progress) {
  std::size_t message = 0, next = 0;
  return input.recording->read({input.topic}, [&](const RecordingMessage& m) -> Status {
    const std::size_t index = message++;
    if (next >= input.sweeps.size()) return {};
    if (input.sweeps[next].message != index) return {};
    if (progress.cancelled()) return Error::cancelled();
    auto sweep = decodeSweepMessage(m);
    if (!sweep) return sweep.error();
    const PointCloud* cloud = &sweep->cloud;
    progress.report(static_cast<double>(next) / static_cast<double>(input.sweeps.size()));
    return fn(next++, *cloud);
  });
}

Result<Input> readInput(const SlamConfig& c, const Progress& progress) {
  auto recording = Recording::open(c.bagPath, progress.child(0, 0.02));
  if (!recording) return recording.error();
  Input in;
  in.recording = std::move(*recording);
  in.kind = in.recording->info().kind;
  auto topic = chooseTopic(*in.recording, c);
  if (!topic) return topic.error();
  in.topic = *topic;
  auto imuTopic = chooseImuTopic(*in.recording, c, progress);
  if (!imuTopic) return imuTopic.error();
  in.imuTopic = *imuTopic;
  in.recordingStart = in.recording->info().start;
  in.recordingDuration = in.recording->info().duration();
  auto intervals = resolveIntervals(c, in.recordingDuration);
  if (!intervals) return intervals.error();
  in.intervals = *intervals;

  const double total =
      static_cast<double>(std::max<std::uint64_t>(1, in.recording->count({in.topic})));
  const auto features = featureSettings(c);
  const auto name = fileName(c.bagPath);
  // Decoding follows the bag; the features of a batch of sweeps are extracted in parallel
  // and appended in order. A batch's extraction runs beside the decoding of the next one.
  struct Pending {
    std::size_t message = 0;
    double stamp = 0.0;
    int interval = 0;
    PointCloud cloud;
    Sweep sweep;
    bool covered = false;
  };
  std::vector<Pending> batch, extracting;
  std::future<void> job;
  std::size_t message = 0, covered = 0;
  double lastStamp = -1e300;
  auto extract = [&c, &features](std::vector<Pending>& pending) {
    parallelFor(pending.size(), [&](std::size_t i) {
      auto& p = pending[i];
      const auto f = extractFeatures(p.cloud, features);
      p.cloud = PointCloud();
      if (f.dense.size() < kMinSweepPoints) {  // a covered sensor: nothing to register
        p.covered = true;
        return;
      }
      p.sweep.stamp = p.stamp;
      p.sweep.message = p.message;
      p.sweep.interval = p.interval;
      p.sweep.planar = f.planar;
      p.sweep.angular = f.angular;
      p.sweep.refine = refinePoints(f, c);
      p.sweep.dense = f.dense;
    });
  };
  // Waits for the batch being extracted and appends its sweeps.
  auto collect = [&]() {
    if (!job.valid()) return;
    job.get();
    for (auto& p : extracting) {
      if (p.covered) {
        ++covered;
      } else {
        in.sweeps.push_back(std::move(p.sweep));
      }
    }
    extracting.clear();
  };
  auto flush = [&]() {
    collect();
    std::swap(batch, extracting);
    job = std::async(std::launch::async, [&extract, &extracting] { extract(extracting); });
  };
  auto st = in.recording->read({in.topic}, [&](const RecordingMessage& m) -> Status {
    const std::size_t index = message++;
    if (progress.cancelled()) return Error::cancelled();
    progress.report(0.02 + 0.98 * static_cast<double>(index) / total, "reading sweeps");
    auto sweep = decodeSweepMessage(m);  // PointCloud2 or raw VelodyneScan packets
    if (!sweep) {
      progress.warn(name + ": sweep " + std::to_string(index) + " skipped: " +
                    sweep.error().message);
      return {};
    }
    const double stamp = sweep->stamp;
    const int interval = intervalOf(in.intervals, stamp - in.recordingStart);
    if (interval < 0) return {};
    if (!sweep->cloud.has(kRing) || !sweep->cloud.has(kTime)) {
      return Error::unsupported(name + ": topic " + in.topic +
                                " has no ring and time fields (backpack-vlp16 needs the "
                                "velodyne driver's x y z intensity ring time sweeps)");
    }
    if (stamp <= lastStamp) return {};  // duplicate stamp
    lastStamp = stamp;
    batch.push_back({index, stamp, interval, std::move(sweep->cloud), {}, false});
    if (batch.size() >= kBatch) flush();
    return {};
  });
  if (st) flush();
  collect();
  if (!st) return st.error();
  if (covered > 0) {
    progress.warn(name + ": " + std::to_string(covered) + " sweep(s) with fewer than " +
                  std::to_string(kMinSweepPoints) + " points in range were skipped (sensor " +
                  "covered?); the SLAM bridges them like a gap");
  }
  if (in.sweeps.size() < 2) {
    return Error::invalid(name + ": the selected intervals hold " +
                          std::to_string(in.sweeps.size()) + " sweep(s) of " + in.topic +
                          "; the SLAM needs at least 2");
  }
  std::vector<double> dts;
  for (std::size_t i = 1; i < in.sweeps.size(); ++i) {
    dts.push_back(in.sweeps[i].stamp - in.sweeps[i - 1].stamp);
  }
  std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
  in.period = dts[dts.size() / 2];
  TRAVERSE_TRY(readImu(in, c, progress));
  return in;
}

}  // namespace traverse::slam::internal
