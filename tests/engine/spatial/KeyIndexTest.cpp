// KeyIndex against std::unordered_map on the keys a moving sensor's local map sees: voxel keys
// of a box that slides along a corridor, cells added ahead and dropped behind (the VoxelMap's
// pattern), plus clears of a small and a full table. Every key's index must be found, every
// dropped key absent, and the indices dense.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <unordered_map>
#include <vector>

#include "spatial/KeyIndex.hpp"
#include "spatial/VoxelKey.hpp"

namespace traverse::spatial {
namespace {

// Checks that `index` holds exactly `truth` (key -> index), with indices 0..n-1.
void expectSame(const KeyIndex& index, const std::unordered_map<std::uint64_t, std::uint32_t>& truth) {
  ASSERT_EQ(index.size(), truth.size());
  for (const auto& [key, i] : truth) {
    ASSERT_EQ(index.find(key), i);
    ASSERT_EQ(index.keys()[i], key);
  }
}

TEST(KeyIndex, FollowsAMapThroughAWalkOfInsertsAndDrops) {
  KeyIndex index;
  std::unordered_map<std::uint64_t, std::uint32_t> truth;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> across(-20, 20), up(-2, 6);
  std::size_t drops = 0;
  for (int step = 0; step < 400; ++step) {
    const int front = step / 2;  // the walker advances half a cell per step
    for (int k = 0; k < 300; ++k) {
      const std::uint64_t key = packVoxel(front + across(rng) / 4, across(rng), up(rng));
      const auto [i, added] = index.insert(key);
      const auto [it, newInTruth] = truth.emplace(key, static_cast<std::uint32_t>(truth.size()));
      ASSERT_EQ(added, newInTruth);
      ASSERT_EQ(i, it->second);
    }
    // Drop every cell more than 6 cells behind the walker, the last cell taking its index.
    for (std::size_t c = 0; c < index.size();) {
      const std::uint64_t key = index.keys()[c];
      if (unpackVoxel(key).x() >= front - 6) {
        ++c;
        continue;
      }
      const std::uint64_t lastKey = index.keys().back();
      const std::uint32_t freed = index.eraseMovingLast(key);
      ASSERT_EQ(freed, c);
      truth.erase(key);
      if (lastKey != key) truth[lastKey] = freed;
      ++drops;
      ASSERT_EQ(index.find(key), KeyIndex::kNone);
    }
    if (step % 50 == 0) expectSame(index, truth);
  }
  expectSame(index, truth);
  EXPECT_GT(drops, 10000u);  // the walk really exercised deletion
  EXPECT_GT(index.size(), 1000u);
}

TEST(KeyIndex, ClearsSmallAndFullTablesAndIsReusable) {
  for (const std::size_t n : {std::size_t{10}, std::size_t{5000}}) {
    KeyIndex index(5000);
    for (std::size_t k = 0; k < n; ++k) index.insert(packVoxel(static_cast<int>(k), -3, 7));
    index.clear();
    EXPECT_TRUE(index.empty());
    for (std::size_t k = 0; k < n; ++k) {
      ASSERT_EQ(index.find(packVoxel(static_cast<int>(k), -3, 7)), KeyIndex::kNone);
    }
    const auto [i, added] = index.insert(packVoxel(1, 2, 3));
    EXPECT_EQ(i, 0u);
    EXPECT_TRUE(added);
    EXPECT_EQ(index.find(packVoxel(1, 2, 3)), 0u);
  }
}

}  // namespace
}  // namespace traverse::spatial
