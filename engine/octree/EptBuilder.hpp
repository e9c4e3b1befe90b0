#pragma once
// Builds an Entwine Point Tile octree (EPT 1.0.0, binary tiles, JSON hierarchy) from point
// cloud files, streaming, in bounded memory:
//   1. bounds and counts: from the header where the format has them (LAS), else one
//      streamed read;
//   2. one streamed read: each point is kept at the coarsest of the top `topLevels` levels
//      whose grid cell (span^3 cells per node) is still free and appended to that node's tile;
//      the others are spilled, by their node at depth `topLevels`, into bucket files;
//   3. each bucket is built into its subtree in memory on `workers` threads (a bucket too big
//      for its share of the budget is split once more by streaming, like step 2).
// Cost: O(points x depth); memory: the budget (`memoryMb`), of which the reader's chunks and
// the spill buffers take a fixed ~150 MB. Deterministic: the same inputs and settings give
// the same tiles on any thread count (points of a node in input order, first come first kept).
//
// Schema: X Y Z int32 with scale `scale` [m] and the cube's centre as offset, Intensity
// uint16, then Classification uint8, GpsTime double and Red Green Blue uint16 (the 8-bit
// value times 257) when any input has labels, times or colours.
#include <cstdint>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::octree {

struct IndexSettings {
  std::size_t memoryMb = 2048;  // peak memory budget [MB], >= 256
  int span = 128;               // grid cells along a node's edge: a power of 2, 16..1024
  double scale = 0.0001;        // coordinate resolution [m] (coarser when the cube needs it)
  int workers = 2;              // threads building buckets
  int topLevels = 3;            // levels kept while streaming (8^topLevels buckets), 1..3
  std::size_t maxBucketPoints = 0;  // buckets built in memory up to this size; 0: from the budget
  std::size_t hierarchyPageNodes = 20000;  // above this many nodes the hierarchy is paged at
                                           // depth topLevels (one file per subtree there)
  Status validate() const;
};

struct IndexReport {
  std::uint64_t points = 0;
  std::size_t nodes = 0;
  int depth = 0;               // deepest node's depth
  Bounds bounds;               // the points' tight box [m]
  Bounds cube;                 // the octree's cube [m]
  double scale = 0.0;          // resolution used [m]
  std::size_t largestBucket = 0;   // points in the biggest bucket built in memory
  std::size_t bucketsSplit = 0;    // buckets split again because they exceeded the budget
  double seconds = 0.0;
};

// `inputs`: PLY, PCD, LAS or XYZ files, or SLAM result folders (their cloud.ply); `outDir`
// must not exist or be empty. On failure or cancel nothing is left in outDir.
Result<IndexReport> buildEpt(const std::vector<std::string>& inputs, const std::string& outDir,
                             const IndexSettings& settings = {},
                             const Progress& progress = Progress::none());

}  // namespace traverse::octree
