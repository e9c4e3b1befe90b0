// labels::labelPoints on synthetic rooms with known answers (a two-level room: a mezzanine
// slab's top is a floor and its underside a ceiling), its determinism, and bad input: empty
// and tiny clouds, NaNs and absurd settings give one-sentence errors, never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "BoxSamples.hpp"
#include "labels/LabelScore.hpp"
#include "labels/PointLabels.hpp"

namespace traverse::labels {
namespace {

using Points = std::vector<Eigen::Vector3f>;

// A 10 x 6 m hall 6 m high with a mezzanine over x in [0, 4] (slab 2.8 .. 3.1 m) and a
// table (2 x 1 m, 0.75 m high) on the ground floor, every face sampled every 5 cm.
Points mezzanineHall() {
  Points p;
  test::addBoxFaces(p, {0, 0, 0}, {10, 6, 6}, 0.05f);
  test::addBoxFaces(p, {0, 0, 2.8f}, {4, 6, 3.1f}, 0.05f);
  test::addBoxFaces(p, {6, 2, 0}, {8, 3, 0.75f}, 0.05f);
  return p;
}

std::uint16_t code(Label l) {
  return static_cast<std::uint16_t>(l);
}

TEST(LabelsTest, MezzanineTopIsAFloorAndItsUndersideACeiling) {
  const Points p = mezzanineHall();
  auto r = labelPoints(p);
  ASSERT_TRUE(r.ok()) << r.error().message;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3f& q = p[i];
    // Well inside one face (clear of the edges, where two classes meet).
    const bool inner = q.x() > 0.3f && q.x() < 9.7f && q.y() > 0.3f && q.y() < 5.7f;
    const bool underMezzanine = q.x()<3.7f, outsideMezzanine = q.x()> 4.3f;
    const bool underTable = q.x() > 5.7f && q.x() < 8.3f && q.y() > 1.7f && q.y() < 3.3f;
    Label want = Label::Unknown;
    if (inner && q.z() == 0.0f && !underTable) want = Label::Floor;
    if (inner && q.z() == 6.0f && outsideMezzanine) want = Label::Ceiling;
    if (inner && q.z() == 2.8f && underMezzanine) want = Label::Ceiling;
    if (inner && q.z() == 3.1f && underMezzanine) want = Label::Floor;
    if (q.x() > 6.2f && q.x() < 7.8f && q.y() > 2.2f && q.y() < 2.8f && q.z() == 0.75f) {
      want = Label::Clutter;  // the table top
    }
    if ((q.x() == 10.0f || q.y() == 0.0f) && q.z() > 0.3f && q.z() < 5.7f && q.x() > 4.3f &&
        q.y() < 5.7f) {
      want = Label::Wall;  // the walls away from the mezzanine and the corners
    }
    if (want == Label::Unknown) continue;
    ++checked;
    ASSERT_EQ(r->label[i], code(want)) << "point " << q.transpose();
  }
  EXPECT_GT(checked, p.size() / 3);
  EXPECT_EQ(
      r->counts[labelIndex(code(Label::Floor))] + r->counts[labelIndex(code(Label::Ceiling))] +
          r->counts[labelIndex(code(Label::Wall))] + r->counts[labelIndex(code(Label::Pillar))] +
          r->counts[labelIndex(code(Label::Clutter))],
      p.size());
}

TEST(LabelsTest, EqualLabelsWhateverTheThreads) {
  const Points p = mezzanineHall();
  LabelSettings one, two;
  one.threads = 1;
  two.threads = 2;
  auto a = labelPoints(p, one), b = labelPoints(p, two);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->label, b->label);
}

TEST(LabelsTest, CancelReturnsCancelled) {
  const Progress progress;
  progress.cancel();
  auto r = labelPoints(mezzanineHall(), {}, progress);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::Cancelled);
}

void expectOneSentence(const Error& e) {
  EXPECT_EQ(e.kind, ErrorKind::Invalid);
  EXPECT_FALSE(e.message.empty());
  EXPECT_EQ(e.message.find('\n'), std::string::npos) << e.message;
}

