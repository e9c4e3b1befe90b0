// The static-pantilt profile (seed 001) on the simulated flat-4-rooms: station poses against
// the truth (stations.json), the rooms measured on the result's section against truth.json,
// the planar ICP on its own, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "SimSessions.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"
#include "measure/Distances.hpp"
#include "measure/Section.hpp"
#include "measure/WallLines.hpp"
#include "sim/Simulator.hpp"
#include "slam/Slam.hpp"
#include "slam/pantilt/PanTilt.hpp"
#include "slam/pantilt/PlanarIcp.hpp"
#include "slam/VoxelMap.hpp"

namespace traverse::slam::pantilt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kStepDeg = 1.0;

// The stop-and-go survey of flat-4-rooms, made once per simulator build (SimSessions.hpp).
std::string session() {
  sim::SimulationSettings s;
  s.rig = "static-pantilt";
  s.seed = 1;
  s.pantilt.stepDeg = kStepDeg;
  s.writeReference = false;
  return test::simulatedSession("flat-4-rooms", s);
}

json readJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

Eigen::Isometry3d isometry(const json& j) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const auto& t = j.at("translation");
  const auto& q = j.at("quaternion");
  T.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  T.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  return T;
}

double yawOf(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

struct FlatRun {
  SlamResult result;
  std::vector<Eigen::Isometry3d> truth;  // T_world_pantilt per station
  std::string out, dir;
};

const FlatRun& flatRun() {
  static const FlatRun run = [] {
    FlatRun r;
    r.dir = session();
    r.out = test::scratchDir();
    SlamConfig c;
    c.processName = "flat-4-rooms pan-tilt";
    c.profile = "static-pantilt";
    c.bagPath = r.dir + "/recording.bag";
    c.minRange = 0.1;
    c.maxRange = 30.0;
    Progress progress({}, [](const std::string& w) { std::cout << "warning: " << w << "\n"; });
    auto res = runSlam(c, r.out, progress);
    if (!res) throw std::runtime_error(res.error().message);
    r.result = std::move(*res);
    const json stations = readJson(r.dir + "/stations.json");
    for (const auto& s : stations["stations"]) {
      r.truth.push_back(isometry(s["worldFromScanner"]));
    }
    return r;
  }();
  return run;
}

TEST(PanTilt, StationPosesMatchTheTruthWithinAFewCentimetres) {
  const FlatRun& r = flatRun();
  ASSERT_EQ(r.result.trajectory.size(), r.truth.size());
  ASSERT_EQ(r.truth.size(), 11u);
  const Eigen::Isometry3d world_from_map = r.truth[0];
  double worst = 0, worstDr = 0, worstYaw = 0, sum = 0;
  for (std::size_t k = 0; k < r.truth.size(); ++k) {
    const Eigen::Isometry3d est = world_from_map * r.result.trajectory[k].transform();
    const Eigen::Isometry3d dr = world_from_map * r.result.coarse[k].transform();
    const double e = (est.translation() - r.truth[k].translation()).norm();
    const double d = (dr.translation() - r.truth[k].translation()).norm();
    const double yaw = std::abs(std::remainder(yawOf(est) - yawOf(r.truth[k]), 2 * M_PI));
    std::cout << "station " << k << ": ICP error " << 100 * e << " cm, " << yaw * 180 / M_PI
              << " deg; dead reckoning " << 100 * d << " cm\n";
    EXPECT_LE(e, d + 0.005) << "station " << k << ": ICP must not make a station worse";
    worst = std::max(worst, e);
    worstDr = std::max(worstDr, d);
    worstYaw = std::max(worstYaw, yaw);
    sum += e;
  }
  // Eleven stations placed as an operator does (two per room on a diagonal, each room's far
  // station facing the walls its near one saw; three in the hall linking the rooms through
  // the doors): consecutive hemispheres overlap. Dead reckoning (seed 001's 1.5 %
  // potentiometer scale, 1 deg heading noise) drifts to 12.9 cm; ICP brings every station
  // within 1.46 cm (mean 0.68 cm) and 0.15 deg of the truth. Measured with Embree's best
  // kernels here and with its SSE2 kernels (TRAVERSE_EMBREE_ISA=sse2, which every x86-64 CPU
  // runs; the scans then differ in a few edge rays): worst 1.453 / 1.456 cm, mean 0.68 / 0.68
  // cm, yaw 0.150 / 0.151 deg, drift 12.86 / 12.84 cm. The bounds leave about 2x: worst 3 cm,
  // mean 1.5 cm, yaw 0.4 deg; the drift bound (10 cm) only checks that the survey gives the
  // ICP something to correct. (Before room B's far station faced the near one's walls it
  // kept its dead-reckoned pose, 4.4 cm and 0.9 deg off, and room B's width was +0.92 %.)
  EXPECT_GE(worstDr, 0.10) << "the survey must give dead reckoning something to correct";
  EXPECT_LE(worst, 0.03);
  EXPECT_LE(sum / static_cast<double>(r.truth.size()), 0.015);
  EXPECT_LE(worst, worstDr / 3);
  EXPECT_LT(worstYaw * 180 / M_PI, 0.4);
}

// Every plan dimension of truth.json on the section (z = 1.5; the hall's length above the
// flat door, z = 2.3), each one measured: the four rooms' lengths, which end on the 0.1 m
// partitions, their widths and the hall's. Seed 001 reached 1.538 %. Measured: all within
// 0.209 % (the hall's width; room B's width -0.18 %) with Embree's best kernels and within
// 0.209 % with its SSE2 kernels; the bound, 0.5 %, leaves 2.4x that.
TEST(PanTilt, RoomDimensionsOnTheSectionWithinHalfAPercent) {
  const FlatRun& r = flatRun();
  ASSERT_FALSE(r.truth.empty());
  auto cloud = readCloudFile(r.out + "/cloud.ply");
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  // The map frame is the first station's: bring the cloud into the world to use the truth's
  // measurement points.
  const Eigen::Isometry3d T = r.truth[0];
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    cloud->positions[i] = (T * cloud->world(i)).cast<float>();
  }
  cloud->origin.setZero();
  const auto truth = readJson(r.dir + "/truth.json");
  std::map<double, std::vector<measure::WallLine>> wallsAt;
  std::size_t measured = 0;
  for (const auto& d : truth["dimensions"]) {
    if (std::abs(d["axis"][2].get<double>()) > 0.5) continue;  // heights: not on a plan
    const std::string name = d["name"];
    const Eigen::Vector3d from(d["from"][0], d["from"][1], d["from"][2]);
    const Eigen::Vector3d to(d["to"][0], d["to"][1], d["to"][2]);
    const double z = from.z();
    if (!wallsAt.count(z)) {
      auto s = measure::horizontalSection(*cloud, {z, 0.1});
      ASSERT_TRUE(s.ok()) << s.error().message;
      // The LiDAR-Lite's +-2.5 cm noise and 1 deg raster leave a wide, sparse band; the two
      // faces of a 0.1 m partition are 12 cm apart: a seed neighbourhood wider than that (or a
      // tolerance above 5 cm) fits one line between them and neither room length is found.
      measure::WallLineSettings ws;
      ws.tolerance = 0.04;
      ws.neighbourRadius = 0.12;
      ws.maxGap = 0.3;
      ws.mergeOffset = 0.05;
      ws.mergeGap = 0.5;
      auto w = measure::extractWallLines(s->points, ws);
      ASSERT_TRUE(w.ok()) << w.error().message;
      wallsAt[z] = *w;
      std::cout << "section at z " << z << ": " << s->size() << " points, " << w->size()
                << " wall lines\n";
    }
    auto dist = measure::wallToWall(wallsAt[z], from.head<2>(), to.head<2>(), 0.1);
    const double value = d["measured"];
    if (!dist) {
      std::cout << "  " << name << ": " << dist.error().message << "\n";
      ADD_FAILURE() << name << " must be measured";
      continue;
    }
    ++measured;
    const double rel = (dist->distance - value) / value;
    std::cout << "  " << name << ": " << dist->distance << " m, truth " << value << " m ("
              << 100 * rel << " %)\n";
    EXPECT_LT(std::abs(rel), 0.005) << name;
  }
  EXPECT_EQ(measured, 10u) << "four rooms' lengths and widths, the hall's width and length";
}

