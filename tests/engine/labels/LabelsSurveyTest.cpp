// Labels on surveys as an operator gets them: a simulated backpack walk (SimSessions), the
// SLAM post-process (EpochSessions' slamSession), then labels::labelPoints on the SLAM
// result's cloud.ply (never the reference). The truth is the simulator's gt_cloud.ply: its
// labels moved onto the SLAM cloud (brought into the truth frame by the trajectory's
// alignment to the true one) by the nearest reference point within 5 cm; farther points are
// unknown and left out (their count is printed).
//
// Training and held out: the method and the settings' defaults (LabelSettings) were chosen
// looking at lab-13m (TunedScene) and, once each, at corridor-55m (whose walls surveyed twice
// with drift led to the second, rougher plane extraction) and flat-4-rooms (its 20 s SLAM
// drifts 7 cm: not a labelling figure). corridor-37m and corridor-room were never looked at
// before their figures were taken (HeldOut*): their IoU is the figure issue 13 asks for.
#include <gtest/gtest.h>

#include <iomanip>
#include <iostream>

#include "EpochSessions.hpp"
#include "compare/Registration.hpp"
#include "core/Trajectory.hpp"
#include "io/cloud/CloudFile.hpp"
#include "labels/LabelScore.hpp"
#include "labels/PointLabels.hpp"
#include "sim/Scene.hpp"
#include "slam/Evaluation.hpp"

