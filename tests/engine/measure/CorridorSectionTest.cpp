// Sections of a simulated survey of seed 000's case study 1 (corridor-55m): the horizontal
// slice at z = 1.5 +- 0.1 m, its wall lines, and the corridor's dimensions measured wall to
// wall at the truth.json measurement points (seed 000, Table 6), against the scene's truth.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include "MeasureFixture.hpp"
#include "measure/Distances.hpp"
#include "measure/PointSnapper.hpp"
#include "measure/Section.hpp"
#include "measure/WallLines.hpp"

namespace traverse::measure {
namespace {

using test::corridor;

struct Cut {
  Section section;
  std::vector<WallLine> walls;
};

const Cut& horizontalCut() {
  static const Cut cut = [] {
    Cut c;
    auto s = horizontalSection(corridor().cloud, {});
    if (!s) throw std::runtime_error(s.error().message);
    c.section = std::move(*s);
    auto w = extractWallLines(c.section.points);
    if (!w) throw std::runtime_error(w.error().message);
    c.walls = std::move(*w);
    return c;
  }();
  return cut;
}

TEST(CorridorSection, HorizontalSliceKeepsExactlyThePointsInTheBand) {
  const auto& cloud = corridor().cloud;
  ASSERT_GT(cloud.size(), 100000u);
  const Section& s = horizontalCut().section;
  std::size_t expected = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double z = cloud.world(i).z();
    if (z >= 1.4 && z <= 1.6) ++expected;
  }
  ASSERT_EQ(s.size(), expected);
  ASSERT_EQ(s.sourceIndex.size(), s.size());
  ASSERT_EQ(s.cloud.size(), s.size());
  EXPECT_TRUE(s.cloud.has(kLabel));
  for (std::size_t k = 0; k < s.size(); k += 97) {
    const Eigen::Vector3d w = cloud.world(s.sourceIndex[k]);
    EXPECT_NEAR((w.head<2>() - s.points[k]).norm(), 0.0, 1e-9);
    EXPECT_NEAR((s.cloud.world(k) - w).norm(), 0.0, 1e-6);
  }
}

TEST(CorridorSection, WallLinesAreThinStraightBands) {
  const auto& walls = horizontalCut().walls;
  ASSERT_GE(walls.size(), 10u);
  // The reference samples the surfaces exactly: every wall's inliers are flat to a
  // millimetre and the scene's walls are axis-aligned (closed door leaves 1 cm behind the
  // face share a wall's band but must not tilt its line).
  for (const auto& w : walls) {
    EXPECT_LT(w.rms, 0.002) << w.from.transpose() << " -> " << w.to.transpose();
    EXPECT_GE(w.length(), 0.15);
    if (w.length() > 1.0) {
      EXPECT_LT(std::min(std::abs(w.direction.x()), std::abs(w.direction.y())), 1e-4)
          << w.from.transpose() << " -> " << w.to.transpose();
    }
  }
  // The corridor's south face (y = 0) between its first two doors: x 0 .. 4.75.
  bool found = false;
  for (const auto& w : walls) {
    if (std::abs(w.direction.y()) < 1e-3 && std::abs(w.centroid.y()) < 0.005 &&
        w.from.x() < 0.05 && std::abs(w.to.x() - 4.55) < 0.05) {
      found = true;
    }
  }
  EXPECT_TRUE(found) << "no wall line along y = 0 from x = 0 to the first door at 4.55";
}

// Seed 000 measures the corridor on the section: the distance between opposite wall lines.
TEST(CorridorSection, WidthsAndLengthAtTheTruthPointsWithinOneCentimetre) {
  const Cut& cut = horizontalCut();
  std::map<std::string, double> measured;
  for (const auto& t : corridor().truth) {
    if (std::abs(t.height - 1.5) > 1e-9 || std::abs(t.from.z() - t.to.z()) > 1e-6) continue;
    auto d = wallToWall(cut.walls, t.from.head<2>(), t.to.head<2>(), 0.05);
    if (!d) {
      std::cout << "  " << t.name << ": " << d.error().message << '\n';
      continue;
    }
    measured[t.name] = d->distance;
    std::cout << "  " << t.name << ": section " << d->distance << " m, truth " << t.measured
              << " m (published " << t.value << "), lines at " << d->angleDeg << " deg\n";
    EXPECT_NEAR(d->distance, t.measured, 0.01) << t.name;
    EXPECT_LT(d->angleDeg, 0.5) << t.name;
  }
  // The horizontal dimensions of Table 6 (and the two chosen room ones) are measurable;
  // entrance 1's west jamb (0.2 m, between two corners) is not found yet.
  for (const char* name :
       {"corridor length", "corridor width 1", "corridor width 2", "corridor width 3",
        "entrance 2", "room 2 length", "room 1 length", "room 1 width"}) {
    EXPECT_EQ(measured.count(name), 1u) << name << " could not be measured";
  }
}

TEST(CorridorSection, SnappedPicksMeasureTheWidthWithinOneCentimetre) {
  const auto& t = corridor().entry("corridor width 1");
  PointSnapper snapper(corridor().cloud);
  // A user's clicks land near the wall, not on a sample.
  const Eigen::Vector3d offA(0.006, -0.004, 0.007), offB(-0.005, 0.003, -0.006);
  const auto a = snapper.nearest(t.from + offA, 0.05);
  const auto b = snapper.nearest(t.to + offB, 0.05);
  ASSERT_TRUE(a && b);
  EXPECT_LT(a->distance, 0.03);
  EXPECT_NEAR(distance3d(a->position, b->position), t.measured, 0.01);
  EXPECT_NEAR((a->position - corridor().cloud.world(a->index)).norm(), 0.0, 1e-9);
}

TEST(CorridorSection, VerticalSectionAlongTheCorridorGivesHeightAndLength) {
  VerticalSectionSettings vs;
  vs.polyline = {{-1.0, 2.2}, {27.0, 2.2}, {57.0, 2.2}};  // two segments along the axis
  vs.halfWidth = 0.05;
  auto s = verticalSection(corridor().cloud, vs);
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_GT(s->size(), 1000u);
  for (std::size_t k = 0; k < s->size(); k += 53) {
    const Eigen::Vector3d w = corridor().cloud.world(s->sourceIndex[k]);
    EXPECT_NEAR(std::abs(w.y() - 2.2), 0.0, 0.05 + 1e-6);
    EXPECT_NEAR(s->points[k].x(), w.x() + 1.0, 1e-6);  // along = x + 1 on this line
    EXPECT_NEAR(s->points[k].y(), w.z(), 1e-6);
    EXPECT_NEAR((s->toWorld(s->points[k]) - w).norm(), 0.0, 0.05 + 1e-6);
  }
  auto walls = extractWallLines(s->points);
  ASSERT_TRUE(walls.ok());
  const auto& height = corridor().entry("corridor height");
  const auto& length = corridor().entry("corridor length");
  const double along = height.from.x() + 1.0;
  auto h = wallToWall(*walls, {along, height.from.z()}, {along, height.to.z()}, 0.05);
  ASSERT_TRUE(h.ok()) << h.error().message;
  EXPECT_NEAR(h->distance, height.measured, 0.01);
  auto l = wallToWall(*walls, {length.from.x() + 1.0, 1.5}, {length.to.x() + 1.0, 1.5}, 0.05);
  ASSERT_TRUE(l.ok()) << l.error().message;
  EXPECT_NEAR(l->distance, length.measured, 0.01);
  std::cout << "  vertical section: height " << h->distance << " (truth " << height.measured
            << "), length " << l->distance << " (truth " << length.measured << ")\n";
}

TEST(CorridorSection, BadSettingsAreRefusedWithAReason) {
  HorizontalSectionSettings h;
  h.dz = 0;
  auto r = horizontalSection(corridor().cloud, h);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("dz"), std::string::npos);
  VerticalSectionSettings v;
  v.polyline = {{1, 1}, {1, 1}};
  EXPECT_FALSE(verticalSection(corridor().cloud, v).ok());
  const auto& walls = horizontalCut().walls;
  auto far = wallToWall(walls, {200, 200}, {0, 2}, 0.05);
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.error().message.find("first pick"), std::string::npos);
}

}  // namespace
}  // namespace traverse::measure
