// The rover-2d SLAM profile on simulated seed-003 surveys (lab-13m, corridor-37m) with exact
// ground truth: the horizontal scanner's trajectory against trajectory_gt.tum, and seed 003's
// Tables 2-3 dimensions measured on the result (wall lines on sections of cloud.ply at the
// truth's height, or vertical for heights; walls only the horizontal scanner sees on its 2D
// floor plan, floorplan.ply) against truth.json, each within 0.5 %. Plus split-and-merge on a
// synthetic profile and bad input. ROVER_DEBUG=1 prints the candidate lines of every
// dimension; TRAVERSE_KEEP_SCRATCH=1 keeps the SLAM outputs (the scratch folder printed by
// the errors).
#include <gtest/gtest.h>


#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <unistd.h>

#include "SimSessions.hpp"
#include "TestData.hpp"
#include "core/Trajectory.hpp"
#include "io/cloud/CloudFile.hpp"
#include "measure/Distances.hpp"
#include "measure/Section.hpp"
#include "measure/WallLines.hpp"
#include "sim/LossEvents.hpp"
#include "sim/Simulator.hpp"
#include "slam/Evaluation.hpp"
#include "slam/Slam.hpp"
#include "slam/rover/SplitMerge.hpp"

namespace traverse::slam {
namespace {

namespace fs = std::filesystem;

// Wall to wall across a dimension, as a surveyor extends a wall drawn on the plan: each pick
// takes the line (already filtered to face along the dimension) nearest to it whose drawn
// segment ends within `reach` [m] of it (a corner hidden behind furniture), and the distance
// is measured between the infinite lines at the picks.
Result<measure::WallDistance> crossWalls(const std::vector<measure::WallLine>& lines,
                                         const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                         double pick = 0.3, double reach = 1.0) {
  auto choose = [&](const Eigen::Vector2d& p) -> std::optional<std::size_t> {
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (lines[i].segmentDistance(p) > reach || std::abs(lines[i].signedDistance(p)) > pick) {
        continue;
      }
      if (!best || std::abs(lines[i].signedDistance(p)) <
                       std::abs(lines[*best].signedDistance(p))) {
        best = i;
      }
    }
    return best;
  };
  const auto la = choose(a), lb = choose(b);
  if (!la || !lb || *la == *lb) return Error::invalid("no two distinct walls at the picks");
  measure::WallDistance w;
  w.lineA = *la;
  w.lineB = *lb;
  w.footA = lines[*la].project(a);
  w.footB = lines[*lb].project(b);
  w.distance = 0.5 * (std::abs(lines[*lb].signedDistance(w.footA)) +
                      std::abs(lines[*la].signedDistance(w.footB)));
  return w;
}

struct TruthDim {
  std::string name, axis;
  double value = 0, measured = 0;
  Eigen::Vector3d from, to;
};

class RoverSlamTest : public ::testing::Test {
 protected:
  // The simulated sessions are made once per simulator build (SimSessions.hpp); outputs go
  // to this test's scratch folder.
  static void SetUpTestSuite() {
    sessions_ = new std::map<std::string, std::string>;
    for (const char* scene : {"lab-13m", "corridor-37m"}) {
      sim::SimulationSettings s;
      s.rig = "rover-2d";
      s.seed = 3;
      s.writeReference = false;
      (*sessions_)[scene] = test::simulatedSession(scene, s);
    }
    {  // 60 s of the corridor with a 3 s cover, an extra spin and a 1.5 m jump.
      sim::SimulationSettings s;
      s.rig = "rover-2d";
      s.seed = 3;
      s.duration = 60.0;
      s.writeReference = false;
      auto kinds = sim::parseLossKinds("occlusion,spin,jump");
      ASSERT_TRUE(kinds.ok());
      s.loss.kinds = *kinds;
      (*sessions_)["losses"] = test::simulatedSession("corridor-37m", s);
    }
    root_ = new std::string(test::processScratchDir("RoverSlamTest"));
  }
  static void TearDownTestSuite() {
    delete root_;  // the folder goes when the process exits (TestData.hpp)
    delete sessions_;
  }
  static std::string input(const std::string& name) { return sessions_->at(name); }
  static std::vector<TruthDim> truth(const std::string& scene) {
    std::ifstream in(input(scene) + "/truth.json");
    const auto j = nlohmann::json::parse(in);
    std::vector<TruthDim> out;
    for (const auto& d : j["dimensions"]) {
      TruthDim t;
      t.name = d["name"];
      const auto axis = d["axis"].get<std::vector<double>>();
      t.axis = std::abs(axis[2]) > 0.5 ? "z" : (std::abs(axis[0]) > 0.5 ? "x" : "y");
      t.value = d["value"];
      t.measured = d["measured"];
      const auto f = d["from"].get<std::vector<double>>(), e = d["to"].get<std::vector<double>>();
      t.from = {f[0], f[1], f[2]};
      t.to = {e[0], e[1], e[2]};
      out.push_back(t);
    }
    return out;
  }

