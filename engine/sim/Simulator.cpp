#include "sim/Simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "io/bag/BagWriter.hpp"
#include "io/cloud/CloudFile.hpp"
#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"
#include "sim/SceneMesh.hpp"

namespace traverse::sim {
namespace {

constexpr const char* kLidarFrame = "velodyne";
constexpr std::size_t kMaxThreads = 64;

msg::Time rosTime(double t) {
  return msg::Time::fromNsec(static_cast<std::uint64_t>(std::llround(t * 1e9)));
}

Result<std::string> chooseRig(const Scene& scene, const std::string& wanted) {
  const auto& known = simulatedRigs();
  auto simulated = [&](const std::string& r) {
    return std::find(known.begin(), known.end(), r) != known.end();
  };
  if (!wanted.empty()) {
    if (simulated(wanted)) return wanted;
    return Error::unsupported("rig '" + wanted + "' is not simulated yet (this build simulates " +
                              known.front() + ")");
  }
  for (const auto& r : scene.rigs) {
    if (simulated(r)) return r;
  }
  return known.front();
}

template <class M>
std::uint32_t connect(BagWriter& bag, const std::string& topic) {
  const auto& info = ros::typeInfo<M>();
  return bag.addConnection(topic, info.type, info.md5sum, info.definition, "/traverse_sim");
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
  std::size_t sweeps = 0, points = 0, rays = 0, imu = 0;
  double sweepSeconds = 0.0;
};

Result<BagOutput> writeBag(const Session& session, const std::string& path,
                           const Progress& progress) {
  auto opened = BagWriter::open(path);
  if (!opened) return opened.error();
  BagWriter bag = std::move(opened.value());
  const auto cloudConn = connect<msg::PointCloud2>(bag, "/velodyne_points");
  const auto imuConn = connect<msg::Imu>(bag, "/imu");
  const auto& s = session.settings();
  const auto imu = simulateImu(session.groundTruth(), s.imu, s.seed, kLidarFrame);
  const std::size_t total = session.sweepCount();
  const std::size_t batch = static_cast<std::size_t>(std::max(1, s.threads)) * 2;
  BagOutput out;
  std::size_t nextImu = 0;
  for (std::size_t first = 0; first < total; first += batch) {
    if (progress.cancelled()) return Error::cancelled();
    const auto t0 = std::chrono::steady_clock::now();
    auto sweeps = sweepBatch(session.lidar(), first, std::min(batch, total - first), s.threads);
    out.sweepSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& sweep : sweeps) {
      const double published = sweep.startTime + s.lidar.sweepDuration();
      for (; nextImu < imu.size() && imu[nextImu].header.stamp.toSec() <= published; ++nextImu) {
        TRAVERSE_TRY(bag.write(imuConn, imu[nextImu].header.stamp, ros::encode(imu[nextImu])));
      }
      msg::Header header;
      header.seq = static_cast<std::uint32_t>(sweep.index);
      header.stamp = rosTime(sweep.startTime);
      header.frameId = kLidarFrame;
      const auto message = ros::toPointCloud2(sweep.cloud, header);
      TRAVERSE_TRY(bag.write(cloudConn, rosTime(published), ros::encode(message)));
      out.points += sweep.cloud.size();
      out.rays += sweep.rays;
      ++out.sweeps;
    }
    progress.report(static_cast<double>(first + sweeps.size()) / total, "simulating sweeps");
  }
  for (; nextImu < imu.size(); ++nextImu) {
    TRAVERSE_TRY(bag.write(imuConn, imu[nextImu].header.stamp, ros::encode(imu[nextImu])));
  }
  out.imu = imu.size();
  TRAVERSE_TRY(bag.close());
  return out;
}

Status writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return Error::io("cannot create '" + path + "'");
  f << text;
  f.close();
  if (!f) return Error::io("could not write '" + path + "' (disk full?)");
  return Status::success();
}

}  // namespace

const std::vector<std::string>& simulatedRigs() {
  static const std::vector<std::string> rigs = {"backpack-vlp16"};
  return rigs;
}

Status SimulationSettings::validate() const {
  if (!(duration >= 0)) return Error::invalid("the duration must be >= 0 seconds");
  if (threads < 1 || threads > static_cast<int>(kMaxThreads)) {
    return Error::invalid("threads must be between 1 and 64");
  }
  TRAVERSE_TRY(lidar.validate());
  TRAVERSE_TRY(walk.validate());
  TRAVERSE_TRY(imu.validate());
  return reference.validate();
}

Result<std::unique_ptr<Session>> Session::create(const Scene& scene,
                                                 const SimulationSettings& settings) {
  TRAVERSE_TRY(settings.validate());
  auto rig = chooseRig(scene, settings.rig);
  if (!rig) return rig.error();
  std::unique_ptr<Session> session(new Session());
  session->scene_ = scene;
  session->settings_ = settings;
  session->rig_ = *rig;
  auto caster = RayCaster::create(buildSceneMesh(scene));
  if (!caster) return caster.error();
  session->caster_ = std::move(caster.value());
  auto walk = walkPath(scene.path, scene.floorZ, settings.walk, settings.seed,
                       settings.startTime, settings.duration);
  if (!walk) return walk.error();
  session->walk_ = std::move(walk.value());
  session->lidar_ = std::make_unique<Vlp16Model>(*session->caster_, session->walk_.trajectory,
                                                 settings.lidar, settings.seed,
                                                 settings.startTime);
  return session;
}

Result<PointCloud> Session::referenceCloud(const Progress& progress) const {
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(groundTruth().size());
  for (const auto& p : groundTruth().poses()) positions.push_back(p.translation);
  ReferenceSettings rs = settings_.reference;
  rs.threads = settings_.threads;
  rs.maxRange = std::min(rs.maxRange, settings_.lidar.maxRange);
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
  report.files.push_back(bagPath);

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

Result<SimulationReport> simulate(const std::string& sceneNameOrPath, const std::string& outDir,
                                  const SimulationSettings& settings, const Progress& progress) {
  auto scene = loadScene(sceneNameOrPath);
  if (!scene) return scene.error();
  auto session = Session::create(*scene, settings);
  if (!session) return session.error();
  return (*session)->record(outDir, progress);
}

}  // namespace traverse::sim
