#include "sim/Simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <thread>

#include "io/bag/BagWriter.hpp"
#include "io/cloud/CloudFile.hpp"
#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"
#include "sim/SceneMesh.hpp"
#include "sim/VelodynePackets.hpp"

namespace traverse::sim {
namespace {

constexpr const char* kLidarFrame = "velodyne";
constexpr std::size_t kMaxThreads = 64;

Result<std::string> chooseRig(const Scene& scene, const std::string& wanted) {
  const auto& known = simulatedRigs();
  auto simulated = [&](const std::string& r) {
    return std::find(known.begin(), known.end(), r) != known.end();
  };
  if (!wanted.empty()) {
    if (simulated(wanted)) return wanted;
    std::string list;
    for (const auto& r : known) list += (list.empty() ? "" : ", ") + r;
    return Error::unsupported("rig '" + wanted + "' is not simulated yet (this build simulates " +
                              list + ")");
  }
  for (const auto& r : scene.rigs) {
    if (simulated(r)) return r;
  }
  return known.front();
}

template <class M>
std::uint32_t connect(BagWriter& bag, const std::string& topic, bool latching = false) {
  const auto& info = ros::typeInfo<M>();
  return bag.addConnection(topic, info.type, info.md5sum, info.definition, "/traverse_sim",
                           latching);
}

// rover-2d's /tf_static: latched, one message at the recording start (as a
// static_transform_publisher recorded by rosbag).
Status writeTfStatic(const Session& session, BagWriter& bag) {
  const double start = session.groundTruth().startTime();
  const auto tf = roverTfStatic(session.settings().roverMount, start);
  return bag.write(connect<msg::TFMessage>(bag, "/tf_static", true), msg::Time::fromSec(start),
                   ros::encode(tf));
}

// Simulates sweeps [first, first + count) on `threads` workers, in index order.
std::vector<Sweep> sweepBatch(const Vlp16Model& lidar, std::size_t first, std::size_t count,
                              int threads) {
  std::vector<Sweep> out(count);
  std::vector<std::thread> pool;
  const auto workers = static_cast<std::size_t>(std::max(1, threads));
  for (std::size_t w = 1; w < workers && w < count; ++w) {
    pool.emplace_back([&, w] {
      for (std::size_t i = w; i < count; i += workers) out[i] = lidar.sweep(first + i);
    });
  }
  for (std::size_t i = 0; i < count; i += workers) out[i] = lidar.sweep(first + i);
  for (auto& t : pool) t.join();
  return out;
}

struct BagOutput {
  std::size_t sweeps = 0, points = 0, rays = 0, imu = 0, images = 0, scans = 0, odometry = 0;
  std::size_t skipped = 0, stations = 0, packets = 0;
  double sweepSeconds = 0.0;
  std::vector<CameraFrame> frames;
};

// A message waiting for its turn in the bag (every stream but the VLP-16's).
struct Pending {
  double time;  // [s] record time
  std::uint32_t connection;
  std::vector<std::uint8_t> bytes;
};

// Renders every camera frame on `threads` workers (index order: camera-major).
std::vector<CameraFrame> renderFrames(const Session& session, int threads) {
  const auto& mounts = session.cameraMounts();
  const std::size_t perCamera = session.cameras().frameCount();
  std::vector<CameraFrame> frames(mounts.size() * perCamera);
  std::vector<std::thread> pool;
  const auto workers = static_cast<std::size_t>(std::max(1, threads));
  auto work = [&](std::size_t w) {
    for (std::size_t i = w; i < frames.size(); i += workers) {
      frames[i] = session.cameras().render(mounts[i / perCamera], i / perCamera, i % perCamera);
    }
  };
  for (std::size_t w = 1; w < workers && w < frames.size(); ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  return frames;
}

// hokuyo-3's three LaserScan streams and its wheel odometry.
void lrfStreams(const Session& session, BagWriter& bag, BagOutput& out,
                std::vector<Pending>& pending) {
  const auto& s = session.settings();
  for (const auto& lrf : session.lrfs()) {
    const auto conn = connect<msg::LaserScan>(bag, lrf->mount().topic);
    for (std::size_t k = 0; k < lrf->scanCount(); ++k) {
      const auto scan = lrf->scan(k);
      const double published = scan.header.stamp.toSec() + s.hokuyo.scanTime();
      pending.push_back({published, conn, ros::encode(scan)});
    }
    out.scans += lrf->scanCount();
  }
  const auto o = connect<msg::Odometry>(bag, "/odom");
  const auto odom = simulateOdometry(session.groundTruth(), s.odometry, s.seed);
  for (const auto& m : odom) pending.push_back({m.header.stamp.toSec(), o, ros::encode(m)});
  out.odometry = odom.size();
}

// static-pantilt: a PointCloud2 per station, the odometry packets as Odometry and as lines.
void panTiltStreams(const Session& session, BagWriter& bag, BagOutput& out,
                    std::vector<Pending>& pending) {
  const auto cloudConn = connect<msg::PointCloud2>(bag, "/pantilt/points");
  for (const auto& station : session.stopAndGo().stations) {
    const auto scan = session.panTilt()->scan(station);
    msg::Header header;
    header.seq = static_cast<std::uint32_t>(station.index);
    header.stamp = msg::Time::fromSec(station.start);
    header.frameId = "pantilt";
    const auto message = ros::toPointCloud2(scan.cloud, header);
    pending.push_back({station.end, cloudConn, ros::encode(message)});
    out.points += scan.cloud.size();
    out.rays += scan.rays;
    ++out.stations;
  }
  const auto& packets = session.stopAndGo().packets;
  const auto odomConn = connect<msg::Odometry>(bag, "/odom");
  for (const auto& m : packetOdometry(packets, session.groundTruth().startTime())) {
    pending.push_back({m.header.stamp.toSec(), odomConn, ros::encode(m)});
    ++out.odometry;
  }
  // std_msgs/String: seed 001's raw packet lines.
  const auto& line = ros::stringTypeInfo();
  const auto lineConn =
      bag.addConnection("/odometry_packets", line.type, line.md5sum, line.definition, "/traverse_sim");
  for (const auto& p : packets) pending.push_back({p.time, lineConn, ros::encodeString(p.line())});
}

// IMU, cameras, scans and odometry as time-ordered pending messages.
std::vector<Pending> sideStreams(const Session& session, BagWriter& bag, BagOutput& out) {
  const auto& s = session.settings();
  std::vector<Pending> pending;
  if (!session.isPanTilt()) {  // seed 001's 3-DOF IMU only feeds the packets' heading
    const auto imuConn = connect<msg::Imu>(bag, "/imu");
    const auto imu =
        simulateImu(session.groundTruth(), s.imu, s.seed, session.trajectoryFrame());
    for (const auto& m : imu) {
      pending.push_back({m.header.stamp.toSec(), imuConn, ros::encode(m)});
    }
    out.imu = imu.size();
  }
  if (!session.lrfs().empty()) lrfStreams(session, bag, out, pending);
  if (session.isPanTilt()) panTiltStreams(session, bag, out, pending);
  if (!session.cameraMounts().empty()) {
    out.frames = renderFrames(session, s.threads);
    std::vector<std::uint32_t> conns;
    for (const auto& m : session.cameraMounts()) {
      conns.push_back(connect<msg::CompressedImage>(bag, m.topic));
    }
    const std::size_t perCamera = session.cameras().frameCount();
    for (std::size_t i = 0; i < out.frames.size(); ++i) {
      msg::CompressedImage image;
      image.header.seq = static_cast<std::uint32_t>(out.frames[i].index);
      image.header.stamp = msg::Time::fromSec(out.frames[i].stamp);
      image.header.frameId = out.frames[i].frameId;
      image.format = "jpeg";
      image.data = out.frames[i].jpeg;
      pending.push_back({out.frames[i].stamp, conns[i / perCamera], ros::encode(image)});
    }
  }
  if (session.isRover()) {
    const auto h = connect<msg::LaserScan>(bag, "/scan_horizontal");
    const auto v = connect<msg::LaserScan>(bag, "/scan_vertical");
    const auto o = connect<msg::Odometry>(bag, "/odom");
    const double scanTime = s.rplidar.scanTime();
    for (std::size_t k = 0; k < session.horizontalScanner()->scanCount(); ++k) {
      const auto scan = session.horizontalScanner()->scan(k, "laser_horizontal");
      pending.push_back({scan.header.stamp.toSec() + scanTime, h, ros::encode(scan)});
    }
    for (std::size_t k = 0; k < session.verticalScanner()->scanCount(); ++k) {
      const auto scan = session.verticalScanner()->scan(k, "laser_vertical");
      pending.push_back({scan.header.stamp.toSec() + scanTime, v, ros::encode(scan)});
    }
    out.scans = session.horizontalScanner()->scanCount() + session.verticalScanner()->scanCount();
    const auto odom = simulateOdometry(session.groundTruth(), s.odometry, s.seed);
    for (const auto& m : odom) pending.push_back({m.header.stamp.toSec(), o, ros::encode(m)});
    out.odometry = odom.size();
  }
  std::stable_sort(pending.begin(), pending.end(),
                   [](const Pending& a, const Pending& b) { return a.time < b.time; });
  return pending;
}

Result<BagOutput> writeBag(const Session& session, const std::string& path,
                           const Progress& progress) {
  auto opened = BagWriter::open(path);
  if (!opened) return opened.error();
  BagWriter bag = std::move(opened.value());
  const auto& s = session.settings();
  const auto& losses = session.losses();
  BagOutput out;
  const bool points = session.hasVlp16() && s.velodynePoints;
  const bool packets = session.hasVlp16() && s.velodynePackets;
  const auto cloudConn = points ? connect<msg::PointCloud2>(bag, "/velodyne_points") : 0u;
  const auto packetConn = packets ? connect<msg::VelodyneScan>(bag, "/velodyne_packets") : 0u;
  if (session.isRover()) TRAVERSE_TRY(writeTfStatic(session, bag));
  auto pending = sideStreams(session, bag, out);
  std::size_t next = 0;
  auto flushUntil = [&](double t) -> Status {
    for (; next < pending.size() && pending[next].time <= t; ++next) {
      if (skipped(losses, pending[next].time)) {
        ++out.skipped;
        continue;
      }
      TRAVERSE_TRY(bag.write(pending[next].connection, msg::Time::fromSec(pending[next].time),
                             pending[next].bytes));
    }
    return Status::success();
  };
  const std::size_t total = session.hasVlp16() ? session.sweepCount() : 0;
  const std::size_t batch = static_cast<std::size_t>(std::max(1, s.threads)) * 2;
  for (std::size_t first = 0; first < total; first += batch) {
    if (progress.cancelled()) return Error::cancelled();
    const auto t0 = std::chrono::steady_clock::now();
    auto sweeps = sweepBatch(session.lidar(), first, std::min(batch, total - first), s.threads);
    out.sweepSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& sweep : sweeps) {
      const double published = sweep.startTime + s.lidar.sweepDuration();
      TRAVERSE_TRY(flushUntil(published));
      if (skipped(losses, sweep.startTime) || skipped(losses, published)) {
        ++out.skipped;
        continue;
      }
      msg::Header header;
      header.seq = static_cast<std::uint32_t>(sweep.index);
      header.stamp = msg::Time::fromSec(sweep.startTime);
      header.frameId = kLidarFrame;
      if (points) {
        const auto message = ros::toPointCloud2(sweep.cloud, header);
        TRAVERSE_TRY(bag.write(cloudConn, msg::Time::fromSec(published), ros::encode(message)));
      }
      if (packets) {
        auto scan = sweepPackets(sweep, s.lidar, kLidarFrame);
        if (!scan) return scan.error();
        TRAVERSE_TRY(bag.write(packetConn, msg::Time::fromSec(published), ros::encode(*scan)));
        out.packets += scan->packets.size();
      }
      out.points += sweep.cloud.size();
      out.rays += sweep.rays;
      ++out.sweeps;
    }
    progress.report(static_cast<double>(first + sweeps.size()) / total, "simulating sweeps");
  }
  TRAVERSE_TRY(flushUntil(std::numeric_limits<double>::infinity()));
  TRAVERSE_TRY(bag.close());
  return out;
}

std::string isometryJson(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  std::ostringstream out;
  out << std::setprecision(12) << "{\"translation\": [" << T.translation().x() << ", "
      << T.translation().y() << ", " << T.translation().z() << "], \"quaternion\": [" << q.x()
      << ", " << q.y() << ", " << q.z() << ", " << q.w() << "]}";
  return out.str();
}

// rig.json: the rig's frames, each with its parent and T_parent_frame (docs/rig.md).
std::string rigJson(const Session& session) {
  std::ostringstream out;
  out << "{\n  \"rig\": \"" << session.rig() << "\",\n  \"trajectoryFrame\": \""
      << session.trajectoryFrame() << "\",\n  \"frames\": [";
  std::vector<std::pair<std::string, Eigen::Isometry3d>> frames;
  const std::string parent = session.trajectoryFrame();
  for (const auto& lrf : session.lrfs()) {
    frames.emplace_back(lrf->mount().frameId, lrf->mount().baseFromScanner);
  }
  if (session.isRover()) frames = roverFrames(session.settings().roverMount);
  for (const auto& m : session.cameraMounts()) frames.emplace_back(m.frameId, m.sensorFromCamera);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    out << (i ? ",\n" : "\n") << "    {\"frame\": \"" << frames[i].first << "\", \"parent\": \""
        << parent << "\", \"parentFromFrame\": " << isometryJson(frames[i].second) << "}";
  }
  out << (frames.empty() ? "]\n}\n" : "\n  ]\n}\n");
  return out.str();
}

Status writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return Error::io("cannot create '" + path + "'");
  f << text;
  f.close();
  if (!f) return Error::io("could not write '" + path + "' (disk full?)");
  return Status::success();
}