TEST(LabelsTest, EmptyTinyAndNonFiniteCloudsAreErrors) {
  auto empty = labelPoints({});
  ASSERT_FALSE(empty.ok());
  expectOneSentence(empty.error());
  auto one = labelPoints({Eigen::Vector3f(1, 2, 3)});
  ASSERT_FALSE(one.ok());
  expectOneSentence(one.error());
  EXPECT_NE(one.error().message.find("too few"), std::string::npos) << one.error().message;
  Points p = mezzanineHall();
  p[1234].y() = std::numeric_limits<float>::quiet_NaN();
  auto nan = labelPoints(p);
  ASSERT_FALSE(nan.ok());
  expectOneSentence(nan.error());
  EXPECT_NE(nan.error().message.find("1234"), std::string::npos) << nan.error().message;
}

TEST(LabelsTest, AbsurdSettingsAreErrors) {
  const auto bad = [](auto change) {
    LabelSettings s;
    change(s);
    const Status st = s.validate();
    ASSERT_FALSE(st.ok());
    expectOneSentence(st.error());
    auto r = labelPoints(mezzanineHall(), s);
    EXPECT_FALSE(r.ok());
  };
  bad([](LabelSettings& s) { s.attachRadius = -0.1; });
  bad([](LabelSettings& s) { s.attachDistance = 0; });
  bad([](LabelSettings& s) { s.minClearHeight = 0; });
  bad([](LabelSettings& s) { s.maxSlabThickness = 3.0; });  // thicker than a room is high
  bad([](LabelSettings& s) { s.columnCell = std::numeric_limits<double>::infinity(); });
  bad([](LabelSettings& s) { s.minLevelArea = std::nan(""); });
  bad([](LabelSettings& s) { s.threads = 0; });
  bad([](LabelSettings& s) { s.planes.threshold = -1; });
  EXPECT_TRUE(LabelSettings{}.validate().ok());
}

TEST(LabelScoreTest, IouIsTpOverTpFpFn) {
  const auto F = code(Label::Floor), W = code(Label::Wall), U = code(Label::Unknown);
  // truth:  F F F W W U ; labels: F F W W F W
  auto s = scoreLabels({F, F, F, W, W, U}, {F, F, W, W, F, W});
  ASSERT_TRUE(s.ok());
  const auto& floor = s->classes[labelIndex(F)];
  const auto& wall = s->classes[labelIndex(W)];
  EXPECT_EQ(floor.truePositive, 2u);
  EXPECT_EQ(floor.falseNegative, 1u);
  EXPECT_EQ(floor.falsePositive, 1u);
  EXPECT_DOUBLE_EQ(floor.iou, 0.5);
  EXPECT_DOUBLE_EQ(wall.iou, 1.0 / 3.0);
  EXPECT_EQ(s->unknown, 1u);
  EXPECT_EQ(s->scored, 5u);
  EXPECT_DOUBLE_EQ(s->meanIou, (0.5 + 1.0 / 3.0) / 2);
  // A label only given wrongly (no wall in the truth) has IoU 0 and stays out of the mean.
  auto absent = scoreLabels({F, F}, {F, W});
  ASSERT_TRUE(absent.ok());
  EXPECT_FALSE(absent->classes[labelIndex(W)].present);
  EXPECT_DOUBLE_EQ(absent->classes[labelIndex(W)].iou, 0.0);
  EXPECT_DOUBLE_EQ(absent->meanIou, 0.5);
  EXPECT_FALSE(scoreLabels({F}, {F, F}).ok());
  EXPECT_FALSE(scoreLabels({U}, {F}).ok());
}

TEST(LabelScoreTest, TransferNeedsALabelledReference) {
  PointCloud ref, cloud;
  ref.positions = {{0, 0, 0}, {1, 0, 0}};
  cloud.positions = {{0.01f, 0, 0}, {0.5f, 0, 0}};
  auto none = transferLabels(ref, cloud, 0.05);
  ASSERT_FALSE(none.ok());
  expectOneSentence(none.error());
  ref.setFields(kLabel);
  ref.label = {1, 3};
  EXPECT_FALSE(transferLabels(ref, cloud, -1).ok());
  auto t = transferLabels(ref, cloud, 0.05);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->truth, (std::vector<std::uint16_t>{code(Label::Floor), code(Label::Unknown)}));
  EXPECT_EQ(t->unknown, 1u);
}

}  // namespace
}  // namespace traverse::labels