// The planar ICP where there is overlap: a station's own cloud, moved by a known planar
// offset, registers back onto itself.
TEST(PanTilt, PlanarIcpRecoversAKnownOffsetOfARealStationCloud) {
  const FlatRun& r = flatRun();
  auto cloud = readCloudFile(r.out + "/cloud.ply");
  ASSERT_TRUE(cloud.ok());
  std::vector<Eigen::Vector3f> station;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    if (cloud->poseId[i] == 0) station.push_back(cloud->world(i).cast<float>());
  }
  ASSERT_GT(station.size(), 3000u);
  SweepPoints s;
  s.points = station;
  const auto target = estimateNormals(voxelDownsample(s, 0.05).points, 0.25,
                                      Eigen::Vector3f::Zero());
  ASSERT_GT(target.size(), 1000u);
  const PointGrid grid(target.points, 0.1);
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.linear() = Eigen::AngleAxisd(3.0 * M_PI / 180, Eigen::Vector3d::UnitZ()).matrix();
  offset.translation() = Eigen::Vector3d(0.15, -0.10, 0.0);
  const auto fit = registerPlanar(target, target, grid, offset);
  const Eigen::Isometry3d error = fit.pose;  // should be the identity
  std::cout << "planar ICP from 18 cm / 3 deg: " << 1000 * error.translation().norm()
            << " mm, " << Eigen::AngleAxisd(error.linear()).angle() * 180 / M_PI << " deg, "
            << fit.correspondences << " pairs, rmse " << fit.rmse << " m\n";
  EXPECT_LT(error.translation().norm(), 0.005);
  EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle() * 180 / M_PI, 0.05);
  EXPECT_GT(fit.constraint, 0.05);
}

