// Learned classes (engine/classify) measured against the simulator's truth: a model trained
// on one scene's labelled reference (lab-13m, the backpack's view of the empty building) and
// scored on a scene it never saw (corridor-37m), plus the model file's round trip, the
// thread count's (non-)effect and the bad inputs.
//
// Held out: the settings' defaults (TrainSettings, FeatureSettings) were chosen looking at
// lab-13m only; corridor-37m's figures were taken after (its IoU is issue 13's figure).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>

#include "SceneReference.hpp"
#include "TestData.hpp"
#include "classify/Classifier.hpp"
#include "labels/LabelScore.hpp"
#include "sim/Scene.hpp"

namespace traverse::classify {
namespace {

using S = sim::SurfaceClass;
// The class codes are the simulator's SurfaceClass codes (Classes.hpp relies on it).
static_assert(std::uint16_t(SemanticClass::Floor) == std::uint16_t(S::Floor));
static_assert(std::uint16_t(SemanticClass::Ceiling) == std::uint16_t(S::Ceiling));
static_assert(std::uint16_t(SemanticClass::Wall) == std::uint16_t(S::Wall));
static_assert(std::uint16_t(SemanticClass::Column) == std::uint16_t(S::Pillar));
static_assert(std::uint16_t(SemanticClass::Door) == std::uint16_t(S::Door));
static_assert(std::uint16_t(SemanticClass::Window) == std::uint16_t(S::Window));
static_assert(std::uint16_t(SemanticClass::Clutter) == std::uint16_t(S::Furniture));

TEST(ClassesTest, SurfaceClassesMapOntoClasses) {
  const auto of = [](S s) { return classOfSurface(static_cast<std::uint16_t>(s)); };
  EXPECT_EQ(of(S::Glass), std::uint16_t(SemanticClass::Wall));
  EXPECT_EQ(of(S::Person), std::uint16_t(SemanticClass::Clutter));
  EXPECT_EQ(of(S::Door), std::uint16_t(SemanticClass::Door));
  EXPECT_EQ(of(S::Unknown), 0);
  EXPECT_STREQ(className(of(S::Pillar)), "column");
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The lab-13m model, trained once per process.
const Model& labModel() {
  static const Model model = [] {
    const PointCloud ref = test::sceneReference("lab-13m").cloud;
    const auto t0 = std::chrono::steady_clock::now();
    auto m = train(ref);
    EXPECT_TRUE(m.ok()) << (m ? "" : m.error().message);
    if (!m) return Model{};
    std::cout << "lab-13m model: " << ref.size() << " reference points, " << m->featureCount
              << " features, trained in " << seconds(t0) << " s (" << modelBytes(*m).size()
              << " bytes)\n";
    return *m;
  }();
  return model;
}

const PointCloud& corridorReference() {
  static const PointCloud cloud = test::sceneReference("corridor-37m").cloud;
  return cloud;
}

std::vector<std::uint16_t> codes() {
  std::vector<std::uint16_t> c;
  for (const auto k : kClasses) c.push_back(std::uint16_t(k));
  return c;
}

labels::CodeScore score(const PointCloud& truthCloud, const std::vector<std::uint16_t>& label) {
  std::vector<std::uint16_t> truth(truthCloud.size());
  for (std::size_t i = 0; i < truth.size(); ++i) truth[i] = classOfSurface(truthCloud.label[i]);
  auto s = labels::scoreCodes(truth, label, codes());
  EXPECT_TRUE(s.ok());
  return s ? *s : labels::CodeScore{};
}

void print(const std::string& title, const labels::CodeScore& s) {
  std::cout << title << " (" << s.scored << " points)\n" << std::fixed << std::setprecision(3);
  for (const auto& c : s.classes) {
    std::cout << "  " << std::setw(8) << className(std::uint16_t(c.label)) << "  IoU " << c.iou
              << (c.present ? "" : " (not in the truth)") << "  (TP " << c.truePositive
              << ", FP " << c.falsePositive << ", FN " << c.falseNegative << ")\n";
  }
  std::cout << "  mean IoU " << s.meanIou << ", accuracy " << s.accuracy << "\n"
            << std::defaultfloat;
}

double iou(const labels::CodeScore& s, SemanticClass c) {
  for (const auto& k : s.classes) {
    if (std::uint16_t(k.label) == std::uint16_t(c)) return k.iou;
  }
  return -1;
}

TEST(ClassifyTest, HeldOutSceneScoresFloorCeilingAndWall) {
  const Model& m = labModel();
  ASSERT_FALSE(m.forest.empty());
  const PointCloud& corridor = corridorReference();
  const auto t0 = std::chrono::steady_clock::now();
  auto p = predict(m, corridor.positions);
  ASSERT_TRUE(p.ok()) << p.error().message;
  const double took = seconds(t0);
  const auto s = score(corridor, p->label);
  print("corridor-37m reference, lab-13m model, predicted in " + std::to_string(took) + " s",
        s);
  // Bounds: the measured figure less 0.035 for floor and ceiling, 0.03 for wall (issue 13
  // asks 0.8), 0.06 for the smaller column and window classes and the mean. Doors are not
  // learned (IoU 0.015: a closed leaf is a wall-like plane a few cm off its wall). With
  // jitter 0 (a model for noise-free clouds only, see ClassifySurveyTest) the same scene
  // measured floor 0.965, ceiling 0.965, wall 0.926, window 0.765, mean 0.672.
  EXPECT_GT(iou(s, SemanticClass::Floor), 0.90);    // measured 0.938
  EXPECT_GT(iou(s, SemanticClass::Ceiling), 0.905); // measured 0.940
  EXPECT_GT(iou(s, SemanticClass::Wall), 0.805);    // measured 0.838
  EXPECT_GT(iou(s, SemanticClass::Column), 0.35);   // measured 0.411
  EXPECT_GT(iou(s, SemanticClass::Window), 0.32);   // measured 0.386
  EXPECT_GT(s.meanIou, 0.53);                       // measured 0.588
}

TEST(ClassifyTest, ModelFileRoundTripPredictsTheSame) {
  const Model& m = labModel();
  ASSERT_FALSE(m.forest.empty());
  const std::string path = test::scratchDir() + "/lab.model";
  ASSERT_TRUE(saveModel(path, m).ok());
  auto back = loadModel(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(modelBytes(*back), modelBytes(m));
  EXPECT_EQ(back->classes, m.classes);
  EXPECT_EQ(back->trainedOn, m.trainedOn);
  const PointCloud& corridor = corridorReference();
  // With smoothing too (each point's probabilities summed over its neighbours): one
  // thread and two give the same labels.
  PredictSettings one;
  one.threads = 1;
  one.smoothRadius = 0.05;
  PredictSettings two = one;
  two.threads = 2;
  auto a = predict(m, corridor.positions, one);
  auto b = predict(*back, corridor.positions, two);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->label, b->label);
}

TEST(ClassifyTest, DamagedModelsAreRefused) {
  const Model& m = labModel();
  ASSERT_FALSE(m.forest.empty());
  const std::string bytes = modelBytes(m);
  EXPECT_FALSE(modelFromBytes("").ok());
  EXPECT_FALSE(modelFromBytes("hello\n").ok());
  EXPECT_FALSE(modelFromBytes(bytes.substr(0, bytes.size() - 10)).ok());  // cut short
  std::string flipped = bytes;
  flipped[flipped.size() - 100] ^= 0x5a;
  const auto f = modelFromBytes(flipped);
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().message.find("checksum"), std::string::npos) << f.error().message;
  EXPECT_FALSE(loadModel(test::scratchDir() + "/none.model").ok());
}

TEST(ClassifyTest, BadInputIsRefusedWithAReason) {
  PointCloud empty;
  empty.setFields(kLabel);
  EXPECT_FALSE(train(empty).ok());
  PointCloud one;
  one.positions = {{0, 0, 0}};
  one.setFields(kLabel);
  EXPECT_FALSE(train(one).ok());
  const PointCloud& corridor = corridorReference();
  PointCloud unlabelled = corridor;
  unlabelled.setFields(unlabelled.fields() & ~std::uint32_t(kLabel));
  const auto u = train(unlabelled);
  ASSERT_FALSE(u.ok());
  EXPECT_NE(u.error().message.find("label"), std::string::npos);
  PointCloud oneClass = corridor;
  for (auto& l : oneClass.label) l = std::uint16_t(S::Wall);
  EXPECT_FALSE(train(oneClass).ok());
  TrainSettings bad;
  bad.trees = 0;
  EXPECT_FALSE(train(corridor, bad).ok());
  bad = {};
  bad.features.voxelSize = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(train(corridor, bad).ok());

  const Model& m = labModel();
  ASSERT_FALSE(m.forest.empty());
  EXPECT_FALSE(predict(m, {}).ok());
  EXPECT_FALSE(predict(m, {{1, 2, 3}}).ok());
  std::vector<Eigen::Vector3f> nan = corridor.positions;
  nan[5].y() = std::numeric_limits<float>::quiet_NaN();
  const auto n = predict(m, nan);
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.error().message.find("point 5"), std::string::npos) << n.error().message;
  std::vector<Eigen::Vector3f> wide = corridor.positions;
  wide[0].x() = 1e6f;  // a stray point 1000 km away
  EXPECT_FALSE(predict(m, wide).ok());
  PredictSettings ps;
  ps.smoothRadius = -1;
  EXPECT_FALSE(predict(m, corridor.positions, ps).ok());
  EXPECT_FALSE(predict(Model{}, corridor.positions).ok());
}

TEST(ClassifyTest, CancelStopsPrediction) {
  const Model& m = labModel();
  ASSERT_FALSE(m.forest.empty());
  Progress progress;
  progress.cancel();
  const auto r = predict(m, corridorReference().positions, {}, progress);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::Cancelled);
}

}  // namespace
}  // namespace traverse::classify