// stations.json: each station's scan window and true pose, and the odometry packets.
std::string stationsJson(const Session& session) {
  std::ostringstream out;
  out << std::setprecision(15)
      << "{\n  \"rig\": \"static-pantilt\",\n  \"pointsPerStation\": "
      << session.settings().pantilt.pointsPerStation() << ",\n  \"stations\": [";
  const auto& plan = session.stopAndGo();
  for (std::size_t i = 0; i < plan.stations.size(); ++i) {
    const auto& st = plan.stations[i];
    out << (i ? ",\n" : "\n") << "    {\"index\": " << st.index << ", \"start\": " << st.start
        << ", \"end\": " << st.end << ", \"worldFromScanner\": "
        << isometryJson(st.worldFromScanner) << "}";
  }
  out << "\n  ],\n  \"packets\": [";
  for (std::size_t i = 0; i < plan.packets.size(); ++i) {
    const auto& p = plan.packets[i];
    out << (i ? ",\n" : "\n") << "    {\"time\": " << p.time << ", \"line\": \""
        << p.line() << "\", \"trueDistance\": " << p.trueDistance
        << ", \"trueAngle\": " << p.trueAngle << "}";
  }
  out << "\n  ]\n}\n";
  return out.str();
}

}  // namespace

const std::vector<std::string>& simulatedRigs() {
  static const std::vector<std::string> rigs = {"backpack-vlp16", "rover-2d", "hokuyo-3",
                                                "static-pantilt"};
  return rigs;
}

