// Labels on surveys as an operator gets them: a simulated backpack walk (SimSessions), the
// SLAM post-process (EpochSessions' slamSession), then labels::labelPoints on the SLAM
// result's cloud.ply (never the reference). The truth is the simulator's gt_cloud.ply: its
// labels moved onto the SLAM cloud (brought into the truth frame by the trajectory's
// alignment to the true one) by the nearest reference point within 5 cm; farther points are
// unknown and left out (their count is printed).
//
// Training and held out: the settings' defaults (LabelSettings) were chosen looking at
// lab-13m only (TunedScene); flat-4-rooms and corridor-55m were never looked at while
// choosing them (HeldOut*): their IoU is the figure issue 13 asks for.
#include <gtest/gtest.h>

#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <cstdlib>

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
  if (std::getenv("LABELS_DEBUG")) {
    std::map<std::pair<int,int>, std::size_t> conf;  // (truth, label) -> n
    std::map<std::string, std::size_t> lost;  // wall truth labelled clutter: where
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      ++conf[{transferred->truth[i], labelled->label[i]}];
      if (transferred->truth[i] == 3 && labelled->label[i] == 8) {
        const int k = labelled->planes.planeId[i];
        std::ostringstream o;
        if (k < 0) { const auto& q = inTruth.positions[i]; o << "no plane x " << std::floor(q.x()/5)*5 << " y " << std::floor(q.y()); } else { const auto& p = labelled->planes.planes[k]; o << "plane " << k << " n " << p.normal.transpose() << " w " << p.width << " h " << p.height << " a " << p.area << " c " << p.centroid.transpose(); }
        ++lost[o.str()];
      }
    }
    for (auto& [k, n] : conf) std::cout << "truth " << k.first << " label " << k.second << ": " << n << "\n";
    for (auto& [k, n] : lost) if (n > 10000) std::cout << "wall->clutter " << k << ": " << n << "\n";
    for (const auto& p : labelled->planes.planes) std::cout << "plane " << p.id << " " << segment::planeClassName(p.planeClass) << " -> " << labelName(labelled->planeLabel[p.id]) << " n " << p.normal.transpose() << " w " << p.width << " h " << p.height << " a " << p.area << " c " << p.centroid.transpose() << "\n";
  }
  out.points = cloud->size();
  std::cout << scene << " (" << duration << " s walk, SLAM ATE " << ate->rmse << " m, ICP rmse " << icp->rmse << " m): "
            << cloud->size() << " points, " << score->unknown
            << " unknown (no reference point within 5 cm), " << labelled->planes.planes.size()
            << " planes\n";
  for (const auto& c : score->classes) {
    std::cout << "  " << std::setw(8) << labelName(c.label) << "  IoU " << std::fixed
              << std::setprecision(3) << c.iou << "  (TP " << c.truePositive << ", FP "
              << c.falsePositive << ", FN " << c.falseNegative << ")\n";
  }
  std::cout << "  mean IoU " << score->meanIou << ", accuracy " << score->accuracy << "\n"
            << std::defaultfloat;
  return out;
}

[[maybe_unused]] double iou(const Survey& s, Label l) { return s.score.classes[labelIndex(std::uint16_t(l))].iou; }

TEST(LabelsSurveyTest, TunedScene) {
  const Survey s = labelSurvey("lab-13m", 20.0);
  EXPECT_GT(s.points, 0u);
}

TEST(LabelsSurveyTest, HeldOutFlat) {
  const Survey s = labelSurvey("flat-4-rooms", 20.0);
  EXPECT_GT(s.points, 0u);
}

TEST(LabelsSurveyTest, HeldOutCorridor) {
  const Survey s = labelSurvey("corridor-55m", 20.0);
  EXPECT_GT(s.points, 0u);
}

}  // namespace
}  // namespace traverse::labels
