// The learned classes on a survey as an operator gets it: a simulated 20 s backpack walk of
// a scene the model never saw (corridor-room), the SLAM post-process (EpochSessions'
// slamSession), then classify::predict on the SLAM result's cloud.ply with a model trained
// on lab-13m's reference. The truth is the session's gt_cloud.ply moved onto the SLAM cloud
// (brought into the truth frame by the trajectory's alignment, refined by ICP) by the
// nearest reference point within 5 cm, as LabelsSurveyTest does; farther points are left
// out (counted).
#include <gtest/gtest.h>

#include <iomanip>
#include <iostream>

#include "EpochSessions.hpp"
#include "SceneReference.hpp"
#include "classify/Classifier.hpp"
#include "compare/Registration.hpp"
#include "core/Trajectory.hpp"
#include "io/cloud/CloudFile.hpp"
#include "labels/LabelScore.hpp"
#include "slam/Evaluation.hpp"

namespace traverse::classify {
namespace {

TEST(ClassifySurveyTest, HeldOutSlamCloud) {
  auto model = train(test::sceneReference("lab-13m").cloud);
  ASSERT_TRUE(model.ok()) << model.error().message;
  sim::SimulationSettings s;
  s.seed = 1;
  s.rig = "backpack-vlp16";
  s.duration = 20.0;
  s.cameras.enabled = false;
  const test::EpochSession run = test::slamSession("corridor-room", s);
  auto cloud = readCloudFile(run.slam + "/cloud.ply");
  auto reference = readCloudFile(run.session + "/gt_cloud.ply");
  auto estimate = readTum(run.slam + "/trajectory.tum");
  auto truth = readTum(run.session + "/trajectory_gt.tum");
  ASSERT_TRUE(cloud.ok() && reference.ok() && estimate.ok() && truth.ok()) << run.slam;
  auto ate = slam::absoluteTrajectoryError(*estimate, *truth);
  ASSERT_TRUE(ate.ok());
  auto icp = compare::registerClouds(*reference, *cloud, ate->T_truth_estimate, {});
  ASSERT_TRUE(icp.ok()) << icp.error().message;
  PointCloud inTruth = *cloud;
  for (std::size_t i = 0; i < inTruth.size(); ++i) {
    inTruth.positions[i] = (icp->T_a_b * cloud->world(i)).cast<float>();
  }
  inTruth.origin.setZero();
  auto moved = labels::transferLabels(*reference, inTruth, 0.05, classOfSurface);
  ASSERT_TRUE(moved.ok());
  auto p = predict(*model, cloud->positions);  // the SLAM's own frame
  ASSERT_TRUE(p.ok()) << p.error().message;
  std::vector<std::uint16_t> codes;
  for (const auto c : kClasses) codes.push_back(std::uint16_t(c));
  auto score = labels::scoreCodes(moved->truth, p->label, codes);
  ASSERT_TRUE(score.ok());
  std::cout << "corridor-room SLAM cloud (20 s walk, ATE " << ate->rmse << " m): "
            << cloud->size() << " points, " << score->unknown << " without a truth class\n"
            << std::fixed << std::setprecision(3);
  double floor = 0, ceiling = 0, wall = 0;
  for (const auto& c : score->classes) {
    const auto code = std::uint16_t(c.label);
    std::cout << "  " << std::setw(8) << className(code) << "  IoU " << c.iou
              << (c.present ? "" : " (not in the truth)") << "  (TP " << c.truePositive
              << ", FP " << c.falsePositive << ", FN " << c.falseNegative << ")\n";
    if (code == std::uint16_t(SemanticClass::Floor)) floor = c.iou;
    if (code == std::uint16_t(SemanticClass::Ceiling)) ceiling = c.iou;
    if (code == std::uint16_t(SemanticClass::Wall)) wall = c.iou;
  }
  std::cout << "  mean IoU " << score->meanIou << ", accuracy " << score->accuracy << "\n"
            << std::defaultfloat;
  // Bounds: the measured figure less 0.035 (issue 13 asks 0.8), the mean less 0.06. Window,
  // door and clutter are not dependable here (0.014, 0.008, 0.215). Trained without jitter
  // (TrainSettings::jitter 0) the same cloud measured floor 0.078, ceiling 0.099, wall 0.650:
  // the noise-free reference's floor lies exactly at its columns' bottom.
  EXPECT_GT(floor, 0.89);    // measured 0.925
  EXPECT_GT(ceiling, 0.915); // measured 0.953
  EXPECT_GT(wall, 0.875);    // measured 0.913
  EXPECT_GT(score->meanIou, 0.445);  // measured 0.505
}

}  // namespace
}  // namespace traverse::classify
