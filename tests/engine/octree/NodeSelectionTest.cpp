// The viewer's node selection on a synthetic full octree (no files, no GL): budget, frustum,
// coarse-to-fine order, refinement towards the eye and the spacing limit.
#include <gtest/gtest.h>

#include <set>

#include "octree/NodeSelection.hpp"

namespace traverse::octree {
namespace {

constexpr int kSpan = 16;

// Every node of a full octree over the cube [0, 64]^3 down to `depth`, `points` each.
std::vector<EptNode> fullTree(int depth, std::int64_t points) {
  Bounds root;
  root.min = Eigen::Vector3d::Zero();
  root.max = Eigen::Vector3d::Constant(64.0);
  std::vector<EptNode> nodes;
  for (int d = 0; d <= depth; ++d) {
    const std::int64_t n = std::int64_t{1} << d;
    for (std::int64_t x = 0; x < n; ++x) {
      for (std::int64_t y = 0; y < n; ++y) {
        for (std::int64_t z = 0; z < n; ++z) {
          EptKey key{d, x, y, z};
          nodes.push_back({key, points, keyBounds(root, key)});
        }
      }
    }
  }
  return nodes;
}

// A perspective view from `eye` looking along +x with a 90 degree cone (planes through the
// eye at 45 degrees), no near/far limit beyond the eye plane, 1000 px per radian.
ViewVolume lookingAlongX(const Eigen::Vector3d& eye) {
  ViewVolume v;
  v.eye = eye;
  const double s = std::sqrt(0.5);
  const Eigen::Vector3d normals[] = {{s, s, 0},  {s, -s, 0}, {s, 0, s},
                                     {s, 0, -s}, {1, 0, 0},  {1, 0, 0}};
  for (int i = 0; i < 6; ++i) {
    v.planes[std::size_t(i)].head<3>() = normals[i];
    v.planes[std::size_t(i)].w() = -normals[i].dot(eye);
  }
  v.pixelsPerRadian = 1000.0;
  return v;
}

TEST(NodeSelection, StaysWithinTheBudgetParentsFirst) {
  const NodeTree tree(fullTree(4, 1000), kSpan);
  const ViewVolume view = lookingAlongX({-10, 32, 32});
  for (std::uint64_t budget : {1000u, 9000u, 50000u, 400000u}) {
    NodeSelection s = tree.select(view, {budget, 0.01});
    EXPECT_LE(s.points, budget);
    EXPECT_EQ(s.points, 1000 * s.nodes.size());
    // A parent comes before its children, and every selected node's parent is selected.
    std::set<EptKey> seen;
    for (std::size_t i : s.nodes) {
      const EptKey& key = tree.nodes()[i].key;
      if (key.d > 0) {
        EXPECT_TRUE(seen.count(key.parent())) << key.name();
      }
      seen.insert(key);
    }
  }
  // More budget, more nodes; the whole tree (4,681 nodes) when it all fits and is all in
  // view (from 40 m before the cube, the 90 degree cone holds it).
  EXPECT_LT(tree.select(view, {50000, 0.01}).nodes.size(),
            tree.select(view, {400000, 0.01}).nodes.size());
  EXPECT_EQ(tree.select(lookingAlongX({-40, 32, 32}), {5000000, 0.01}).nodes.size(), 4681u);
}

TEST(NodeSelection, RefinesNearTheEyeAndSkipsWhatIsOutOfView) {
  const NodeTree tree(fullTree(4, 1000), kSpan);
  // The eye at the cube's x = 0 face, centre, looking into +x: the nodes behind it are out.
  const ViewVolume view = lookingAlongX({0.5, 32, 32});
  const NodeSelection s = tree.select(view, {200000, 0.01});
  ASSERT_FALSE(s.nodes.empty());
  int nearDeepest = 0, farDeepest = 0;
  for (std::size_t i : s.nodes) {
    const EptNode& n = tree.nodes()[i];
    EXPECT_TRUE(intersects(n.bounds, view)) << n.key.name();
    if (n.bounds.max.x() <= 16) nearDeepest = std::max(nearDeepest, n.key.d);
    if (n.bounds.min.x() >= 48) farDeepest = std::max(farDeepest, n.key.d);
  }
  EXPECT_GT(nearDeepest, farDeepest);
  // A view looking away from the cube selects nothing.
  ViewVolume away = lookingAlongX({-1, 32, 32});
  for (auto& p : away.planes) p.head<3>().x() = -p.head<3>().x();
  for (auto& p : away.planes) p.w() = -p.head<3>().dot(away.eye);
  EXPECT_TRUE(tree.select(away, {200000, 0.01}).nodes.empty());
}

TEST(NodeSelection, StopsRefiningBelowAPixelOfSpacing) {
  const NodeTree tree(fullTree(5, 10), kSpan);
  // From 1.9 km the root cube (64 m) looks 34.1 px wide: spacing (edge / span 16) 2.13 px
  // (refined); the nearest depth 1 cubes 16.9 px, 1.06 px (refined, 6 % above the 1 px
  // limit); depth 2 cubes 8.4 px, 0.53 px (not refined).
  const ViewVolume view = lookingAlongX({-1900, 32, 32});
  const NodeSelection s = tree.select(view, {10000000, 1.0});
  int deepest = 0;
  for (std::size_t i : s.nodes) deepest = std::max(deepest, tree.nodes()[i].key.d);
  EXPECT_EQ(deepest, 2);
  EXPECT_TRUE(std::isinf(projectedSize(tree.nodes()[0].bounds, lookingAlongX({32, 32, 32}))));
}

TEST(NodeSelection, SettingsSayWhatIsWrong) {
  EXPECT_TRUE(NodeSelectionSettings{}.validate().ok());
  EXPECT_FALSE(NodeSelectionSettings({0, 1.0}).validate().ok());
  EXPECT_FALSE(NodeSelectionSettings({10, 0.0}).validate().ok());
}

}  // namespace
}  // namespace traverse::octree
