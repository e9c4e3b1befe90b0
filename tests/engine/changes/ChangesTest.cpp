// detectChanges on a synthetic two-epoch room whose changes are known exactly: an object
// moved, one added, a partition wall taken out (removed), and behind it a shelf epoch A could
// not see (unobserved). Noise-free samples every 3 cm; one viewpoint per epoch. Plus the
// errors of bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "BoxSamples.hpp"
#include "TestData.hpp"
#include "changes/Changes.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse::changes {
namespace {

using V = Eigen::Vector3f;

void addBox(std::vector<V>& pts, const V& lo, const V& hi) { test::addBoxFaces(pts, lo, hi); }

Epoch epochOf(const std::vector<V>& pts, const V& viewpoint, const std::string& name) {
  PointCloud c;
  c.positions = pts;
  auto e = makeEpoch(std::move(c), std::vector<V>(pts.size(), viewpoint), name);
  EXPECT_TRUE(e.ok());
  return std::move(*e);
}

// The room 6 x 4 x 2.5 m (the inside faces of a box; its other faces are seen through
// nothing and so never matter). A: a partition at x = 4 closes off x > 4.
struct Scenario {
  V objectA{0.5f, 0.5f, 0.0f}, objectSize{0.5f, 0.5f, 0.8f};
  V objectB{2.0f, 3.0f, 0.0f};                                     // where it was moved
  V benchLo{0.3f, 3.5f, 0.0f}, benchHi{1.5f, 3.8f, 0.5f};           // added
  V shelfLo{5.0f, 1.0f, 1.0f}, shelfHi{5.6f, 1.4f, 1.5f};           // behind the partition
  Epoch a, b;
  Scenario() {
    std::vector<V> pa, pb;
    addBox(pa, {0, 0, 0}, {4.0f, 4, 2.5f});  // A's room ends at the partition
    addBox(pa, objectA, objectA + objectSize);
    addBox(pb, {0, 0, 0}, {6, 4, 2.5f});
    addBox(pb, objectB, objectB + objectSize);
    addBox(pb, benchLo, benchHi);
    addBox(pb, shelfLo, shelfHi);
    a = epochOf(pa, {2.0f, 2.0f, 1.5f}, "A");
    b = epochOf(pb, {3.0f, 2.0f, 1.5f}, "B");
  }
};

// The smallest change of class c whose box holds `inside`.
const Change* find(const ChangeResult& r, ChangeClass c, const V& inside) {
  const Change* best = nullptr;
  for (const auto& ch : r.changes) {
    if (ch.changeClass == c && (inside.cast<double>().array() >= ch.min.array()).all() &&
        (inside.cast<double>().array() <= ch.max.array()).all() &&
        (!best || ch.volume < best->volume)) {
      best = &ch;
    }
  }
  return best;
}

double faceError(const Change& c, const V& lo, const V& hi) {
  return std::max((c.min - lo.cast<double>()).cwiseAbs().maxCoeff(),
                  (c.max - hi.cast<double>()).cwiseAbs().maxCoeff());
}

TEST(Changes, MovedAddedRemovedAndUnobservedInASyntheticRoom) {
  Scenario s;
  auto r = detectChanges(s.a, s.b);
  ASSERT_TRUE(r.ok()) << r.error().message;
  for (const auto& c : r->changes) {
    std::cout << "  " << changeClassName(c.changeClass) << " " << c.min.transpose() << " .. "
              << c.max.transpose() << ", " << c.volume << " m3\n";
  }
  std::cout << "registration rmse " << r->registration.rmse << " m, T_a_b translation "
            << r->registration.T_a_b.translation().transpose() << "\n";
  // The partition and the moved object tug a little within the gate: measured 5.2 mm rmse,
  // 2.3 mm shift.
  EXPECT_LT(r->registration.rmse, 0.01);
  EXPECT_LT(r->registration.T_a_b.translation().norm(), 0.005);

  const auto* moved = find(*r, ChangeClass::Moved, s.objectB + 0.5f * s.objectSize);
  ASSERT_NE(moved, nullptr);
  // The box of what B saw: every face sampled, the lowest cells (on the floor, within the
  // level of detection of A's floor) left out: measured 0.12 m at the bottom, as the wall.
  EXPECT_LE(faceError(*moved, s.objectB, s.objectB + s.objectSize), 0.13);
  EXPECT_LE((moved->fromMin - s.objectA.cast<double>()).cwiseAbs().maxCoeff(), 0.13);

  const auto* bench = find(*r, ChangeClass::Added, 0.5f * (s.benchLo + s.benchHi));
  ASSERT_NE(bench, nullptr);
  EXPECT_LE(faceError(*bench, s.benchLo, s.benchHi), 0.13);

  const auto* wall = find(*r, ChangeClass::Removed, V(4.0f, 2.0f, 1.25f));
  ASSERT_NE(wall, nullptr);
  // Its joints with the floor, the ceiling and the side walls are within the level of
  // detection of B's surfaces there: measured 0.12 m eaten (two cells + the 3 cm sampling).
  EXPECT_LE(faceError(*wall, {4.0f, 0, 0}, {4.0f, 4, 2.5f}), 0.13);

  const auto* shelf = find(*r, ChangeClass::Unobserved, 0.5f * (s.shelfLo + s.shelfHi));
  ASSERT_NE(shelf, nullptr);
  EXPECT_LE(faceError(*shelf, s.shelfLo, s.shelfHi), 0.02);  // it floats: nothing eaten
  // Nothing behind the partition is called added.
  for (const auto& c : r->changes) {
    if (c.changeClass == ChangeClass::Added || c.changeClass == ChangeClass::Moved) {
      EXPECT_LT(c.max.x(), 4.0) << "an added change behind the partition A never saw past";
    }
  }
  // The same with the moved object's shape changed beyond moveShape: a removed + an added.
  ChangeSettings strict;
  strict.moveShape = 0.0;
  strict.moveDistance = 0.5;
  auto r2 = detectChanges(s.a, s.b, strict);
  ASSERT_TRUE(r2.ok());
  EXPECT_EQ(find(*r2, ChangeClass::Moved, s.objectB + 0.5f * s.objectSize), nullptr);
  EXPECT_NE(find(*r2, ChangeClass::Added, s.objectB + 0.5f * s.objectSize), nullptr);
  EXPECT_NE(find(*r2, ChangeClass::Removed, s.objectA + 0.5f * s.objectSize), nullptr);

  // JSON and coloured cloud.
  const std::string json = changesJson(*r, ChangeSettings{});
  EXPECT_NE(json.find("\"T_a_b\""), std::string::npos);
  EXPECT_NE(json.find("\"unobserved\""), std::string::npos);
  const PointCloud coloured = changesCloud(s.a, s.b, *r);
  EXPECT_TRUE(coloured.has(kColor));
  EXPECT_GT(coloured.size(), s.a.cloud.size());
}

TEST(Changes, IdenticalEpochsHaveNoChange) {
  Scenario s;
  auto r = detectChanges(s.b, s.b);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->changes.empty());
}