  struct Run {
    SlamResult result;
    AteResult ate;
    PointCloud cloud, plan;  // cloud.ply, floorplan.ply
    Eigen::Isometry3d world_from_map = Eigen::Isometry3d::Identity();
  };
  static Run run(const std::string& scene) {
    SlamConfig c;
    c.processName = scene;
    c.profile = "rover-2d";
    c.bagPath = input(scene) + "/recording.bag";
    c.lossDetection = true;
    Run r;
    auto res = runSlam(c, *root_ + "/" + scene);
    EXPECT_TRUE(res.ok()) << (res ? "" : res.error().message);
    if (!res) return r;
    r.result = std::move(*res);
    auto gt = readTum(input(scene) + "/trajectory_gt.tum");
    EXPECT_TRUE(gt.ok());
    auto ate = absoluteTrajectoryError(r.result.trajectory, *gt);
    EXPECT_TRUE(ate.ok());
    if (ate) r.ate = *ate;
    if (auto first = gt->at(r.result.trajectory[0].time)) {
      const Eigen::Matrix3d R = first->rotation.toRotationMatrix();
      r.world_from_map.translate(first->translation);
      r.world_from_map.rotate(Eigen::AngleAxisd(std::atan2(R(1, 0), R(0, 0)),
                                                Eigen::Vector3d::UnitZ()));
    }
    auto odo = absoluteTrajectoryError(r.result.coarse, *gt);
    auto cloud = readCloudFile(*root_ + "/" + scene + "/cloud.ply");
    EXPECT_TRUE(cloud.ok());
    if (cloud) r.cloud = std::move(*cloud);
    auto plan = readCloudFile(*root_ + "/" + scene + "/floorplan.ply");
    EXPECT_TRUE(plan.ok());
    if (plan) r.plan = std::move(*plan);
    const auto& rep = r.result.report;
    std::cout << scene << ": " << rep.sweepsProcessed << " horizontal scans, ATE RMSE "
              << r.ate.rmse << " m (max " << r.ate.max << "), odometry alone "
              << (odo ? odo->rmse : -1) << " m; " << rep.sweepsPerSecond << " scans/s, x"
              << rep.realTimeFactor << " real time; ICP rmse " << rep.meanRmse
              << " m, fitness " << rep.meanFitness << "; cloud " << r.cloud.size()
              << " points\n";
    return r;
  }

