// simulate --model (issue 14 item 7): lab-13m's plan exported as OBJ is surveyed like the
// built-in lab-13m scene it was drawn from, and what the sensors see lies on the model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include "CliRun.hpp"
#include "Surveys.hpp"
#include "TestData.hpp"
#include "asbuilt/DesignIndex.hpp"
#include "mesh/MeshFile.hpp"
#include "sim/ModelScene.hpp"

namespace traverse {
namespace {

// Share of the cloud's points within `tolerance` of the design's triangles.
double shareWithin(const PointCloud& cloud, const asbuilt::DesignIndex& design, double tolerance) {
  std::size_t in = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (std::abs(design.nearest(cloud.world(i)).distance) <= tolerance) ++in;
  }
  return cloud.empty() ? 0.0 : double(in) / double(cloud.size());
}

// The largest |distance| of the cloud's points to the design's triangles.
double largestDistance(const PointCloud& cloud, const asbuilt::DesignIndex& design) {
  double largest = 0.0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    largest = std::max(largest, std::abs(design.nearest(cloud.world(i)).distance));
  }
  return largest;
}

std::unique_ptr<sim::Session> session(const sim::Scene& scene, double duration) {
  auto s = sim::Session::create(scene, test::quickSettings(duration));
  EXPECT_TRUE(s.ok()) << s.error().message;
  return s ? std::move(s.value()) : nullptr;
}

TEST(ModelSimulation, LabModelIsSurveyedLikeItsSceneAndTheScansLieOnIt) {
  const std::string dir = test::scratchDir();
  const auto meshes = test::labModel(dir + "/lab.obj");
  sim::ModelSceneSettings ms;
  ms.path = "lab-13m";  // the scene's own walk
  auto model = sim::loadModelScene(dir + "/lab.obj", ms);
  ASSERT_TRUE(model.ok()) << model.error().message;
  EXPECT_TRUE(model->warnings.empty()) << model->warnings.front();
  EXPECT_EQ(model->elements, meshes.size());
  EXPECT_NEAR(model->scene.floorZ, 0.0, 1e-6);  // the floor slab's top
  auto lab = sim::loadScene("lab-13m");
  ASSERT_TRUE(lab.ok());
  const auto onModel = session(model->scene, 12.0), onScene = session(*lab, 12.0);
  ASSERT_TRUE(onModel && onScene);
  ASSERT_EQ(onModel->groundTruth().size(), onScene->groundTruth().size());  // the same walk

  // The published dimensions on a section, measured in the model and in the scene: the
  // plan model has every wall and pillar of the scene (measured: equal to 2.4e-7 m, bound
  // 1 mm).
  const auto inModel = sim::measureTruth(*lab, onModel->caster());
  const auto inScene = onScene->truth();
  ASSERT_EQ(inModel.size(), 5u);
  for (std::size_t k = 0; k < inModel.size(); ++k) {
    SCOPED_TRACE(inModel[k].truth.name);
    ASSERT_TRUE(inModel[k].complete);
    EXPECT_NEAR(inModel[k].measured, inScene[k].measured, 1e-3);
    EXPECT_NEAR(inModel[k].measured, inModel[k].truth.value, 1e-3);
  }

  auto design = asbuilt::DesignIndex::create(meshes);
  ASSERT_TRUE(design.ok());
  // The reference cloud samples the model's triangles: all on it (measured: the farthest
  // point 3.8e-7 m from the model, float coordinates; bound 1 mm); the scene's reference also
  // holds its furniture, door leaf and panes, which the plan does not (measured 90.5 % on
  // the model, bound 85 %).
  auto reference = onModel->referenceCloud();
  ASSERT_TRUE(reference.ok());
  ASSERT_GT(reference->size(), 500000u);  // measured 1406311, bound 500000
  const double farthest = largestDistance(*reference, **design);
  std::cout << "reference: " << reference->size() << " points, the farthest " << farthest
            << " m from the model\n";
  EXPECT_LT(farthest, 1e-3);
  auto sceneReference = onScene->referenceCloud();
  ASSERT_TRUE(sceneReference.ok());
  const double sceneShare = shareWithin(*sceneReference, **design, 0.01);
  EXPECT_GT(sceneShare, 0.85);
  EXPECT_LT(sceneShare, 0.999);  // the furniture is not in the model

  // The VLP-16's scans put into the world with the true poses: 1 cm plus 3 sigma of range
  // noise (4.5 cm) holds 99 % (measured 99.993 %, bound 99 %).
  const auto scans = test::worldSweeps(*onModel, 10);
  ASSERT_GT(scans.size(), 100000u);  // measured 324913, bound 100000
  EXPECT_GT(shareWithin(scans, **design, 0.055), 0.99);
}

