#pragma once
// The building model of a plan as meshes (bim/PlanModel.hpp), written through assimp as OBJ,
// glTF, GLB, STL and PLY and read back by assimp's importer: one mesh per element named as
// the IFC's, every element closed (each edge shared by exactly two triangles, in opposite
// directions), each volume the plan's within 0.1 % (walls: length x height x thickness less
// the openings' width x height x thickness; slabs: area x 0.2 m; columns: section x height).
#include <gtest/gtest.h>

#include <string>

#include "TestData.hpp"
#include "bim/FloorPlan.hpp"

namespace traverse::test {

// A fresh folder of the running test for `what` (<scratch>/<suite>.<test>.<what>): unlike a
// second scratchDir() call it leaves the test's scratch folder (a SLAM result) alone.
inline std::string testScratchDir(const std::string& what) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test =
      info ? std::string(info->test_suite_name()) + "." + info->name() : "misc";
  return scratchDir(test + "." + what);
}

// The volume each element of the plan should have [m3], in planMeshes' order.
std::vector<double> expectedVolumes(const bim::FloorPlan& plan);

// Writes the five files into the test's scratch folder as NAME.*, reads them back and checks
// them; failures are reported through gtest.
void checkMeshes(const bim::FloorPlan& plan, const std::string& name);

}  // namespace traverse::test