  // Every truth dimension measured on the cloud; returns name -> measured [m] (absent when
  // it could not be measured). Picks are the truth's ends moved into the map frame.
  static std::map<std::string, double> measure(const Run& r, const std::vector<TruthDim>& dims) {
    std::map<std::string, double> out;
    // The map frame is the horizontal scanner at the first scan: the truth's pose there,
    // levelled (the 2D SLAM's map is level; a straight path leaves the ATE alignment's roll
    // about the path free, so it is not used to place picks).
    const Eigen::Isometry3d T = r.world_from_map.inverse();
    measure::WallLineSettings ws;
    ws.tolerance = 0.04;
    ws.neighbourRadius = 0.2;
    ws.maxGap = 0.3;
    ws.minLength = 0.25;
    ws.mergeOffset = 0.05;
    ws.mergeGap = 0.3;
    for (const auto& d : dims) {
      const Eigen::Vector3d a = T * d.from, b = T * d.to;
      double got = -1;
      std::string how;
      if (d.axis == "z") {
        measure::VerticalSectionSettings vs;
        const Eigen::Vector2d c = a.head<2>();
        vs.polyline = {c - Eigen::Vector2d(0, 1.0), c + Eigen::Vector2d(0, 1.0)};
        vs.halfWidth = 0.06;
        auto s = measure::verticalSection(r.cloud, vs);
        if (!s) continue;
        auto lines = measure::extractWallLines(s->points, ws);
        if (!lines) continue;
        auto w = measure::wallToWall(*lines, {1.0, a.z()}, {1.0, b.z()}, 0.3);
        if (w) got = w->distance, how = "vertical section";
      } else {
        // At the truth's height; x-facing walls are only seen by the horizontal scanner, so
        // its 2D floor plan (floorplan.ply, z = 0) is tried next.
        for (double z : {a.z(), 0.0}) {
          auto s = measure::horizontalSection(z == 0.0 ? r.plan : r.cloud, {z, 0.1});
          if (!s) continue;
          // The plan's bands are a few centimetres wide: tighter lines, smaller seeds (a
          // pillar's 0.4 m face between two walls).
          measure::WallLineSettings wp = ws;
          if (z == 0.0) wp.tolerance = 0.03, wp.neighbourRadius = 0.08, wp.mergeOffset = 0.03;
          auto all = measure::extractWallLines(s->points, wp);
          if (!all) continue;
          // A surveyor picks the walls facing along the dimension: lines across its axis.
          const Eigen::Vector2d axis = (b - a).head<2>().normalized();
          auto lines = std::make_optional<std::vector<measure::WallLine>>();
          for (const auto& l : *all) {
            if (std::abs(l.normal.dot(axis)) > 0.95) lines->push_back(l);
          }
          auto w = crossWalls(*lines, a.head<2>(), b.head<2>());
          if (std::getenv("ROVER_DEBUG")) {
            std::cout << "  " << d.name << " at z " << z << ":\n";
            for (const auto& l : *all) {
              const double da = std::abs(l.signedDistance(a.head<2>()));
              const double db = std::abs(l.signedDistance(b.head<2>()));
              if (std::min(da, db) > 1.0) continue;
              std::cout << "    z " << z << " line " << l.from.transpose() << " -> "
                        << l.to.transpose() << " n " << l.pointCount << " spread "
                        << l.spread << " da " << da << " db " << db << " sega "
                        << l.segmentDistance(a.head<2>()) << " segb "
                        << l.segmentDistance(b.head<2>()) << "\n";
            }
          }
          if (w && z == 0.0) {
            // On the plan, between the two walls' fitted lines along the dimension, each where
            // it was seen (its centroid): a plan's faces are short or end behind furniture
            // (the left wall length runs from a wall corner hidden behind the bookshelf to
            // the window pillar's 0.44 m face, seen only obliquely from 2-4 m), and their
            // lines' directions, off by 2-5 deg, extrapolated to picks 5 cm from the corner
            // moved them by about a centimetre each, always shortening it: on six sessions
            // (seeds 3-5, the simulator before and after 085d6c8) 4.175-4.195 m at the picks
            // (0.13-0.59 %) while the plan's own faces give 4.194-4.205 m (weighted means);
            // between the centroids 4.196-4.212 m (0.07-0.27 %). Length is within 0.02-0.33 %
            // either way. The sections' long walls keep the picks (their centroids lie metres
            // from them).
            got = std::abs(axis.dot((*lines)[w->lineB].centroid - (*lines)[w->lineA].centroid));
            how = "2D floor plan";
            break;
          }
          if (w) {
            got = w->distance;
            how = "section at the truth height";
            break;
          }
        }
      }
      if (got < 0) {
        std::cout << "  " << d.name << ": not measurable on the cloud (truth " << d.measured
                  << " m)\n";
        continue;
      }
      out[d.name] = got;
      std::cout << "  " << d.name << ": " << got << " m on the " << how << ", truth "
                << d.measured << " m, error " << 100.0 * std::abs(got - d.measured) / d.measured
                << " %\n";
    }
    return out;
  }

