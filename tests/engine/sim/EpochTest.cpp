// Survey epochs (seed 002): epoch 2 of seminar-epochs differs from epoch 1 by exactly the
// changes truth.json lists, each with its box and class.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "sim/RayCaster.hpp"
#include "sim/Scene.hpp"
#include "sim/SceneMesh.hpp"
#include "sim/Truth.hpp"

namespace traverse::sim {
namespace {

bool sameQuad(const Quad& a, const Quad& b) {
  return a.surface == b.surface && (a.corner - b.corner).norm() < 1e-9 &&
         (a.edgeU - b.edgeU).norm() < 1e-9 && (a.edgeV - b.edgeV).norm() < 1e-9;
}

// Quads of `a` that `b` lacks.
std::vector<Quad> missingFrom(const SceneMesh& a, const SceneMesh& b) {
  std::vector<Quad> out;
  for (const auto& q : a.quads) {
    const bool found =
        std::any_of(b.quads.begin(), b.quads.end(), [&](const Quad& p) { return sameQuad(q, p); });
    if (!found) out.push_back(q);
  }
  return out;
}

bool inside(const Eigen::AlignedBox3d& box, const Quad& q) {
  const Eigen::AlignedBox3d grown(box.min().array() - 1e-6, box.max().array() + 1e-6);
  for (const Eigen::Vector3d& p :
       {q.corner, Eigen::Vector3d(q.corner + q.edgeU), Eigen::Vector3d(q.corner + q.edgeV),
        Eigen::Vector3d(q.corner + q.edgeU + q.edgeV)}) {
    if (!grown.contains(p)) return false;
  }
  return true;
}

class EpochTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto base = loadScene("seminar-epochs");
    ASSERT_TRUE(base.ok()) << base.error().message;
    auto e1 = sceneAtEpoch(*base, 1);
    auto e2 = sceneAtEpoch(*base, 2);
    ASSERT_TRUE(e1.ok() && e2.ok());
    first = *e1;
    second = *e2;
  }
  Scene first, second;
};

TEST_F(EpochTest, EpochTwoDiffersByExactlyTheListedChanges) {
  const auto m1 = buildSceneMesh(first), m2 = buildSceneMesh(second);
  const auto added = missingFrom(m2, m1), removed = missingFrom(m1, m2);
  ASSERT_FALSE(added.empty());
  ASSERT_FALSE(removed.empty());
  ASSERT_EQ(second.changes.size(), 8u);
  std::vector<int> hits(second.changes.size(), 0);
  auto attribute = [&](const std::vector<Quad>& quads, bool removal) {
    for (const auto& q : quads) {
      bool owned = false;
      for (std::size_t i = 0; i < second.changes.size(); ++i) {
        const auto& c = second.changes[i];
        if (c.removes() != removal || !inside(changeBox(second, c), q)) continue;
        owned = true;
        ++hits[i];
      }
      EXPECT_TRUE(owned) << (removal ? "removed" : "added") << " quad at " << q.corner.transpose()
                         << " is in no listed change";
    }
  };
  attribute(added, false);
  attribute(removed, true);
  for (std::size_t i = 0; i < hits.size(); ++i) {
    EXPECT_GT(hits[i], 0) << second.changes[i].name << " changes nothing";
  }
  // The opened door: exactly its leaf (one box, six faces) disappears, as a door.
  EXPECT_EQ(removed.size(), 6u);
  for (const auto& q : removed) EXPECT_EQ(q.surface, SurfaceClass::Door);
}

TEST_F(EpochTest, TruthJsonListsEachChangeWithBoxAndClass) {
  auto caster = RayCaster::create(buildSceneMesh(second));
  ASSERT_TRUE(caster.ok());
  const auto j = nlohmann::json::parse(truthJson(second, measureTruth(second, **caster)));
  EXPECT_EQ(j["epoch"], 2);
  EXPECT_EQ(j["epochs"], 2);
  ASSERT_EQ(j["changes"].size(), second.changes.size());
  int chairs = 0, removed = 0;
  for (const auto& c : j["changes"]) {
    const auto min = c["box"]["min"], max = c["box"]["max"];
    for (int k = 0; k < 3; ++k) EXPECT_LT(min[k].get<double>(), max[k].get<double>());
    chairs += c["class"] == "chair";
    removed += c["action"] == "removed";
  }
  EXPECT_EQ(chairs, 4);
  EXPECT_EQ(removed, 1);
  const auto& room = j["changes"][0];
  EXPECT_EQ(room["class"], "room");
  EXPECT_NEAR(room["box"]["max"][0].get<double>() - room["box"]["min"][0].get<double>(), 6.0, 1e-9);
  // The added room's dimensions exist only in epoch 2; epoch 1 lists no change.
  auto c1 = RayCaster::create(buildSceneMesh(first));
  const auto j1 = nlohmann::json::parse(truthJson(first, measureTruth(first, **c1)));
  EXPECT_TRUE(j1["changes"].empty());
  EXPECT_EQ(j1["dimensions"].size() + 2, j["dimensions"].size());
}

TEST_F(EpochTest, EachEpochWalksItsOwnPathAndUnknownEpochsAreErrors) {
  EXPECT_EQ(first.path.size(), 11u);
  EXPECT_EQ(second.path.size(), 13u);
  EXPECT_GT(second.path.back().x(), 10.2);  // ends inside the added room
  auto base = loadScene("seminar-epochs");
  auto third = sceneAtEpoch(*base, 3);
  ASSERT_FALSE(third.ok());
  EXPECT_EQ(third.error().kind, ErrorKind::Invalid);
  EXPECT_NE(third.error().message.find("2 epochs"), std::string::npos);
  auto lab = loadScene("lab-13m");
  EXPECT_FALSE(sceneAtEpoch(*lab, 2).ok());
  auto bad = parseScene(R"({"name": "x", "path": [[0,0],[1,0]], "walls": [
      {"from": [0,0], "to": [2,0], "openings": [{"start": 0.5, "width": 0.5}]}],
      "epochs": [{"epoch": 2, "changes": [{"name": "d", "class": "door",
                                           "open": [{"wall": 0, "opening": 0}]}]}]})",
                        "x.json");
  ASSERT_FALSE(bad.ok());  // an entrance is no door to open
  EXPECT_NE(bad.error().message.find("open"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace traverse::sim
