// PointGrid against a brute-force search over the same points: a room-sized cloud with
// clusters finer than a cell, points on cell borders and far outliers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "spatial/PointGrid.hpp"

namespace traverse::spatial {
namespace {

std::vector<Eigen::Vector3f> roomCloud() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> room(-5.0f, 5.0f), tight(-0.01f, 0.01f);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 20000; ++i) points.emplace_back(room(rng), room(rng), 0.3f * room(rng));
  for (int i = 0; i < 2000; ++i) points.emplace_back(1.0f + tight(rng), -2.0f + tight(rng), 0.5f);
  for (int i = -20; i <= 20; ++i) points.emplace_back(0.1f * i, 0.0f, 0.0f);  // on cell borders
  points.emplace_back(-300.0f, 120.0f, 40.0f);                                // far away
  return points;
}

std::int64_t bruteNearest(const std::vector<Eigen::Vector3f>& p, const Eigen::Vector3f& q,
                          float maxDistance) {
  std::int64_t best = -1;
  float bestD2 = maxDistance * maxDistance;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const float d2 = (p[i] - q).squaredNorm();
    if (d2 < bestD2 || (d2 == bestD2 && best < 0)) {
      bestD2 = d2;
      best = static_cast<std::int64_t>(i);
    }
  }
  return best;
}

TEST(PointGrid, QueriesAgreeWithABruteForceSearch) {
  const auto points = roomCloud();
  for (float cell : {0.05f, 0.1f, 0.5f}) {
    const PointGrid grid(points, cell);
    EXPECT_EQ(grid.size(), points.size());
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> room(-5.5f, 5.5f);
    for (int k = 0; k < 400; ++k) {
      const Eigen::Vector3f q(room(rng), room(rng), 0.3f * room(rng));
      for (float r : {0.02f, 0.1f, 0.37f}) {
        const std::int64_t want = bruteNearest(points, q, r);
        const std::int64_t got = grid.nearest(q, r);
        ASSERT_EQ(got < 0, want < 0) << "cell " << cell << " radius " << r;
        if (want >= 0) {  // the same distance (ties may pick another index of equal distance)
          EXPECT_FLOAT_EQ((points[static_cast<std::size_t>(got)] - q).squaredNorm(),
                          (points[static_cast<std::size_t>(want)] - q).squaredNorm());
        }
        EXPECT_EQ(grid.anyWithin(q, r), want >= 0);
        std::size_t inside = 0, visited = 0;
        for (const auto& p : points) inside += (p - q).squaredNorm() <= r * r;
        grid.forEachWithin(q, r, [&](std::uint32_t i, float d2) {
          ++visited;
          EXPECT_LE(d2, r * r);
          EXPECT_FLOAT_EQ(d2, (points[i] - q).squaredNorm());
        });
        EXPECT_EQ(visited, inside);
      }
    }
  }
}

TEST(PointGrid, KNearestAgreesWithABruteForceSort) {
  const auto points = roomCloud();
  std::vector<std::pair<float, std::uint32_t>> got, want;
  for (float cell : {0.05f, 0.3f}) {
    const PointGrid grid(points, cell);
    std::mt19937 rng(13);
    std::uniform_real_distribution<float> room(-5.5f, 5.5f);
    for (int n = 0; n < 200; ++n) {
      // Half the queries at a cloud point (as a filter asks), half anywhere, one far away.
      Eigen::Vector3f q(room(rng), room(rng), 0.3f * room(rng));
      if (n % 2 == 0) q = points[rng() % points.size()];
      if (n == 199) q = {-290.0f, 110.0f, 30.0f};
      for (std::size_t k : {1u, 8u, 17u}) {
        for (float maxDistance : {0.15f, 50.0f}) {
          want.clear();
          for (std::size_t i = 0; i < points.size(); ++i) {
            const float d2 = (points[i] - q).squaredNorm();
            if (d2 <= maxDistance * maxDistance) want.emplace_back(d2, std::uint32_t(i));
          }
          const std::size_t keep = std::min(k, want.size());
          std::partial_sort(want.begin(), want.begin() + static_cast<long>(keep), want.end());
          want.resize(keep);
          grid.kNearest(q, k, maxDistance, got);
          ASSERT_EQ(got.size(), want.size()) << "cell " << cell << " k " << k;
          for (std::size_t i = 0; i < got.size(); ++i) {
            EXPECT_EQ(got[i], want[i]) << "cell " << cell << " k " << k << " #" << i;
          }
        }
      }
    }
  }
}

