// Plan edits (bim/PlanEdit.hpp) on the simulated lab-13m as drawn (ScenePlans.hpp: four
// 0.2 m walls around a 13.0 x 5.5 m room, a 1.0 m door in the south wall at 11.7 m, three
// 1.5 m windows in the north wall), every outcome a number known from the scene; refused
// edits leave the plan's plan.json text identical.
#include <gtest/gtest.h>

#include <limits>

#include "ScenePlans.hpp"
#include "bim/PlanEdit.hpp"
#include "bim/PlanJson.hpp"
#include "bim/PlanModel.hpp"
#include "bim/PlanSvg.hpp"
#include "mesh/TriangleMesh.hpp"
#include "mesh/Watertight.hpp"

namespace traverse::bim {
namespace {

constexpr std::size_t kSouth = 0, kNorth = 1, kWest = 2, kEast = 3;

double wallVolume(const FloorPlan& plan, std::size_t i) {
  const Wall& w = plan.walls[i];
  return mesh::signedVolume(wallSolid(w, plan.storeys.front().floor, w.thickness));
}

// The edit is refused with one sentence and the plan stays byte for byte what it was.
template <class Edit>
void expectRefused(FloorPlan& plan, Edit edit, const std::string& says) {
  const std::string before = planToJson(plan);
  const Status s = edit(plan);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find(says), std::string::npos) << s.error().message;
  EXPECT_EQ(s.error().message.find('\n'), std::string::npos);
  EXPECT_EQ(planToJson(plan), before);
}

TEST(PlanEdit, LabIsTheSceneAsDrawn) {
  const FloorPlan plan = test::seedPlan("lab-13m");
  ASSERT_EQ(plan.walls.size(), 4u);
  EXPECT_NEAR(plan.walls[kSouth].length(), 13.4, 1e-12);
  ASSERT_EQ(plan.walls[kNorth].openings.size(), 3u);
  ASSERT_EQ(plan.rooms.size(), 1u);
  EXPECT_NEAR(plan.rooms[0].area, 71.5, 1e-12);
}

TEST(PlanEdit, ThickerWallHasItsVolumeAndPushesTheRoomFace) {
  FloorPlan plan = test::seedPlan("lab-13m");
  // The south wall: 13.4 x 2.3 m less the 1.0 x 2.1 m door.
  const double face = 13.4 * 2.3 - 1.0 * 2.1;
  EXPECT_NEAR(wallVolume(plan, kSouth), face * 0.2, 1e-9);
  const auto svgBefore = planToSvg(plan);
  ASSERT_TRUE(svgBefore.ok());
  plan.walls[kSouth].thicknessAssumed = true;
  ASSERT_TRUE(setWallThickness(plan, kSouth, 0.25).ok());
  EXPECT_DOUBLE_EQ(plan.walls[kSouth].thickness, 0.25);
  EXPECT_FALSE(plan.walls[kSouth].thicknessAssumed);
  EXPECT_NEAR(wallVolume(plan, kSouth), face * 0.25, 1e-9);
  // Its inner face moved 2.5 cm into the room: 13.0 x 5.475 m.
  EXPECT_NEAR(plan.rooms[0].area, 13.0 * 5.475, 1e-9);
  EXPECT_NEAR(plan.rooms[0].perimeter, 2 * (13.0 + 5.475), 1e-9);
  const auto svgAfter = planToSvg(plan);
  ASSERT_TRUE(svgAfter.ok());
  EXPECT_NE(*svgAfter, *svgBefore);
  EXPECT_NE(svgBefore->find("Lab 71.50 m²"), std::string::npos);
  EXPECT_EQ(svgAfter->find("Lab 71.50 m²"), std::string::npos);  // 71.175 m2 now
  expectRefused(
      plan, [](FloorPlan& p) { return setWallThickness(p, kSouth, 0.0); }, "thickness");
  expectRefused(
      plan, [](FloorPlan& p) { return setWallThickness(p, kSouth, -0.1); }, "thickness");
  expectRefused(
      plan, [](FloorPlan& p) { return setWallThickness(p, 9, 0.3); }, "no wall 10");
}

TEST(PlanEdit, SplitGivesTwoWallsOfTheLengthWithTheirOpenings) {
  FloorPlan plan = test::seedPlan("lab-13m");
  const Wall north = plan.walls[kNorth];
  ASSERT_TRUE(splitWall(plan, kNorth, 4.0).ok());
  ASSERT_EQ(plan.walls.size(), 5u);
  const Wall &a = plan.walls[kNorth], &b = plan.walls[kNorth + 1];
  EXPECT_NEAR(a.length(), 4.0, 1e-12);
  EXPECT_NEAR(b.length(), 9.4, 1e-12);
  EXPECT_NEAR(a.length() + b.length(), north.length(), 1e-12);
  EXPECT_TRUE(a.end.isApprox(b.start));
  ASSERT_EQ(a.openings.size(), 1u);
  ASSERT_EQ(b.openings.size(), 2u);
  EXPECT_NEAR(a.openings[0].offset, 1.2, 1e-12);
  EXPECT_NEAR(b.openings[0].offset, 5.7 - 4.0, 1e-12);  // the same place in the world
  EXPECT_NEAR(b.openings[1].offset, 10.2 - 4.0, 1e-12);
  // The rest shifted by one; the two parts' volumes are the wall's.
  const FloorPlan whole = test::seedPlan("lab-13m");
  EXPECT_EQ(plan.walls[kWest + 1].start, whole.walls[kWest].start);
  EXPECT_NEAR(wallVolume(plan, kNorth) + wallVolume(plan, kNorth + 1), wallVolume(whole, kNorth),
              1e-9);
  expectRefused(
      plan, [](FloorPlan& p) { return splitWall(p, kNorth + 1, 2.0); }, "lies in the window");
  expectRefused(
      plan, [](FloorPlan& p) { return splitWall(p, kNorth, 0.005); }, "inside the wall");
  expectRefused(
      plan, [](FloorPlan& p) { return splitWall(p, kNorth, 4.5); }, "inside the wall");
}

TEST(PlanEdit, MovedWallTakesTheRoomFaceAcrossOnly) {
  FloorPlan plan = test::seedPlan("lab-13m");
  ASSERT_TRUE(moveWall(plan, kEast, {0.5, 0.0}).ok());
  EXPECT_NEAR(plan.walls[kEast].start.x(), 13.6, 1e-12);
  EXPECT_NEAR(plan.rooms[0].area, 13.5 * 5.5, 1e-9);
  EXPECT_NEAR(plan.rooms[0].perimeter, 2 * (13.5 + 5.5), 1e-9);
  // Along the wall: the room is unchanged.
  ASSERT_TRUE(moveWall(plan, kEast, {0.0, 0.3}).ok());
  EXPECT_NEAR(plan.rooms[0].area, 13.5 * 5.5, 1e-9);
  EXPECT_NEAR(plan.walls[kEast].end.y(), 6.0, 1e-12);
  expectRefused(
      plan,
      [](FloorPlan& p) {
        return moveWall(p, 7, {1.0, 0.0});
      },
      "no wall 8");
  expectRefused(
      plan,
      [](FloorPlan& p) {
        return moveWall(p, 0, {std::numeric_limits<double>::infinity(), 0.0});
      },
      "finite");
}

// Two walls joined at a corner (as extractFloorPlan joins them): the joined end follows and
// the other wall's window keeps its place; a move that would push it out is refused.
TEST(PlanEdit, JoinedWallsFollowAndKeepTheirOpeningsInPlace) {
  FloorPlan plan = test::seedPlan("lab-13m");
  plan.walls.resize(2);
  plan.walls[0].start = {0, 0}, plan.walls[0].end = {4, 0}, plan.walls[0].openings.clear();
  plan.walls[1].start = {0, 0}, plan.walls[1].end = {0, 5};
  Opening window;
  window.kind = Opening::Kind::Window, window.offset = 1.0, window.width = 1.2;
  window.sill = 0.9, window.height = 1.1;
  plan.walls[1].openings = {window};
  plan.rooms.clear();
  ASSERT_TRUE(moveWall(plan, 0, {0.0, 0.5}).ok());
  EXPECT_TRUE(plan.walls[1].start.isApprox(Eigen::Vector2d(0, 0.5)));
  EXPECT_NEAR(plan.walls[1].length(), 4.5, 1e-12);
  EXPECT_NEAR(plan.walls[1].openings[0].offset, 0.5, 1e-12);  // still 1.0 m from y = 0
  expectRefused(
      plan,
      [](FloorPlan& p) {
        return moveWall(p, 0, {0.0, 0.8});
      },
      "push a window out of wall 2");
}

TEST(PlanEdit, OpeningsAddMoveDeleteInsideTheirWall) {
  FloorPlan plan = test::seedPlan("lab-13m");
  Opening door;
  door.kind = Opening::Kind::Door, door.offset = 2.0, door.width = 0.9, door.height = 2.1;
  std::size_t index = 99;
  ASSERT_TRUE(addOpening(plan, kWest, door, &index).ok());
  EXPECT_EQ(index, 0u);
  ASSERT_EQ(plan.walls[kWest].openings.size(), 1u);
  const double solid = 5.9 * 2.3 * 0.2;
  EXPECT_NEAR(wallVolume(plan, kWest), solid - 0.9 * 2.1 * 0.2, 1e-9);
  door.offset = 2.5;  // over the first
  expectRefused(
      plan, [&](FloorPlan& p) { return addOpening(p, kWest, door); }, "overlap the door");
  door.offset = 5.5;  // 5.5 + 0.9 > 5.9
  expectRefused(
      plan, [&](FloorPlan& p) { return addOpening(p, kWest, door); }, "inside the wall");
  door.offset = 0.5, door.height = 2.5;  // the wall is 2.3 m high
  expectRefused(
      plan, [&](FloorPlan& p) { return addOpening(p, kWest, door); }, "above the wall");
  door.height = 0;
  expectRefused(
      plan, [&](FloorPlan& p) { return addOpening(p, kWest, door); }, "above 0");
  // The south door from 11.7 m to 8.0 m: the same volume, the hole elsewhere.
  const double south = wallVolume(plan, kSouth);
  ASSERT_TRUE(moveOpening(plan, kSouth, 0, 8.0, &index).ok());
  EXPECT_DOUBLE_EQ(plan.walls[kSouth].openings[0].offset, 8.0);
  EXPECT_NEAR(wallVolume(plan, kSouth), south, 1e-9);
  expectRefused(
      plan, [](FloorPlan& p) { return moveOpening(p, kSouth, 0, 12.9); }, "inside the wall");
  // The first north window to 5.0 m runs into the second (5.7 m).
  expectRefused(
      plan, [](FloorPlan& p) { return moveOpening(p, kNorth, 0, 5.0); },
      "overlap the window at 5.700 m");
  // Past the second: re-sorted, it is now the second of three.
  ASSERT_TRUE(moveOpening(plan, kNorth, 0, 8.0, &index).ok());
  EXPECT_EQ(index, 1u);
  EXPECT_DOUBLE_EQ(plan.walls[kNorth].openings[0].offset, 5.7);
  ASSERT_TRUE(deleteOpening(plan, kNorth, 2).ok());
  EXPECT_EQ(plan.walls[kNorth].openings.size(), 2u);
  expectRefused(
      plan, [](FloorPlan& p) { return deleteOpening(p, kNorth, 2); }, "no opening 3");
}

TEST(PlanEdit, RoomsAreRenamedWithOneLineNames) {
  FloorPlan plan = test::seedPlan("lab-13m");
  ASSERT_TRUE(renameRoom(plan, 0, "Survey lab").ok());
  EXPECT_EQ(plan.rooms[0].name, "Survey lab");
  EXPECT_NEAR(plan.rooms[0].area, 71.5, 1e-12);
  expectRefused(
      plan, [](FloorPlan& p) { return renameRoom(p, 0, ""); }, "name");
  expectRefused(
      plan, [](FloorPlan& p) { return renameRoom(p, 0, "a\nb"); }, "one line");
  expectRefused(
      plan, [](FloorPlan& p) { return renameRoom(p, 1, "x"); }, "no room 2");
}

}  // namespace
}  // namespace traverse::bim