std::string Session::trajectoryFrame() const {
  if (isPanTilt()) return "pantilt";
  return hasVlp16() ? kLidarFrame : "base_link";
}

Status SimulationSettings::validate() const {
  if (!(duration >= 0)) return Error::invalid("the duration must be >= 0 seconds");
  if (threads < 1 || threads > static_cast<int>(kMaxThreads)) {
    return Error::invalid("threads must be between 1 and 64");
  }
  TRAVERSE_TRY(lidar.validate());
  TRAVERSE_TRY(walk.validate());
  TRAVERSE_TRY(imu.validate());
  TRAVERSE_TRY(loss.validate());
  TRAVERSE_TRY(cameras.validate());
  TRAVERSE_TRY(rplidar.validate());
  TRAVERSE_TRY(roverMount.validate());
  TRAVERSE_TRY(odometry.validate());
  TRAVERSE_TRY(hokuyo.validate());
  TRAVERSE_TRY(pantilt.validate());
  if (epoch < 1) return Error::invalid("the epoch must be 1 or more");
  if (!velodynePoints && !velodynePackets) {
    return Error::invalid("the VLP-16 needs points, packets or both written");
  }
  return reference.validate();
}

namespace {

// The platform's motion for `rig`: walk, rover, Pioneer or stop-and-go (fills `plan`).
Result<Walk> platformMotion(const Scene& scene, const std::string& rig,
                            const SimulationSettings& s, StopAndGo& plan) {
  if (rig == "static-pantilt") {
    for (auto kind : s.loss.kinds) {
      if (kind != LossKind::Occlusion) {
        return Error::invalid(std::string("--loss ") + lossKindName(kind) +
                              " is not simulated for static-pantilt (it scans standing still; "
                              "occlusion is)");
      }
    }
    auto planned = planStopAndGo(scene.path, scene.stations, scene.floorZ, s.pantilt, s.seed,
                                 s.startTime, s.duration);
    if (!planned) return planned.error();
    plan = std::move(planned.value());
    Walk walk;
    walk.trajectory = plan.trajectory;
    walk.speed = s.pantilt.speed;
    walk.pathTime = walk.trajectory.endTime() - walk.trajectory.startTime();
    return walk;
  }
  const WalkSettings motion = rig == "rover-2d"   ? roverMotionSettings()
                              : rig == "hokuyo-3" ? pioneerMotionSettings()
                                                  : s.walk;
  return walkPath(scene.path, scene.floorZ, motion, s.seed, s.startTime, s.duration);
}

// Stop-and-go: an occlusion only matters while a station scans, so each one is moved into
// the station scanning at (or next after) its placed time, a third of the way into the scan
// and for at most half of it.
void occludeStations(std::vector<LossEvent>& events, const std::vector<Station>& stations) {
  if (stations.empty()) return;
  for (auto& e : events) {
    if (e.kind != LossKind::Occlusion) continue;
    const Station* at = &stations.back();
    for (const auto& st : stations) {
      if (st.end > e.time) {
        at = &st;
        break;
      }
    }
    const double length = at->end - at->start;
    e.time = at->start + length / 3;
    e.duration = std::min(e.duration, length / 2);
  }
}

}  // namespace