TEST(Changes, BadInputIsOneSentence) {
  Scenario s;
  ChangeSettings bad;
  bad.voxel = -1;
  auto r = detectChanges(s.a, s.b, bad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "the voxel must be 0.005 to 2 m");
  bad = {};
  bad.maxCells = 1000;
  r = detectChanges(s.a, s.b, bad);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("give a larger voxel"), std::string::npos);

  EXPECT_FALSE(makeEpoch(PointCloud{}, {}, "empty").ok());
  PointCloud nan;
  nan.positions = {V(0, 0, 0), V(NAN, 0, 0)};
  auto e = makeEpoch(nan, {V::Zero(), V::Zero()}, "nan");
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().message, "nan: point 1 or its viewpoint is not a finite number");

  // Two epochs of different places do not register.
  std::vector<V> far;
  addBox(far, {50, 50, 0}, {51, 51, 1});
  auto r3 = detectChanges(s.a, epochOf(far, {50.5f, 50.5f, 0.5f}, "far"));
  ASSERT_FALSE(r3.ok());
  EXPECT_NE(r3.error().message.find("do not overlap enough"), std::string::npos);

  const std::string dir = test::scratchDir();
  auto l = loadEpoch(dir);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.error().message.find("is no SLAM result"), std::string::npos);
  EXPECT_FALSE(loadEpoch(dir + "/missing").ok());
  // A cloud without pose ids beside a pose tree.
  PointCloud plain;
  plain.positions = {V(0, 0, 0), V(1, 0, 0)};
  ASSERT_TRUE(writeCloudFile(dir + "/cloud.ply", plain).ok());
  std::ofstream(dir + "/posetree.json") << R"({"keyframes": [{"id": 0, "position": [0, 0, 0]}]})";
  l = loadEpoch(dir);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.error().message.find("has no pose_id field"), std::string::npos);
}

}  // namespace
}  // namespace traverse::changes