TEST(PanTilt, BadInputIsRefusedInOneSentence) {
  SlamConfig c;
  c.profile = "static-pantilt";
  c.bagPath = "/nonexistent/recording.bag";
  auto a = runSlam(c, test::scratchDir());
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("recording.bag"), std::string::npos);
  // A backpack recording has no pan-tilt scans with odometry: its one PointCloud2 topic is
  // read, but a missing odometry must not crash.
  sim::SimulationSettings backpack;
  backpack.rig = "backpack-vlp16";
  backpack.duration = 2.0;
  backpack.cameras.enabled = false;
  backpack.writeReference = false;
  c.bagPath = test::simulatedSession("lab-13m", backpack) + "/recording.bag";
  std::vector<std::string> warnings;
  Progress progress({}, [&](const std::string& w) { warnings.push_back(w); });
  auto backpackRun = runSlam(c, test::scratchDir(), progress);
  ASSERT_TRUE(backpackRun.ok()) << backpackRun.error().message;
  // Measured: its 20 sweeps are one station (nothing moved between them by the odometry it
  // lacks) on /velodyne_points, and the run says why in one warning.
  EXPECT_EQ(backpackRun->report.topic, "/velodyne_points");
  EXPECT_EQ(backpackRun->trajectory.size(), 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("has no odometry"), std::string::npos) << warnings[0];
  // An empty output folder is refused.
  auto b = runSlam(c, "");
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().kind, ErrorKind::Invalid);
}

}  // namespace
}  // namespace traverse::slam::pantilt