Result<std::unique_ptr<Session>> Session::create(const Scene& base,
                                                 const SimulationSettings& settings) {
  TRAVERSE_TRY(settings.validate());
  auto rig = chooseRig(base, settings.rig);
  if (!rig) return rig.error();
  auto scene = sceneAtEpoch(base, settings.epoch);
  if (!scene) return scene.error();
  std::unique_ptr<Session> session(new Session());
  session->scene_ = std::move(scene.value());
  session->settings_ = settings;
  session->rig_ = *rig;
  auto caster = RayCaster::create(buildSceneMesh(session->scene_));
  if (!caster) return caster.error();
  session->caster_ = std::move(caster.value());
  if (settings.people) {
    session->caster_->setPeople(Crowd{session->scene_.people, session->scene_.floorZ,
                                      settings.startTime});
  }
  const bool rover = *rig == "rover-2d";
  auto walk = platformMotion(session->scene_, *rig, settings, session->plan_);
  if (!walk) return walk.error();
  session->walk_ = std::move(walk.value());
  auto losses = placeLosses(settings.loss, session->walk_.trajectory, settings.seed);
  if (!losses) return losses.error();
  session->losses_ = std::move(losses.value());
  if (session->isPanTilt()) occludeStations(session->losses_, session->plan_.stations);
  session->walk_.trajectory = applySpins(session->walk_.trajectory, session->losses_);
  std::vector<std::pair<double, double>> covered;
  for (const auto& e : session->losses_) {
    if (e.kind == LossKind::Occlusion) covered.emplace_back(e.time, e.time + e.duration);
  }
  const auto& gt = session->walk_.trajectory;
  session->lidar_ = std::make_unique<Vlp16Model>(*session->caster_, gt, settings.lidar,
                                                 settings.seed, settings.startTime);
  session->lidar_->setCovered(covered, settings.loss.occlusionReturn);
  session->cameras_ =
      std::make_unique<CameraModel>(*session->caster_, gt, settings.cameras, settings.seed);
  if (session->hasVlp16() && settings.cameras.enabled) session->mounts_ = frontBackCameras(0.45);
  if (rover) {
    session->horizontal_ = std::make_unique<RplidarModel>(
        *session->caster_, gt, Eigen::Isometry3d::Identity(), settings.rplidar, settings.seed,
        1, settings.startTime);
    session->vertical_ = std::make_unique<RplidarModel>(*session->caster_, gt,
                                                        settings.roverMount.baseFromVertical(),
                                                        settings.rplidar, settings.seed, 2,
                                                        settings.startTime);
    session->horizontal_->setCovered(covered, settings.loss.occlusionReturn);
    session->vertical_->setCovered(covered, settings.loss.occlusionReturn);
  }
  if (*rig == "hokuyo-3") {
    std::uint64_t stream = 11;
    for (auto& mount : hokuyoMounts()) {
      session->lrfs_.push_back(std::make_unique<HokuyoModel>(*session->caster_, gt,
                                                             std::move(mount), settings.hokuyo,
                                                             settings.seed, stream++,
                                                             settings.startTime));
      session->lrfs_.back()->setCovered(covered, settings.loss.occlusionReturn);
    }
  }
  if (session->isPanTilt()) {
    session->pantilt_ =
        std::make_unique<PanTiltModel>(*session->caster_, settings.pantilt, settings.seed);
    session->pantilt_->setCovered(covered, settings.loss.occlusionReturn);
  }
  return session;
}

