// bench_slam [--scene NAME] [--duration S] [--seed N] [--dir DIR] [--loss-detection] [--no-baseline]
//
// Simulates SCENE (default corridor-55m, 60 s) into DIR (kept and reused when it already
// holds recording.bag), runs the SLAM post-process and a plain frame-to-frame
// point-to-point ICP baseline on the same bag in this process, and prints ATE RMSE after
// rigid alignment, sweeps per second and the real-time factor of both.
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <string>

#include "io/bag/BagReader.hpp"
#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"
#include "sim/Simulator.hpp"
#include "slam/Evaluation.hpp"
#include "slam/Icp.hpp"
#include "slam/Slam.hpp"
#include "slam/VoxelMap.hpp"

using namespace traverse;

namespace {

double seconds(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Frame-to-frame point-to-point ICP (no features, no deskew, no map): each sweep,
// downsampled to 0.2 m, is registered to the previous one with a constant-velocity guess.
Result<Trajectory> baseline(const std::string& bagPath, double& wall) {
  const auto start = std::chrono::steady_clock::now();
  auto bag = BagReader::open(bagPath);
  if (!bag) return bag.error();
  BagQuery q;
  q.topics = {"/velodyne_points"};
  Trajectory out;
  slam::SweepPoints previous;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity(), motion = pose;
  slam::IcpSettings s;
  s.maxCorrespondence = 0.5;
  s.maxIterations = 30;
  s.pointWeight = 1.0;
  auto st = bag->read(q, [&](const BagMessageView& m) -> Status {
    auto msg = ros::decode<msg::PointCloud2>(m.data, m.size);
    if (!msg) return msg.error();
    auto cloud = ros::toPointCloud(*msg);
    if (!cloud) return cloud.error();
    slam::SweepPoints sweep;
    for (const auto& p : cloud->positions)
      if (p.squaredNorm() > 0.64f) sweep.points.push_back(p);
    sweep = slam::voxelDownsample(sweep, 0.2);
    if (!previous.points.empty()) {
      slam::VoxelMap map(0.5, 20);  // no normals: every residual is point to point
      map.insert(previous, Eigen::Isometry3d::Identity());
      const auto r = slam::registerToMap(sweep, map, motion, s);
      motion = r.pose;
      pose = pose * motion;
    }
    out.add(StampedPose::fromTransform(msg->header.stamp.toSec(), pose));
    previous = std::move(sweep);
    return {};
  });
  if (!st) return st.error();
  wall = seconds(start);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene = "corridor-55m", dir;
  double duration = 60;
  int seed = 1;
  bool lossDetection = false, withBaseline = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--scene" && i + 1 < argc) scene = argv[++i];
    else if (a == "--duration" && i + 1 < argc) duration = std::atof(argv[++i]);
    else if (a == "--dir" && i + 1 < argc) dir = argv[++i];
    else if (a == "--seed" && i + 1 < argc) seed = std::atoi(argv[++i]);
    else if (a == "--loss-detection") lossDetection = true;
    else if (a == "--no-baseline") withBaseline = false;
    else {
      std::cerr << "usage: bench_slam [--scene NAME] [--duration S] [--dir DIR] "
                   "[--loss-detection] [--no-baseline]\n";
      return 2;
    }
  }
  if (dir.empty()) dir = (std::filesystem::temp_directory_path() / ("bench_slam-" + scene)).string();
  const std::string bag = dir + "/recording.bag";
  if (!std::filesystem::exists(bag)) {
    sim::SimulationSettings settings;
    settings.duration = duration;
    settings.writeReference = false;
    settings.seed = static_cast<std::uint64_t>(seed);
    settings.rig = "backpack-vlp16";
    const auto t = std::chrono::steady_clock::now();
    auto r = sim::simulate(scene, dir, settings);
    if (!r) {
      std::cerr << "simulate: " << r.error().message << '\n';
      return 1;
    }
    std::cout << "simulated " << scene << " " << r->duration << " s, " << r->pathLength
              << " m in " << seconds(t) << " s\n";
  }
  auto truth = readTum(dir + "/trajectory_gt.tum");
  if (!truth) {
    std::cerr << truth.error().message << '\n';
    return 1;
  }
  slam::SlamConfig config;
  config.processName = "bench " + scene;
  config.bagPath = bag;
  config.lossDetection = lossDetection;
  auto result = slam::runSlam(config, dir + "/slam");
  if (!result) {
    std::cerr << "slam: " << result.error().message << '\n';
    return 1;
  }
  const auto& rep = result->report;
  auto ate = slam::absoluteTrajectoryError(result->trajectory, *truth);
  auto coarse = slam::absoluteTrajectoryError(result->coarse, *truth);
  std::cout << std::fixed << std::setprecision(4);
  std::cout << "SLAM " << scene << ": " << rep.sweepsProcessed << " sweeps, "
            << rep.processedDuration << " s of recording, path "
            << result->trajectory.pathLength() << " m (truth " << truth->pathLength() << ")\n";
  if (std::getenv("BENCH_SLAM_RELATIVE")) {
    const auto& tr = result->coarse;
    for (std::size_t k = 1; k < tr.size() && k < 40; ++k) {
      const auto est = tr[k - 1].transform().inverse() * tr[k].transform();
      const auto g = truth->at(tr[k - 1].time)->transform().inverse() *
                     truth->at(tr[k].time)->transform();
      const Eigen::Vector3d e = (g.inverse() * est).translation();
      std::cout << k << " rel err " << e.transpose() << " truth " << g.translation().transpose()
                << "\n";
    }
  }
  if (ate) std::cout << "  ATE RMSE        " << ate->rmse << " m (max " << ate->max << ")\n";
  if (coarse) std::cout << "  step 1 ATE RMSE " << coarse->rmse << " m\n";
  for (const auto& t : rep.timings) std::cout << "  " << std::setw(14) << t.step << "  " << t.seconds << " s\n";
  std::cout << "  total           " << rep.totalSeconds << " s, " << rep.sweepsPerSecond
            << " sweeps/s, real-time factor " << rep.realTimeFactor << "\n";
  std::cout << "  residual        mean " << rep.meanRmse << " m, fitness " << rep.meanFitness
            << ", min constraint " << rep.minConstraint << "\n";
  std::cout << "  losses          " << rep.losses.size() << (rep.lostTrack ? " (lost track)" : "")
            << "\n";
  for (std::size_t i = 0; i < rep.losses.size() && i < 10; ++i) {
    const auto& l = rep.losses[i];
    std::cout << "    " << l.time << " s " << l.step << ": " << l.reason << "\n";
  }
  if (withBaseline) {
    double wall = 0;
    auto b = baseline(bag, wall);
    if (!b) {
      std::cerr << "baseline: " << b.error().message << '\n';
      return 1;
    }
    auto bate = slam::absoluteTrajectoryError(*b, *truth);
    const double recorded = b->endTime() - b->startTime();
    std::cout << "baseline frame-to-frame point-to-point ICP: " << b->size() << " sweeps in "
              << wall << " s, " << b->size() / wall << " sweeps/s, real-time factor "
              << recorded / wall << "\n";
    if (bate) std::cout << "  ATE RMSE        " << bate->rmse << " m (max " << bate->max << ")\n";
    if (bate && ate) std::cout << "  ATE ratio baseline / SLAM " << bate->rmse / ate->rmse << "\n";
  }
  return 0;
}