TEST(PointGrid, CellsPartitionThePoints) {
  const auto points = roomCloud();
  const PointGrid grid(points, 0.2f);
  std::vector<int> seen(points.size(), 0);
  for (std::size_t c = 0; c < grid.cellCount(); ++c) {
    ASSERT_LT(grid.cellBegin(c), grid.cellEnd(c));  // only occupied cells are listed
    const Eigen::Vector3i key = grid.cellOf(points[*grid.cellBegin(c)]);
    EXPECT_EQ(grid.findCell(key.x(), key.y(), key.z()), static_cast<std::int64_t>(c));
    for (const auto* i = grid.cellBegin(c); i != grid.cellEnd(c); ++i) {
      ++seen[*i];
      EXPECT_EQ(grid.cellOf(points[*i]), key);
    }
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_EQ(grid.findCell(100000, 100000, 100000), -1);
  const PointGrid empty(std::vector<Eigen::Vector3f>{}, 0.1f);
  EXPECT_EQ(empty.nearest(Eigen::Vector3f::Zero(), 1.0f), -1);
  EXPECT_FALSE(empty.anyWithin(Eigen::Vector3f::Zero(), 1.0f));
}

// The cells come in ascending key order and a cell's points in ascending index order, whether
// the grid sorted by its O(n) radix path (the points' box fits 2^32 cells) or by comparison (a
// point 60 km out makes the box too big at 5 cm): both orders must be the same.
TEST(PointGrid, CellsAndTheirPointsAreOrderedTheSameOnBothSortPaths) {
  auto points = roomCloud();
  points.pop_back();  // without the outlier 300 m out, the room's box is 200 x 200 x 60 cells
  for (const bool far : {false, true}) {
    if (far) points.emplace_back(60000.0f, -60000.0f, 3.0f);
    const PointGrid grid(points, 0.05f);
    for (std::size_t c = 0; c < grid.cellCount(); ++c) {
      if (c > 0) {
        ASSERT_LT(grid.cellKey(c - 1), grid.cellKey(c));
      }
      for (const auto* i = grid.cellBegin(c); i + 1 < grid.cellEnd(c); ++i) {
        ASSERT_LT(*i, i[1]);
      }
    }
    EXPECT_GT(grid.cellCount(), 15000u);
  }
}

// A grid moved onto its cell-sorted copy answers as a grid built over that copy: the same
// cells with the same members, and every query (nearest, k nearest, radius) the same indices.
TEST(PointGrid, MovedToCellOrderEqualsAGridBuiltOverTheSortedCopy) {
  const auto points = roomCloud();
  PointGrid moved(points, 0.2f);
  std::vector<Eigen::Vector3f> sorted;
  const auto original = moved.moveToCellOrder(sorted);
  ASSERT_EQ(sorted.size(), points.size());
  ASSERT_EQ(original.size(), points.size());
  for (std::size_t j = 0; j < sorted.size(); ++j) ASSERT_EQ(sorted[j], points[original[j]]);
  const PointGrid built(sorted, 0.2f);
  ASSERT_EQ(moved.cellCount(), built.cellCount());
  for (std::size_t c = 0; c < built.cellCount(); ++c) {
    ASSERT_EQ(moved.cellKey(c), built.cellKey(c));
    ASSERT_TRUE(std::equal(built.cellBegin(c), built.cellEnd(c), moved.cellBegin(c),
                           moved.cellEnd(c)));
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> room(-5.5f, 5.5f);
  std::vector<std::pair<float, std::uint32_t>> a, b;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3f q(room(rng), room(rng), 0.3f * room(rng));
    EXPECT_EQ(moved.nearest(q, 0.3f), built.nearest(q, 0.3f));
    moved.kNearest(q, 8, 1.0f, a);
    built.kNearest(q, 8, 1.0f, b);
    EXPECT_EQ(a, b);
    EXPECT_EQ(moved.countWithin(q, 0.25f, 1000), built.countWithin(q, 0.25f, 1000));
  }
}

}  // namespace
}  // namespace traverse::spatial