  static std::string* root_;
  static std::map<std::string, std::string>* sessions_;
};

std::string* RoverSlamTest::root_ = nullptr;
std::map<std::string, std::string>* RoverSlamTest::sessions_ = nullptr;

TEST_F(RoverSlamTest, LabTrajectoryAndTable2Dimensions) {
  const auto r = run("lab-13m");
  // 1.43 cm (3.48 cm while the loop closure took a pillar's far face for its near one).
  EXPECT_LE(r.ate.rmse, 0.03);
  EXPECT_TRUE(r.result.report.losses.empty());  // the detector does not cry wolf
  const auto dims = truth("lab-13m");
  const auto got = measure(r, dims);
  for (const auto& d : dims) {
    if (!got.count(d.name)) continue;
    EXPECT_LE(std::abs(got.at(d.name) - d.measured), 0.005 * d.measured) << d.name;
  }
  // The survey drives out along y = 3.0 and back along y = 1.4, between the free pillars and
  // the wall y = 0, so "pillar displacement" (wall y = 0 to the pillar's face y = 1.8, which
  // looks away from the outward leg) is seen; the return leg is matched against the outward
  // leg's map by the loop-closing pass. The left wall length ends at the window pillar's
  // 0.4 m face, seen only by the horizontal scanner: measured on the 2D floor plan.
  for (const char* name :
       {"length", "width", "height", "left wall length", "pillar displacement"}) {
    EXPECT_EQ(got.count(name), 1u) << name << " could not be measured";
  }
  // Heading against the truth along the whole loop (without loop closure: 2.9 deg at the end).
  // Measured 0.98 deg, at the lab's far end where the out and back legs overlap least (0.87-
  // 1.06 with other loop settings; 0.44-0.81 on seeds 4 and 5 and with the simulator before
  // 085d6c8): bounded at 1.25 deg, 0.27 deg above it.
  auto gt = readTum(input("lab-13m") + "/trajectory_gt.tum");
  ASSERT_TRUE(gt.ok());
  const double yaw0 = std::atan2(r.world_from_map.linear()(1, 0), r.world_from_map.linear()(0, 0));
  double worstYaw = 0;
  for (const auto& p : r.result.trajectory.poses()) {
    const auto truthPose = gt->at(p.time);
    if (!truthPose) continue;
    const Eigen::Matrix3d R = truthPose->rotation.toRotationMatrix();
    const Eigen::Matrix3d E = p.rotation.toRotationMatrix();
    const double d = yaw0 + std::atan2(E(1, 0), E(0, 0)) - std::atan2(R(1, 0), R(0, 0));
    worstYaw = std::max(worstYaw, std::abs(std::atan2(std::sin(d), std::cos(d))));
  }
  std::cout << "  largest heading error " << worstYaw * 180 / M_PI << " deg\n";
  EXPECT_LE(worstYaw, 1.25 * M_PI / 180);
  std::ifstream reportFile(*root_ + "/lab-13m/report.json");
  const auto loops = nlohmann::json::parse(reportFile)["rover"]["loops"];
  std::cout << "  loops: " << loops.dump() << "\n";
  EXPECT_GT(loops["links"].get<int>(), 50);  // the return leg re-matched on the outward one
}

TEST_F(RoverSlamTest, CorridorTrajectoryAndTable3Dimensions) {
  const auto r = run("corridor-37m");
  EXPECT_LE(r.ate.rmse, 0.06);
  EXPECT_TRUE(r.result.report.losses.empty());
  const auto dims = truth("corridor-37m");
  const auto got = measure(r, dims);
  // "length" joins the two end walls, seen only by the horizontal scanner: the start wall
  // from 0.8-6 m behind the rover (a 25 cm band in cloud.ply's scan plane at the A1's 1 %
  // noise, a few cm on the floor plan).
  for (const char* name : {"length", "width", "height", "width after the turn"}) {
    EXPECT_EQ(got.count(name), 1u) << name << " could not be measured";
  }
  for (const auto& d : dims) {
    if (!got.count(d.name)) continue;
    EXPECT_LE(std::abs(got.at(d.name) - d.measured), 0.005 * d.measured) << d.name;
  }
}

// Every injected loss is reported near its time; with detection each is recovered and the
// corridor's ATE bound holds; without it the report says the run lost track.
TEST_F(RoverSlamTest, InjectedLossesAreReportedAndRecovered) {
  std::ifstream in(input("losses") + "/losses.json");
  const auto events = nlohmann::json::parse(in)["events"];
  ASSERT_EQ(events.size(), 3u);
  auto gt = readTum(input("losses") + "/trajectory_gt.tum");
  ASSERT_TRUE(gt.ok());
  for (bool detection : {true, false}) {
    SlamConfig c;
    c.profile = "rover-2d";
    c.lossDetection = detection;
    c.bagPath = input("losses") + "/recording.bag";
    auto r = runSlam(c, *root_ + (detection ? "/losses-on" : "/losses-off"));
    ASSERT_TRUE(r.ok()) << r.error().message;
    const auto& rep = r->report;
    auto ate = absoluteTrajectoryError(r->trajectory, *gt);
    ASSERT_TRUE(ate.ok());
    std::cout << "loss detection " << (detection ? "on" : "off") << ": ATE RMSE " << ate->rmse
              << " m (max " << ate->max << "), lost track " << rep.lostTrack << "\n";
    for (const auto& l : rep.losses) {
      std::cout << "  " << l.time << " s (" << l.duration << " s): " << l.reason
                << (l.recovered ? ", recovered" : ", not recovered") << "\n";
    }
    for (const auto& e : events) {
      const double from = e["time"].get<double>(), to = from + e["duration"].get<double>();
      const SlamLoss* found = nullptr;
      for (const auto& l : rep.losses) {
        if (l.stamp >= from - 0.5 && l.stamp <= to + 1.0) found = &l;
      }
      ASSERT_NE(found, nullptr) << e["kind"] << " at " << e["offset"] << " s not reported";
      EXPECT_EQ(found->recovered, detection) << e["kind"];
    }
    EXPECT_EQ(rep.lostTrack, !detection);
    if (detection) {
      EXPECT_LE(ate->rmse, 0.06);  // the corridor's bound without losses
      EXPECT_LE(rep.losses.size(), 4u);  // no false alarms beyond the three
    } else {
      EXPECT_GT(ate->rmse, 0.2);  // the cover's returns were matched and mapped
    }
  }
}

TEST_F(RoverSlamTest, OutputsHoldThePoseTreeAndTheRoverReport) {
  const auto r = run("lab-13m");
  const std::string out = *root_ + "/lab-13m";
  std::ifstream treeFile(out + "/posetree.json");
  const auto tree = nlohmann::json::parse(treeFile);
  std::size_t next = 0;
  for (const auto& k : tree["keyframes"]) {
    EXPECT_EQ(k["points"]["first"].get<std::size_t>(), next);
    next += k["points"]["count"].get<std::size_t>();
  }
  EXPECT_EQ(next, r.cloud.size());
  EXPECT_GE(tree["keyframes"].size(), 10u);  // ~1 m apart on an 11.4 m drive
  std::ifstream reportFile(out + "/report.json");
  const auto rep = nlohmann::json::parse(reportFile);
  EXPECT_EQ(rep["profile"], "rover-2d");
  EXPECT_EQ(rep["rover"]["verticalTopic"], "/scan_vertical");
  EXPECT_GT(rep["rover"]["points"]["densified"].get<double>(),
            2.0 * rep["rover"]["points"]["measured"].get<double>());
  // The simulated bag carries its extrinsics on /tf_static (rig.json beside it agrees): the
  // report says where they came from and what they are (0.10 m is also the build default, so
  // the translation alone would not show that anything was read).
  const auto& ex = rep["rover"]["extrinsics"];
  EXPECT_EQ(ex["source"], "/tf_static in the bag");
  EXPECT_EQ(ex["horizontalFrame"], "laser_horizontal");
  EXPECT_EQ(ex["verticalFrame"], "laser_vertical");
  EXPECT_TRUE(ex["warnings"].empty()) << ex.dump();
  const Eigen::Isometry3d T_h_v = sim::roverVerticalExtrinsics();
  const auto t = ex["horizontalFromVertical"]["translation"].get<std::vector<double>>();
  const auto q = ex["horizontalFromVertical"]["quaternion"].get<std::vector<double>>();
  ASSERT_EQ(t.size(), 3u);
  ASSERT_EQ(q.size(), 4u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(t[i], T_h_v.translation()[i], 1e-9) << i;
  const Eigen::Quaterniond qr(q[3], q[0], q[1], q[2]);
  EXPECT_LT(qr.angularDistance(Eigen::Quaterniond(T_h_v.linear())), 1e-9);
  auto tum = readTum(out + "/trajectory.tum");
  ASSERT_TRUE(tum.ok());
  EXPECT_EQ(tum->size(), r.result.report.sweepsProcessed);
}

TEST_F(RoverSlamTest, WrongRecordingIsAOneSentenceError) {
  // One sentence: a single line, no second sentence after a full stop, naming the file and
  // what is wrong with it.
  auto expectOneSentence = [](const Result<SlamResult>& r, const std::string& file,
                              const std::string& problem) {
    ASSERT_FALSE(r.ok());
    const std::string& m = r.error().message;
    std::cout << "error: " << m << "\n";
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    for (std::size_t at = m.find(". "); at != std::string::npos; at = m.find(". ", at + 1)) {
      EXPECT_FALSE(at + 2 < m.size() && m[at + 2] >= 'A' && m[at + 2] <= 'Z')
          << "a second sentence: " << m;
    }
    EXPECT_NE(m.find(file), std::string::npos) << m;
    EXPECT_NE(m.find(problem), std::string::npos) << m;
  };
  SlamConfig c;
  c.profile = "rover-2d";
  c.bagPath = *root_ + "/missing.bag";
  expectOneSentence(runSlam(c, *root_ + "/missing-out"), "missing.bag", "cannot open");
  // Not a bag at all: the truth file.
  c.bagPath = input("lab-13m") + "/truth.json";
  expectOneSentence(runSlam(c, *root_ + "/foreign-out"), "truth.json", "is not a ROS bag");
  // A bag without LaserScans: a backpack recording (PointCloud2 and Imu).
  sim::SimulationSettings backpack;
  backpack.rig = "backpack-vlp16";
  backpack.duration = 2.0;
  backpack.cameras.enabled = false;
  backpack.writeReference = false;
  c.bagPath = test::simulatedSession("lab-13m", backpack) + "/recording.bag";
  expectOneSentence(runSlam(c, *root_ + "/backpack-out"), "recording.bag", "LaserScan");
}

TEST(RoverSplitMerge, CornerProfileGivesTwoLinesAndQuarterDegreeInserts) {
  // A 1-degree scanner 2 m from the corner of two walls (x = 2 and y = 1.5), noise free.
  std::vector<Eigen::Vector2d> pts;
  for (int deg = -30; deg <= 80; ++deg) {
    const double a = deg * M_PI / 180.0;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    const double rx = d.x() > 1e-9 ? 2.0 / d.x() : 1e9, ry = d.y() > 1e-9 ? 1.5 / d.y() : 1e9;
    pts.push_back(d * std::min(rx, ry));
  }
  const auto segs = rover::splitAndMerge(pts);
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_NEAR(std::abs(segs[0].direction.y()), 1.0, 1e-6);  // x = 2 wall first
  EXPECT_NEAR(segs[0].centroid.x(), 2.0, 1e-6);
  EXPECT_NEAR(std::abs(segs[1].direction.x()), 1.0, 1e-6);
  EXPECT_NEAR(segs[1].centroid.y(), 1.5, 1e-6);
  const auto dense = rover::densify(pts, segs, 3);
  std::size_t inserted = 0;
  for (const auto& d : dense) {
    if (!d.inserted) continue;
    ++inserted;
    const bool onWall =
        std::abs(d.position.x() - 2.0) < 1e-6 || std::abs(d.position.y() - 1.5) < 1e-6;
    EXPECT_TRUE(onWall) << d.position.transpose();
  }
  const std::size_t pairs = (segs[0].last - segs[0].first) + (segs[1].last - segs[1].first);
  EXPECT_EQ(inserted, 3 * pairs);  // none across the corner
}

}  // namespace
}  // namespace traverse::slam