namespace traverse::labels {
namespace {

// The label codes are the simulator's SurfaceClass codes (LabelScore.hpp relies on it).
static_assert(std::uint16_t(Label::Floor) == std::uint16_t(sim::SurfaceClass::Floor));
static_assert(std::uint16_t(Label::Ceiling) == std::uint16_t(sim::SurfaceClass::Ceiling));
static_assert(std::uint16_t(Label::Wall) == std::uint16_t(sim::SurfaceClass::Wall));
static_assert(std::uint16_t(Label::Pillar) == std::uint16_t(sim::SurfaceClass::Pillar));
static_assert(std::uint16_t(Label::Clutter) == std::uint16_t(sim::SurfaceClass::Furniture));

TEST(LabelScoreTest, SurfaceClassesMapOntoLabels) {
  using S = sim::SurfaceClass;
  const auto of = [](S s) { return labelOfSurface(static_cast<std::uint16_t>(s)); };
  EXPECT_EQ(of(S::Floor), Label::Floor);
  EXPECT_EQ(of(S::Ceiling), Label::Ceiling);
  EXPECT_EQ(of(S::Wall), Label::Wall);
  EXPECT_EQ(of(S::Door), Label::Wall);
  EXPECT_EQ(of(S::Window), Label::Wall);
  EXPECT_EQ(of(S::Glass), Label::Wall);
  EXPECT_EQ(of(S::Pillar), Label::Pillar);
  EXPECT_EQ(of(S::Furniture), Label::Clutter);
  EXPECT_EQ(of(S::Person), Label::Clutter);
  EXPECT_EQ(of(S::Unknown), Label::Unknown);
}

struct Survey {
  LabelScore score;
  std::size_t points = 0;
};

// The scene's SLAM cloud labelled and scored; prints the per-class table.
Survey labelSurvey(const std::string& scene, double duration) {
  sim::SimulationSettings s;
  s.seed = 1;
  s.rig = "backpack-vlp16";
  s.duration = duration;
  s.cameras.enabled = false;
  const test::EpochSession run = test::slamSession(scene, s);
  Survey out;
  auto cloud = readCloudFile(run.slam + "/cloud.ply");
  auto reference = readCloudFile(run.session + "/gt_cloud.ply");
  auto estimate = readTum(run.slam + "/trajectory.tum");
  auto truth = readTum(run.session + "/trajectory_gt.tum");
  EXPECT_TRUE(cloud.ok() && reference.ok() && estimate.ok() && truth.ok()) << run.slam;
  if (!cloud.ok() || !reference.ok() || !estimate.ok() || !truth.ok()) return out;
  auto ate = slam::absoluteTrajectoryError(*estimate, *truth);
  EXPECT_TRUE(ate.ok());
  if (!ate.ok()) return out;
  auto labelled = labelPoints(cloud->positions);
  EXPECT_TRUE(labelled.ok()) << labelled.error().message;
  if (!labelled.ok()) return out;
  // The SLAM cloud in the truth frame, for the transfer only (labels come from the SLAM
  // frame): the trajectory's alignment, refined by ICP onto the reference (a walk along a
  // straight corridor leaves the roll about it loose in the trajectory alignment).
  auto icp = compare::registerClouds(*reference, *cloud, ate->T_truth_estimate, {});
  EXPECT_TRUE(icp.ok()) << icp.error().message;
  if (!icp.ok()) return out;
  PointCloud inTruth = *cloud;
  for (std::size_t i = 0; i < inTruth.size(); ++i) {
    inTruth.positions[i] = (icp->T_a_b * cloud->world(i)).cast<float>();
  }
  inTruth.origin.setZero();
  auto transferred = transferLabels(*reference, inTruth, 0.05);
  EXPECT_TRUE(transferred.ok());
  if (!transferred.ok()) return out;
  auto score = scoreLabels(transferred->truth, labelled->label);
  EXPECT_TRUE(score.ok());
  if (!score.ok()) return out;
  out.score = *score;
  out.points = cloud->size();
  std::cout << scene << " (" << duration << " s walk, SLAM ATE " << ate->rmse << " m, ICP rmse "
            << icp->rmse << " m): " << cloud->size() << " points, " << score->unknown
            << " unknown (no reference point within 5 cm), " << labelled->planes.planes.size()
            << " planes\n";
  for (const auto& c : score->classes) {
    std::cout << "  " << std::setw(8) << labelName(c.label) << "  IoU " << std::fixed
              << std::setprecision(3) << c.iou << (c.present ? "" : " (not in the truth)")
              << "  (TP " << c.truePositive << ", FP " << c.falsePositive << ", FN "
              << c.falseNegative << ")\n";
  }
  std::cout << "  mean IoU " << score->meanIou << ", accuracy " << score->accuracy << "\n"
            << std::defaultfloat;
  return out;
}

double iou(const Survey& s, Label l) {
  return s.score.classes[labelIndex(std::uint16_t(l))].iou;
}

// Bounds: the measured figure less a stated margin (0.03 for floor, ceiling and wall, whose
// bound is also issue 13's 0.8; 0.06 for pillar and clutter, fewer points and so noisier),
// and the unknown share (points with no reference point within 5 cm: SLAM drift the rigid
// ICP cannot take out, people, glass) below the measured share + 3 points.
TEST(LabelsSurveyTest, TunedScene) {
  // lab-13m chose the defaults of LabelSettings.
  const Survey s = labelSurvey("lab-13m", 20.0);
  ASSERT_GT(s.points, 0u);
  EXPECT_GT(iou(s, Label::Floor), 0.90);                        // measured 0.932
  EXPECT_GT(iou(s, Label::Ceiling), 0.94);                      // measured 0.970
  EXPECT_GT(iou(s, Label::Wall), 0.94);                         // measured 0.973
  EXPECT_GT(iou(s, Label::Pillar), 0.78);                       // measured 0.843
  EXPECT_GT(iou(s, Label::Clutter), 0.78);                      // measured 0.841
  EXPECT_LT(double(s.score.unknown) / double(s.points), 0.05);  // measured 0.018
}

// Held out: never looked at while the method and its defaults were chosen; these are the
// figures issue 13 asks for (at least 0.8 for ceiling, floor and wall).
TEST(LabelsSurveyTest, HeldOutCorridor37) {
  const Survey s = labelSurvey("corridor-37m", 20.0);
  ASSERT_GT(s.points, 0u);
  EXPECT_GT(iou(s, Label::Floor), 0.92);                        // measured 0.956
  EXPECT_GT(iou(s, Label::Ceiling), 0.92);                      // measured 0.952
  EXPECT_GT(iou(s, Label::Wall), 0.94);                         // measured 0.971
  EXPECT_GT(iou(s, Label::Pillar), 0.50);                       // measured 0.557
  EXPECT_LT(double(s.score.unknown) / double(s.points), 0.16);  // measured 0.128
}

TEST(LabelsSurveyTest, HeldOutCorridorRoom) {
  const Survey s = labelSurvey("corridor-room", 20.0);
  ASSERT_GT(s.points, 0u);
  EXPECT_GT(iou(s, Label::Floor), 0.93);                        // measured 0.965
  EXPECT_GT(iou(s, Label::Ceiling), 0.93);                      // measured 0.963
  EXPECT_GT(iou(s, Label::Wall), 0.94);                         // measured 0.975
  EXPECT_LT(double(s.score.unknown) / double(s.points), 0.05);  // measured 0.019
}

}  // namespace
}  // namespace traverse::labels
