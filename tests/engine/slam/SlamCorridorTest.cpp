// Seed 000's long corridors through the backpack SLAM: the whole 55.79 m corridor of case
// study 1 (60 s, entering a room at the end) and the 110.19 m glass corridor of case study 4:
// trajectory error, the levelled frame, and Tables 6 and 9's dimensions measured on the
// result's horizontal section at z = 1.5 +- 0.1 m; and the levelled frame on a short lab walk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/Trajectory.hpp"
#include "io/cloud/CloudFile.hpp"
#include "measure/Distances.hpp"
#include "measure/Section.hpp"
#include "measure/WallLines.hpp"
#include "sim/SceneMesh.hpp"
#include "sim/Simulator.hpp"
#include "slam/Evaluation.hpp"
#include "slam/Slam.hpp"
#include "spatial/PointGrid.hpp"
#include "TestData.hpp"

namespace traverse::slam {
namespace {

namespace fs = std::filesystem;

// The walker of seed 1 with the VLP-16 backpack (no reference cloud, no cameras: not used).
sim::SimulationSettings backpackWalk(double duration) {
  sim::SimulationSettings s;
  s.duration = duration;
  s.seed = 1;
  s.rig = "backpack-vlp16";
  s.writeReference = false;
  s.cameras.enabled = false;
  return s;
}

// The named dimensions of truth.json measured on the SLAM result's horizontal section at
// z = 1.5 +- 0.1 m (the cloud moved into the truth frame by the ATE alignment), each within
// 0.5 % of the truth; every name must be measurable.
void measureOnSection(const std::string& dir, const AteResult& ate,
                      const std::vector<std::string>& names) {
  auto cloud = readCloudFile(dir + "/out/cloud.ply");
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  PointCloud moved;
  moved.origin = Eigen::Vector3d::Zero();
  moved.positions.reserve(cloud->size());
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    moved.positions.push_back((ate.T_truth_estimate * cloud->world(i)).cast<float>());
  }
  auto section = measure::horizontalSection(moved, {});
  ASSERT_TRUE(section.ok()) << section.error().message;
  measure::WallLineSettings w;
  w.mergeOffset = 0.05;
  w.tolerance = 0.05;  // the SLAM cloud: VLP-16 noise (1.5 cm) on 2 cm voxels
  auto walls = measure::extractWallLines(section->points, w);
  ASSERT_TRUE(walls.ok()) << walls.error().message;
  std::ifstream in(dir + "/sim/truth.json");
  const auto truthJson = nlohmann::json::parse(in);
  std::map<std::string, double> got;
  for (const auto& d : truthJson.at("dimensions")) {
    const std::string name = d.at("name");
    if (std::find(names.begin(), names.end(), name) == names.end()) continue;
    const Eigen::Vector2d a(d.at("from")[0].get<double>(), d.at("from")[1].get<double>());
    const Eigen::Vector2d b(d.at("to")[0].get<double>(), d.at("to")[1].get<double>());
    const double value = d.at("measured");
    auto m = measure::wallToWall(*walls, a, b, 0.15);
    if (!m) {
      std::cout << "  " << name << ": " << m.error().message << '\n';
      continue;
    }
    got[name] = m->distance;
    std::cout << "  " << name << ": " << m->distance << " m on the section, truth " << value
              << " m (" << 100.0 * (m->distance - value) / value << " %)\n";
    EXPECT_LE(std::abs(m->distance - value), 0.005 * value) << name;
  }
  for (const auto& name : names) EXPECT_EQ(got.count(name), 1u) << name << " not measured";
}

// Every static surface of the scene (all faces of its mesh, hidden ones too) sampled every
// 4 cm: "within 10 cm of a real surface" is then within 10 cm of one of these samples.
std::vector<Eigen::Vector3f> sceneSurfaces(const std::string& scene) {
  std::vector<Eigen::Vector3f> out;
  auto loaded = sim::loadScene(scene);
  EXPECT_TRUE(loaded.ok());
  if (!loaded) return out;
  for (const auto& q : sim::buildSceneMesh(*loaded).quads) {
    const int nu = std::max(1, static_cast<int>(std::ceil(q.edgeU.norm() / 0.04)));
    const int nv = std::max(1, static_cast<int>(std::ceil(q.edgeV.norm() / 0.04)));
    for (int i = 0; i <= nu; ++i) {
      for (int j = 0; j <= nv; ++j) {
        out.push_back((q.corner + q.edgeU * (double(i) / nu) + q.edgeV * (double(j) / nv))
                          .cast<float>());
      }
    }
  }
  return out;
}

// How much of a SLAM cloud is real: the share of its points within 10 cm of a real surface
// (the scene's static geometry: no people, no ghosts) and of the reference (gt_cloud.ply: the
// surfaces the walk's viewpoints see; it misses some that the sensor sees from afar, such as
// hall-glass's far corridor wall through the entrance), and the reference's completeness, the
// share of its points with a cloud point within 5 cm.
struct CloudScore {
  std::size_t points = 0;
  double real = 0.0, nearReference = 0.0, complete = 0.0;
};

CloudScore scoreCloud(const std::vector<Eigen::Vector3f>& cloud,
                      const std::vector<Eigen::Vector3f>& reference,
                      const std::vector<Eigen::Vector3f>& surfaces) {
  CloudScore s;
  s.points = cloud.size();
  if (cloud.empty() || reference.empty()) return s;
  const spatial::PointGrid ref(reference, 0.1f), own(cloud, 0.05f), real(surfaces, 0.1f);
  std::size_t onSurface = 0, near = 0, complete = 0;
  for (const auto& p : cloud) {
    onSurface += real.anyWithin(p, 0.10f);
    near += ref.anyWithin(p, 0.10f);
  }
  for (const auto& q : reference) complete += own.anyWithin(q, 0.05f);
  s.real = static_cast<double>(onSurface) / static_cast<double>(cloud.size());
  s.nearReference = static_cast<double>(near) / static_cast<double>(cloud.size());
  s.complete = static_cast<double>(complete) / static_cast<double>(reference.size());
  return s;
}

// The SLAM result's cloud.ply and reflections.ply in the truth frame.
struct ResultClouds {
  std::vector<Eigen::Vector3f> kept, moved, moving, reference;
};

ResultClouds resultClouds(const std::string& dir, const AteResult& ate) {
  ResultClouds out;
  auto read = [&](const std::string& path, std::vector<Eigen::Vector3f>& dst, bool align) {
    auto c = readCloudFile(path);
    ASSERT_TRUE(c.ok()) << c.error().message;
    dst.reserve(c->size());
    for (std::size_t i = 0; i < c->size(); ++i) {
      dst.push_back(((align ? ate.T_truth_estimate : Eigen::Isometry3d::Identity()) *
                     c->world(i)).cast<float>());
    }
  };
  read(dir + "/out/cloud.ply", out.kept, true);
  read(dir + "/out/reflections.ply", out.moved, true);
  read(dir + "/out/moving.ply", out.moving, true);
  read(dir + "/sim/gt_cloud.ply", out.reference, false);
  return out;
}

// Reflection ghosts and people's traces (filters/Reflections.hpp) on a simulated glass scene:
// before the filter (cloud.ply + reflections.ply + moving.ply, the raw cloud) and after it
// (cloud.ply); every point of the raw cloud is in one of the three files, none is dropped.
void checkReflections(const std::string& scene, const std::string& dir, const AteResult& ate,
                      const SlamReport& rep, double minReal) {
  ResultClouds c;
  ASSERT_NO_FATAL_FAILURE(c = resultClouds(dir, ate));
  std::vector<Eigen::Vector3f> raw = c.kept;
  raw.insert(raw.end(), c.moved.begin(), c.moved.end());
  raw.insert(raw.end(), c.moving.begin(), c.moving.end());
  const auto surfaces = sceneSurfaces(scene);
  const CloudScore before = scoreCloud(raw, c.reference, surfaces);
  const CloudScore after = scoreCloud(c.kept, c.reference, surfaces);
  auto print = [](const char* name, const CloudScore& s) {
    std::cout << "  " << name << s.points << " points, " << 100.0 * s.real
              << " % within 10 cm of a real surface (" << 100.0 * s.nearReference
              << " % of the reference), completeness " << 100.0 * s.complete << " %\n";
  };
  print("raw cloud: ", before);
  print("filtered:  ", after);
  std::cout << "  " << rep.reflectionPoints << " reflections and " << rep.movingPoints
            << " moving points moved out, " << rep.glass.size() << " panes\n";
  for (const auto& g : rep.glass) {
    std::cout << "    pane n = (" << g.normal.transpose() << "), d = " << g.d << ", " << g.area
              << " m2, " << g.seenThrough << " points behind, " << g.reflections
              << " reflections\n";
  }
  EXPECT_EQ(rep.reflectionPoints, c.moved.size());
  EXPECT_EQ(rep.movingPoints, c.moving.size());
  EXPECT_GE(after.real, minReal);
  EXPECT_GE(after.complete, before.complete - 0.005);  // at most 0.5 points lost
  EXPECT_FALSE(rep.glass.empty());
}

// Points of `cloud` within 3 cm of the vertical plane n . x = d (truth frame).
std::size_t onPlane(const std::vector<Eigen::Vector3f>& cloud, const Eigen::Vector3f& n, float d) {
  std::size_t k = 0;
  for (const auto& p : cloud) k += std::abs(n.dot(p) - d) < 0.03f;
  return k;
}

// One simulated walk through the backpack SLAM (loss detection on), scored against its truth.
struct WalkRun {
  SlamResult result;
  Trajectory truth;
  AteResult ate;
};

// Simulates `scene` into dir/sim, runs the SLAM into dir/out and measures the ATE; call it
// through ASSERT_NO_FATAL_FAILURE.
void runWalk(const std::string& scene, const std::string& dir,
             const sim::SimulationSettings& settings, WalkRun& run) {
  fs::remove_all(dir);
  auto simulated = sim::simulate(scene, dir + "/sim", settings);
  ASSERT_TRUE(simulated.ok()) << simulated.error().message;
  SlamConfig c;
  c.bagPath = dir + "/sim/recording.bag";
  c.lossDetection = true;
  auto r = runSlam(c, dir + "/out");
  ASSERT_TRUE(r.ok()) << r.error().message;
  run.result = std::move(*r);
  auto truth = readTum(dir + "/sim/trajectory_gt.tum");
  ASSERT_TRUE(truth.ok()) << truth.error().message;
  run.truth = std::move(*truth);
  auto ate = absoluteTrajectoryError(run.result.trajectory, run.truth);
  ASSERT_TRUE(ate.ok()) << ate.error().message;
  run.ate = *ate;
}

// Levelled frame: up in every estimated pose's sensor frame against the truth's (the truth's
// z is up, its floor z = 0), and the mean height error. (The ATE alignment cannot judge this:
// on a straight walk it leaves the roll about the path free.)
struct LevelCheck {
  double tiltDeg = 0, dz = 0;
  std::size_t poses = 0;
};

LevelCheck levelledAgainstTruth(const Trajectory& estimate, const Trajectory& truth) {
  LevelCheck out;
  for (const auto& p : estimate.poses()) {
    auto g = truth.at(p.time);
    if (!g) continue;
    const Eigen::Vector3d upEst = p.rotation.conjugate() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d upTrue = g->rotation.conjugate() * Eigen::Vector3d::UnitZ();
    out.tiltDeg += std::acos(std::min(1.0, upEst.dot(upTrue))) * 180.0 / M_PI;
    out.dz += p.translation.z() - g->translation.z();
    ++out.poses;
  }
  if (out.poses > 0) {
    out.tiltDeg /= static_cast<double>(out.poses);
    out.dz /= static_cast<double>(out.poses);
  }
  std::cout << "  levelled frame vs truth: mean tilt " << out.tiltDeg
            << " deg, mean height error " << out.dz << " m over " << out.poses << " poses\n";
  return out;
}

TEST(SlamCorridor, WholeCorridorWithinTheIssueBounds) {
  const std::string dir = test::scratchDir() + "/slam-corridor-60s";
  WalkRun run;
  ASSERT_NO_FATAL_FAILURE(runWalk("corridor-55m", dir, backpackWalk(60.0), run));
  const auto& r = run.result;
  const auto& rep = r.report;
  const auto* truth = &run.truth;
  const auto* ate = &run.ate;
  std::cout << "corridor-55m 60 s: ATE RMSE " << ate->rmse << " m (max " << ate->max << "), "
            << rep.sweepsProcessed << " sweeps, x" << rep.realTimeFactor << " real time, "
            << rep.losses.size() << " losses, IMU " << rep.imuTopic << ", levelled by "
            << rep.levelling << " (tilt " << rep.levelTiltDeg << " deg, sensor "
            << rep.sensorHeight << " m above the floor)\n";
  EXPECT_LE(ate->rmse, 0.05);  // the issue's bound for the 55.79 m corridor
  EXPECT_FALSE(rep.lostTrack);
  EXPECT_EQ(rep.imuTopic, "/imu");

  EXPECT_EQ(rep.levelling, "floor");
  const auto level = levelledAgainstTruth(r.trajectory, *truth);
  ASSERT_GT(level.poses, 500u);
  // 0.34 deg with the floor found as the lowest well-filled height bin; 0.13 deg with it
  // found as the lowest wide horizontal plane.
  EXPECT_LT(level.tiltDeg, 0.3);
  EXPECT_NEAR(level.dz, 0.0, 0.03);

  // Table 6 on the result: the corridor's length and widths.
  measureOnSection(dir, *ate,
                   {"corridor length", "corridor width 1", "corridor width 2", "corridor width 3"});
  fs::remove_all(dir);
}

// The seed-003 lab walked with the backpack for 8 s: the VLP-16 2 m up sees the floor only
// beyond 7.5 m (its lowest laser is 15 deg down), while table tops 0.75 m high fill the view
// nearer. The floor must still be the floor: the sensor 2 m above it, level with the truth.
TEST(SlamCorridor, ShortLabWalkIsLevelledOnTheFloorNotTheTableTops) {
  const std::string dir = test::scratchDir() + "/slam-lab-8s";
  WalkRun run;
  ASSERT_NO_FATAL_FAILURE(runWalk("lab-13m", dir, backpackWalk(8.0), run));
  const auto& rep = run.result.report;
  const auto start = run.truth.at(run.result.trajectory.poses().front().time);
  ASSERT_TRUE(start.ok());
  std::cout << "lab-13m 8 s: levelled by " << rep.levelling << " (tilt " << rep.levelTiltDeg
            << " deg), sensor " << rep.sensorHeight << " m above the floor, truth "
            << start->translation.z() << " m\n";
  EXPECT_EQ(rep.levelling, "floor");
  // The tables' tops are 1.25 m under the sensor: 0.75 m off. Measured on the de-skewed
  // sweeps: 1.9925 m against the truth's 1.9985 (-0.6 cm; -0.45 to -0.76 cm on seeds 2 and 3
  // and with the simulator before 085d6c8; +3.1 cm before the de-skew): within 2 cm.
  EXPECT_NEAR(rep.sensorHeight, start->translation.z(), 0.02);
  const auto level = levelledAgainstTruth(run.result.trajectory, run.truth);
  ASSERT_GT(level.poses, 60u);
  // Measured 0.155 deg and -0.71 cm (0.143-0.158 deg, -0.45 to -0.71 cm on the other five
  // sessions; 0.189 deg, +1.45 cm before the de-skew): within 0.25 deg and 2 cm.
  EXPECT_LT(level.tiltDeg, 0.25);
  EXPECT_NEAR(level.dz, 0.0, 0.02);
  fs::remove_all(dir);
}

// Seed 000's case study 4: 110.19 m with a glass side wall and closed doors every 5 m, where
// the match has no constraint along the corridor for seconds at a time (the degenerate
// stretches hold the walking speed of the last trusted sweeps), into the room and out.
TEST(SlamCorridor, LongGlassCorridorWithinTheIssueBounds) {
  const std::string dir = test::scratchDir() + "/slam-corridor-110m";
  WalkRun run;
  auto walk = backpackWalk(100.0);
  walk.writeReference = true;  // the reflection figures need the reference
  ASSERT_NO_FATAL_FAILURE(runWalk("corridor-110m", dir, walk, run));
  const auto* r = &run.result;
  const auto* ate = &run.ate;
  std::size_t degenerate = 0;
  for (const auto& l : r->report.losses) degenerate += l.reason.rfind("degenerate", 0) == 0;
  std::cout << "corridor-110m: ATE RMSE " << ate->rmse << " m (max " << ate->max << "), "
            << r->report.sweepsProcessed << " sweeps, " << degenerate
            << " degenerate stretches, x" << r->report.realTimeFactor << " real time\n";
  EXPECT_LE(ate->rmse, 0.10);  // the issue's bound: 0.1 % of the path
  EXPECT_GT(degenerate, 0u);   // the glass stretch is degenerate, and said so
  EXPECT_FALSE(r->report.lostTrack);
  measureOnSection(dir, *ate, {"corridor length", "corridor width 1", "corridor width 2",
                               "room length", "room width"});
  // The glass wall's inner face (y = 2.60) keeps its own returns: the pane is a surface.
  // Measured 99.53 % real after the filter (76.18 % raw), completeness 99.01 -> 98.96 %:
  // the issue's 99 % holds with 0.53 points of margin.
  checkReflections("corridor-110m", dir, *ate, r->report, 0.99);
  ResultClouds c;
  ASSERT_NO_FATAL_FAILURE(c = resultClouds(dir, *ate));
  const std::size_t pane = onPlane(c.kept, Eigen::Vector3f::UnitY(), 2.60f);
  std::cout << "  glass face y = 2.60: " << pane << " points kept, "
            << onPlane(c.moved, Eigen::Vector3f::UnitY(), 2.60f) << " moved\n";
  EXPECT_GT(pane, 10000u);
  EXPECT_LT(onPlane(c.moved, Eigen::Vector3f::UnitY(), 2.60f), pane / 20);
  fs::remove_all(dir);
}

// Seed 000's case study 2: the 24.57 x 14.94 m hall with glass walls (partial transmission,
// mirrored ghosts) and four people walking through it, out along the corridor and back with a
// fast U-turn (4 rad/s, beyond the walker's limit: reported, confirmed by the gyro).
TEST(SlamCorridor, GlassHallWithPeopleWithinTheIssueBounds) {
  const std::string dir = test::scratchDir() + "/slam-hall-glass";
  auto s = backpackWalk(40.0);
  s.seed = 2;
  s.writeReference = true;  // the reflection figures need the reference
  WalkRun run;
  ASSERT_NO_FATAL_FAILURE(runWalk("hall-glass", dir, s, run));
  const auto* r = &run.result;
  const auto* ate = &run.ate;
  std::cout << "hall-glass 40 s with people: ATE RMSE " << ate->rmse << " m (max " << ate->max
            << "), " << r->report.losses.size() << " losses"
            << (r->report.lostTrack ? ", LOST TRACK" : "") << '\n';
  EXPECT_LE(ate->rmse, 0.05);
  EXPECT_FALSE(r->report.lostTrack);  // the U-turn is reported, the gyro confirms it
  measureOnSection(dir, *ate, {"hall length", "hall width", "corridor width 2"});
  // Measured 99.05 % real after the filter (79.39 % raw), completeness 99.42 -> 99.41 %,
  // with the people's traces tested against the beams of the sweeps around them (the sweep
  // images; every 4th sweep screens, 99.10 % with every sweep, at twice the filter's time).
  // The bound is the issue's 99 %, 0.05 points under the figure: the simulation and the SLAM
  // are deterministic and the same on every instruction set (isa test), so the figure does
  // not move between machines. The rest (33 k points) lies mostly on the people's paths and
  // behind the panes.
  checkReflections("hall-glass", dir, *ate, r->report, 0.99);
  fs::remove_all(dir);
}

// The simulator's injected losses (sensor covered 3 s, a fast extra turn, a 1.2 s jump):
// with loss detection each is reported near its time and recovered, and the whole walk stays
// within the 5 cm bound; without it, the covered sensor leaves the run lost.
TEST(SlamCorridor, InjectedLossesAreReported) {
  const std::string dir = test::scratchDir() + "/slam-corridor-losses";
  fs::remove_all(dir);
  auto s = backpackWalk(40.0);
  s.loss.kinds = {sim::LossKind::Occlusion, sim::LossKind::Spin, sim::LossKind::Jump};
  auto simulated = sim::simulate("corridor-55m", dir + "/sim", s);
  ASSERT_TRUE(simulated.ok()) << simulated.error().message;
  std::ifstream in(dir + "/sim/losses.json");
  const auto events = nlohmann::json::parse(in).at("events");
  ASSERT_EQ(events.size(), 3u);

  SlamConfig c;
  c.bagPath = dir + "/sim/recording.bag";
  c.lossDetection = true;
  auto r = runSlam(c, dir + "/out");
  ASSERT_TRUE(r.ok()) << r.error().message;
  for (const auto& e : events) {
    const std::string kind = e.at("kind");
    const double from = e.at("offset").get<double>(), to = from + e.at("duration").get<double>();
    const SlamLoss* found = nullptr;
    for (const auto& l : r->report.losses) {  // step 1's entry decides (step 2 follows it)
      if (l.time < from - 0.2 || l.time > to + 0.5) continue;
      if (found == nullptr || (l.step == "coarse" && found->step != "coarse")) found = &l;
    }
    ASSERT_NE(found, nullptr) << kind << " at " << from << " s is not reported";
    std::cout << "  " << kind << " at " << from << " s: reported at " << found->time
              << " s: " << found->reason
              << (found->recovered ? " — recovered" : " — NOT recovered") << '\n';
    EXPECT_TRUE(found->recovered) << kind;
  }
  EXPECT_FALSE(r->report.lostTrack);
  auto truth = readTum(dir + "/sim/trajectory_gt.tum");
  ASSERT_TRUE(truth.ok());
  auto ate = absoluteTrajectoryError(r->trajectory, *truth);
  ASSERT_TRUE(ate.ok()) << ate.error().message;
  std::cout << "  with detection: ATE RMSE " << ate->rmse << " m (max " << ate->max << ")\n";
  EXPECT_LE(ate->rmse, 0.05);

  c.lossDetection = false;
  c.intervals = {{5.0, 20.0}};  // around the covered sensor
  auto off = runSlam(c, dir + "/off");
  ASSERT_TRUE(off.ok()) << off.error().message;
  EXPECT_TRUE(off->report.lostTrack);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace traverse::slam
