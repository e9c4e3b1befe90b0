// An edited plan is still a valid building model: lab-13m as drawn (ScenePlans.hpp) with its
// south wall 0.25 m thick, the north wall split between its windows, the door moved and a
// window added, written as IFC4 and checked by check-ifc and npm's web-ifc (ModelChecks.hpp:
// every wall's meshed volume is its box less its openings' at the new thickness, entity
// counts are the edited plan's, 5 walls).
#include <gtest/gtest.h>

#include "ModelChecks.hpp"
#include "ScenePlans.hpp"
#include "bim/PlanEdit.hpp"

namespace traverse::bim {
namespace {

TEST(PlanEditIfc, EditedLabIsAValidModel) {
  FloorPlan plan = test::seedPlan("lab-13m");
  ASSERT_TRUE(setWallThickness(plan, 0, 0.25).ok());
  ASSERT_TRUE(moveOpening(plan, 0, 0, 8.0).ok());
  ASSERT_TRUE(splitWall(plan, 1, 4.0).ok());
  Opening window;
  window.kind = Opening::Kind::Window, window.offset = 2.0, window.width = 1.2;
  window.sill = 0.9, window.height = 1.2;
  ASSERT_TRUE(addOpening(plan, 3, window).ok());  // the west wall, now the fourth
  ASSERT_EQ(plan.walls.size(), 5u);
  test::checkModel(plan, "lab-13m-edited");
}

}  // namespace
}  // namespace traverse::bim
