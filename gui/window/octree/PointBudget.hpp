#pragma once
// How many points the view draws of an indexed cloud, and how much of it stays in memory.
#include <cstddef>
#include <cstdint>

namespace traverse::gui {

// Defaults for software GL (Mesa llvmpipe, 2 cores, 1280 x 800): see docs/octree.md.
struct PointBudget {
  std::uint64_t still = 750000;  // points drawn when the camera rests
  std::uint64_t moving = 80000;  // points drawn while it moves
  std::size_t memoryMb = 1024;   // tiles kept in memory (decoded and uploaded) [MB]
};

}  // namespace traverse::gui
