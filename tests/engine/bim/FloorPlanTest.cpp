// Floor plans through the whole chain, as an operator gets them: a simulated backpack walk
// (SimSessions), the SLAM post-process, then bim::extractFloorPlan on the SLAM result's
// cloud.ply with its posetree.json viewpoints (never the reference cloud). The plan is moved
// into the truth frame by the trajectory's alignment and scored against the scene JSON
// (walls, doors, windows) and truth.json's named dimensions.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "bim/FloorPlan.hpp"
#include "bim/PlanJson.hpp"
#include "core/AtomicFile.hpp"
#include "io/cloud/CloudFile.hpp"
#include "MeshChecks.hpp"
#include "ModelChecks.hpp"
#include "PlanTruth.hpp"
#include "SimSessions.hpp"
#include "TestData.hpp"
#include "slam/Evaluation.hpp"
#include "slam/Slam.hpp"

namespace traverse::bim {
namespace {

struct RoomTruth {
  std::string name;
  Eigen::Vector2d at;  // a point inside it (truth frame)
  double area;         // [m2] between the walls' faces, from the scene's dimensions
};

struct Outcome {
  FloorPlan plan;  // in the truth frame
  sim::Scene scene;
  nlohmann::json truth;
};

// Simulates `scene` with the backpack (seed 1, the whole path), runs the SLAM with loss
// detection into the test's scratch folder and extracts the plan.
void planThroughSlam(const std::string& scene, Outcome& out) {
  sim::SimulationSettings s;
  s.seed = 1;
  s.rig = "backpack-vlp16";
  s.writeReference = false;
  s.cameras.enabled = false;
  const std::string session = test::simulatedSession(scene, s);
  const std::string dir = test::scratchDir() + "/slam";
  std::filesystem::remove_all(dir);
  slam::SlamConfig c;
  c.bagPath = session + "/recording.bag";
  c.lossDetection = true;
  auto r = slam::runSlam(c, dir);
  ASSERT_TRUE(r.ok()) << r.error().message;
  auto truthTrajectory = readTum(session + "/trajectory_gt.tum");
  ASSERT_TRUE(truthTrajectory.ok());
  auto ate = slam::absoluteTrajectoryError(r->trajectory, *truthTrajectory);
  ASSERT_TRUE(ate.ok()) << ate.error().message;
  std::cout << scene << ": SLAM ATE " << ate->rmse << " m\n";
  auto cloud = readCloudFile(dir + "/cloud.ply");
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  auto viewpoints = viewpointsOf(*cloud, dir + "/posetree.json");
  ASSERT_TRUE(viewpoints.ok()) << viewpoints.error().message;
  auto plan = extractFloorPlan(*cloud, *viewpoints);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  // Kept beside the SLAM result for a look (and the IFC tests' inputs).
  ASSERT_TRUE(writeFileAtomically(dir + "/plan.json", planToJson(*plan)).ok());
  // Its IFC: our check passes, web-ifc cuts every opening (ModelChecks.hpp).
  ASSERT_NO_FATAL_FAILURE(test::checkModel(*plan, scene));
  // Its meshes: one closed solid per element with the plan's volumes (MeshChecks.hpp).
  ASSERT_NO_FATAL_FAILURE(test::checkMeshes(*plan, scene));
  out.plan = test::planInFrame(*plan, ate->T_truth_estimate);
  auto loaded = sim::loadScene(scene);
  ASSERT_TRUE(loaded.ok());
  out.scene = *loaded;
  std::ifstream in(session + "/truth.json");
  out.truth = nlohmann::json::parse(in);
}

// Every named dimension of truth.json measured on the plan, within `share` of the truth.
void checkDimensions(const Outcome& o, double share) {
  for (const auto& d : o.scene.truth) {
    double measured = 0;
    for (const auto& t : o.truth.at("dimensions")) {
      if (t.at("name") == d.name) measured = t.at("measured").get<double>();
    }
    double got = 0;
    if (std::abs(d.axis.z()) > 0.9) {
      got = test::clearHeight(o.plan, d.at);
    } else {
      got = test::planDimension(o.plan, d.at, d.height, d.axis.head<2>());
    }
    std::cout << "  " << d.name << ": " << got << " m on the plan, truth " << measured << " m ("
              << 100.0 * (got - measured) / measured << " %)\n";
    // An entrance's width is an opening's: the openings' 3 cm bound (0.5 % of 1.72 m would
    // be 8.6 mm; measured 12.7 mm on corridor-55m's first entrance).
    const bool opening = d.name.rfind("entrance", 0) == 0;
    EXPECT_NEAR(got, measured, opening ? 0.03 : share * measured) << d.name;
  }
}

void checkRooms(const Outcome& o, const std::vector<RoomTruth>& rooms, double share) {
  for (const auto& r : o.plan.rooms) {
    std::cout << "  plan " << r.name << ": " << r.area << " m2, perimeter " << r.perimeter
              << " m, " << r.polygon.size() << " corners\n";
  }
  for (const auto& t : rooms) {
    const Room* r = test::roomAt(o.plan, t.at);
    if (r == nullptr) {
      ADD_FAILURE() << t.name << " not found";
      continue;
    }
    std::cout << "  " << t.name << ": " << r->area << " m2, truth " << t.area << " m2 ("
              << 100.0 * (r->area - t.area) / t.area << " %)\n";
    EXPECT_NEAR(r->area, t.area, share * t.area) << t.name;
  }
}

// Every opening of the scene found with its width, height and sill within `tol`, of its kind,
// and no opening the scene lacks; both-face walls' thickness within 2 cm.
void checkOpenings(const Outcome& o, double tol) {
  const auto score = test::scorePlan(o.plan, o.scene);
  std::size_t found = 0;
  for (const auto& s : score.openings) {
    found += s.found;
    std::cout << "  " << s.what << (s.flush ? " (flush)" : "") << ": ";
    if (!s.found) {
      std::cout << "not found\n";
    } else {
      std::cout << "width " << s.dWidth << ", height " << s.dHeight << ", sill " << s.dSill
                << (s.kindMatches ? "" : " (other kind)") << '\n';
    }
  }
  for (const auto& f : score.falseWhat) std::cout << "  false opening: " << f << '\n';
  std::cout << "  " << found << " of " << score.openings.size() << " openings found, "
            << score.falseOpenings << " false; " << score.measuredWalls
            << " walls with both faces, worst thickness error " << score.worstThickness << " m\n";
  for (const auto& s : score.openings) {
    // Flush doors (a leaf 1 cm behind the face seen, no ray ends behind it) are found by
    // their leaf's depth: the worst measured 2.3 cm narrow (corridor-37m), within the 3 cm.
    EXPECT_TRUE(s.found) << s.what;
    if (!s.found) continue;
    EXPECT_TRUE(s.kindMatches) << s.what;
    EXPECT_LE(std::abs(s.dWidth), tol) << s.what;
    EXPECT_LE(std::abs(s.dHeight), tol) << s.what;
    EXPECT_LE(std::abs(s.dSill), tol) << s.what;
  }
  EXPECT_EQ(score.falseOpenings, 0u);
  // The 2 cm (measured: 3.5 mm on corridor-55m's 0.49 m wall; 1.9 cm when the
  // thickness was taken at the origin instead of along the faces' overlap).
  EXPECT_LE(score.worstThickness, 0.02);
}

TEST(FloorPlanThroughSlam, Lab13m) {
  Outcome o;
  ASSERT_NO_FATAL_FAILURE(planThroughSlam("lab-13m", o));
  checkDimensions(o, 0.005);
  checkRooms(o, {{"lab", {6.5, 2.75}, 13.0 * 5.5}}, 0.01);
  checkOpenings(o, 0.03);
  EXPECT_EQ(o.plan.columns.size(), 4u);
}

// corridor-37m (seed 003 Table 3): an L-shaped corridor whose south wall opens on a
// courtyard through two entrances the storey's height (the wall's pieces either side are one
// wall with two passages), its end walls seen mostly from far down the corridor (their cells
// are rougher than the side walls': segment takes them after the smooth ones). The room: 37 x
// 2.4 m and the turn's 2.4 x 8.0 m between the faces.
TEST(FloorPlanThroughSlam, Corridor37m) {
  Outcome o;
  ASSERT_NO_FATAL_FAILURE(planThroughSlam("corridor-37m", o));
  checkDimensions(o, 0.005);
  checkRooms(o, {{"corridor", {18.0, 1.2}, 37.0 * 2.4 + 2.4 * 8.0}}, 0.01);
  checkOpenings(o, 0.03);
  EXPECT_EQ(o.plan.columns.size(), 4u);
}

// construction-site (seed 003 Table 4): one 18 x 12 m hall with columns, material stacks, a
// scaffold and an unfinished wall 1.4 m high (a low wall: its clear height is a named
// dimension); its openings in the 0.3 m outer walls look onto nothing (no ground or wall
// behind them within range): found where the face has no point though viewpoints saw the
// place unblocked.
TEST(FloorPlanThroughSlam, ConstructionSite) {
  Outcome o;
  ASSERT_NO_FATAL_FAILURE(planThroughSlam("construction-site", o));
  checkDimensions(o, 0.005);
  checkRooms(o, {{"hall", {9.0, 6.0}, 18.0 * 12.0}}, 0.01);
  checkOpenings(o, 0.03);
  EXPECT_EQ(o.plan.columns.size(), 4u);
}

// flat-4-rooms is not here yet: the backpack SLAM loses track in its small rooms, and its
// own rig's (static-pantilt) cloud sees no floor; see docs/floorplan.md, Not yet.

TEST(FloorPlanThroughSlam, Corridor55m) {
  Outcome o;
  ASSERT_NO_FATAL_FAILURE(planThroughSlam("corridor-55m", o));
  checkDimensions(o, 0.005);
  checkRooms(o,
             {{"corridor", {30.0, 2.0}, 18.5 * 4.35 + 18.5 * 4.06 + 18.79 * 4.53},
              {"room 1", {9.0, 8.0}, 10.0 * 6.0},
              {"room 2", {28.0, 8.0}, 12.22 * 6.0}},
             0.01);
  checkOpenings(o, 0.03);
}

}  // namespace
}  // namespace traverse::bim