TEST(ModelSimulation, DefaultWalkFloorAndUnits) {
  const std::string dir = test::scratchDir();
  auto meshes = test::labModel(dir + "/lab.obj");
  auto model = sim::modelScene(meshes, "lab");
  ASSERT_TRUE(model.ok());
  EXPECT_TRUE(model->defaultPath);
  ASSERT_EQ(model->scene.path.size(), 2u);  // along x (13.4 m), through y = 2.75
  EXPECT_NEAR(model->scene.path[0].y(), 2.75, 1e-9);
  EXPECT_GT(model->scene.path[1].x() - model->scene.path[0].x(), 10.0);
  EXPECT_NEAR(model->scene.ceilingHeight, 2.3, 0.011);
  for (auto& m : meshes) {
    for (auto& v : m.vertices) v *= 1000.0;  // the same model in millimetres
  }
  ASSERT_TRUE(mesh::writeMeshes(dir + "/lab-mm.obj", meshes).ok());
  auto mm = sim::loadModelScene(dir + "/lab-mm.obj");
  ASSERT_TRUE(mm.ok());
  ASSERT_FALSE(mm->warnings.empty());
  EXPECT_NE(mm->warnings.back().find("millimetres"), std::string::npos) << mm->warnings.back();
  sim::ModelSceneSettings scaled;
  scaled.scale = 0.001;
  auto metres = sim::loadModelScene(dir + "/lab-mm.obj", scaled);
  ASSERT_TRUE(metres.ok());
  EXPECT_TRUE(metres->warnings.empty());
  EXPECT_NEAR(metres->bounds.sizes().x(), 13.4, 1e-4);
}

TEST(ModelSimulationCli, SimulateModelAndBadModels) {
  const std::string dir = test::scratchDir();
  test::labModel(dir + "/lab.obj");
  auto r = test::traverseCli({"simulate", "--model", dir + "/lab.obj", "--path", "lab-13m", "--out",
                              dir + "/run", "--duration", "3", "--no-cameras"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("model lab: 10 elements"), std::string::npos) << r.out;
  for (const char* f : {"recording.bag", "trajectory_gt.tum", "gt_cloud.ply", "truth.json"}) {
    EXPECT_TRUE(std::ifstream(dir + "/run/" + f).good()) << f;
  }
  // A walk file of the scene JSON's own keys.
  std::ofstream(dir + "/walk.json") << R"({"path": [[1, 2.75], [12, 2.75]]})";
  r = test::traverseCli({"simulate", "--model", dir + "/lab.obj", "--path", dir + "/walk.json",
                         "--out", dir + "/walk", "--duration", "2", "--no-cameras",
                         "--no-reference"});
  EXPECT_EQ(r.code, 0) << r.err;
  // Bad input: one line each, no crash.
  std::ofstream(dir + "/plan.json") << "{}";
  std::ofstream(dir + "/empty.obj") << "# nothing\n";
  std::ofstream(dir + "/garbage.stl") << "solid x\n facet nonsense\n";
  for (const auto& bad : {dir + "/plan.json", dir + "/empty.obj", dir + "/garbage.stl",
                          dir + "/missing.obj", dir + "/model.ifc"}) {
    SCOPED_TRACE(bad);
    r = test::traverseCli({"simulate", "--model", bad, "--out", dir + "/bad"});
    EXPECT_NE(r.code, 0);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  r = test::traverseCli({"simulate", "--model", dir + "/model.ifc", "--out", dir + "/bad"});
  EXPECT_NE(r.err.find("model.ifc: cannot be read"), std::string::npos) << r.err;
  EXPECT_EQ(test::traverseCli({"simulate", "lab-13m", "--path", "x.json", "--out", dir}).code, 2);
  for (const char* modelOnly : {"--model-scale", "--floor"}) {  // ignored without --model
    SCOPED_TRACE(modelOnly);
    r = test::traverseCli({"simulate", "lab-13m", modelOnly, "0.5", "--out", dir});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(std::string(modelOnly) + " needs --model"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_EQ(
      test::traverseCli({"simulate", "lab-13m", "--model", dir + "/lab.obj", "--out", dir}).code,
      2);
}

}  // namespace
}  // namespace traverse