Result<PointCloud> Session::referenceCloud(const Progress& progress) const {
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(groundTruth().size());
  for (const auto& p : groundTruth().poses()) positions.push_back(p.translation);
  ReferenceSettings rs = settings_.reference;
  rs.threads = settings_.threads;
  rs.maxRange = std::min(rs.maxRange, settings_.lidar.maxRange);
  if (isRover()) {  // the vertical scanner sees its whole plane, up to the A1's 12 m
    rs.maxElevationDeg = 90.0;
    rs.maxRange = std::min(rs.maxRange, settings_.rplidar.maxRange);
  } else if (!hasVlp16()) {  // vertical LRFs, or a pan-tilt raster to the zenith
    rs.maxElevationDeg = 90.0;
    rs.maxRange = std::min(rs.maxRange, isPanTilt() ? settings_.pantilt.maxRange
                                                    : settings_.hokuyo.maxRange);
  }
  return sampleReferenceCloud(*caster_, viewpointsAlong(positions, rs.viewpointStep), rs,
                              progress);
}

Result<SimulationReport> Session::record(const std::string& outDir,
                                         const Progress& progress) const {
  std::error_code ec;
  std::filesystem::create_directories(outDir, ec);
  if (ec) return Error::io("cannot create the output folder '" + outDir + "': " + ec.message());
  const std::filesystem::path dir(outDir);
  SimulationReport report;
  report.scene = scene_.name;
  report.rig = rig_;
  report.startTime = groundTruth().startTime();
  report.duration = groundTruth().endTime() - groundTruth().startTime();
  report.pathLength = groundTruth().pathLength();
  report.speed = walk_.speed;

  const auto bagPath = (dir / "recording.bag").string();
  auto bag = writeBag(*this, bagPath, progress.child(0.0, settings_.writeReference ? 0.7 : 1.0));
  if (!bag) return bag.error();
  report.sweeps = bag->sweeps;
  report.points = bag->points;
  report.rays = bag->rays;
  report.imuMessages = bag->imu;
  report.sweepSeconds = bag->sweepSeconds;
  report.images = bag->frames.size();
  report.scans = bag->scans;
  report.odometryMessages = bag->odometry;
  report.stations = bag->stations;
  report.skippedMessages = bag->skipped;
  report.packets = bag->packets;
  report.losses = losses_;
  report.files.push_back(bagPath);
  if (!mounts_.empty()) {
    const auto imagesPath = (dir / "images.json").string();
    TRAVERSE_TRY(writeText(imagesPath, imagesJson(mounts_, settings_.cameras, bag->frames)));
    report.files.push_back(imagesPath);
  }
  const auto lossesPath = (dir / "losses.json").string();
  TRAVERSE_TRY(writeText(lossesPath, lossesJson(scene_.name, rig_, settings_.startTime, losses_)));
  report.files.push_back(lossesPath);
  if (isPanTilt()) {
    const auto stationsPath = (dir / "stations.json").string();
    TRAVERSE_TRY(writeText(stationsPath, stationsJson(*this)));
    report.files.push_back(stationsPath);
  }
  const auto rigPath = (dir / "rig.json").string();
  TRAVERSE_TRY(writeText(rigPath, rigJson(*this)));
  report.files.push_back(rigPath);

  const auto tumPath = (dir / "trajectory_gt.tum").string();
  TRAVERSE_TRY(writeTum(tumPath, groundTruth()));
  report.files.push_back(tumPath);
  const auto truthPath = (dir / "truth.json").string();
  TRAVERSE_TRY(writeText(truthPath, truthJson(scene_, truth())));
  report.files.push_back(truthPath);

  if (settings_.writeReference) {
    auto reference = referenceCloud(progress.child(0.7, 0.95));
    if (!reference) return reference.error();
    const auto plyPath = (dir / "gt_cloud.ply").string();
    TRAVERSE_TRY(writeCloudFile(plyPath, *reference, {}, progress.child(0.95, 1.0)));
    report.referencePoints = reference->size();
    report.files.push_back(plyPath);
  }
  progress.report(1.0, "done");
  return report;
}

Result<SimulationReport> simulate(const Scene& scene, const std::string& outDir,
                                  const SimulationSettings& settings, const Progress& progress) {
  auto session = Session::create(scene, settings);
  if (!session) return session.error();
  return (*session)->record(outDir, progress);
}

Result<SimulationReport> simulate(const std::string& sceneNameOrPath, const std::string& outDir,
                                  const SimulationSettings& settings, const Progress& progress) {
  auto scene = loadScene(sceneNameOrPath);
  if (!scene) return scene.error();
  return simulate(*scene, outDir, settings, progress);
}

}  // namespace traverse::sim
