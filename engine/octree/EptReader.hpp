#pragma once
// Reads an Entwine Point Tile folder (ept.json, ept-hierarchy/*.json, ept-data/*.bin):
// its description, the node list with bounds and point counts, one node's points, and a
// query by box and depth. Written by Traverse or by another tool (Entwine, PDAL): fields and
// dimensions it does not know are named in warnings() and skipped.
//
// Damage is local: a hierarchy page that is missing or broken drops its subtree with a
// warning; a tile that is missing, truncated or too long is an error for that node only
// (query() names it in `problems` and returns the other nodes' points).
// Threading: after open(), every const method may run on any thread at once (readNode opens
// its own file), so a viewer can load nodes off its UI thread.
#include <cstdint>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "octree/EptFormat.hpp"

namespace traverse::octree {

struct EptNode {
  EptKey key;
  std::int64_t points = 0;  // from the hierarchy
  Bounds bounds;            // the node's cube [m]
};

struct EptQuery {
  Bounds box;         // world box [m]; empty: everything
  int maxDepth = -1;  // deepest level read; -1: all
};

struct EptQueryResult {
  PointCloud cloud;                   // the points inside the box, origin at the cube's centre
  std::size_t nodesRead = 0;
  std::vector<std::string> problems;  // one sentence per node that could not be read
};

class EptReader {
 public:
  // `path`: the EPT folder or its ept.json. Warnings also go to progress.warn().
  static Result<EptReader> open(const std::string& path, const Progress& progress = Progress::none());

  const EptInfo& info() const { return info_; }
  const std::vector<EptNode>& nodes() const { return nodes_; }  // by depth, then key
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::uint64_t hierarchyPoints() const;  // the sum of the nodes' counts
  int depth() const;                      // deepest node's depth; -1 without nodes
  const EptNode* find(const EptKey& key) const;
  // GPS time subtracted from GpsTime so that PointCloud::time (float) keeps its precision [s].
  double timeBase() const { return timeBase_; }

  Result<PointCloud> readNode(const EptKey& key) const;
  Result<EptQueryResult> query(const EptQuery& q, const Progress& progress = Progress::none()) const;

 private:
  // ept-data/KEY.bin of `node` when its size is the hierarchy's count of points (else the
  // error readNode reports).
  Result<std::string> tileFile(const EptNode& node) const;

  std::string dir_;
  EptInfo info_;
  std::vector<EptNode> nodes_;
  std::vector<std::string> warnings_;
  double timeBase_ = 0.0;
};

// Bytes in memory (ept.json, hierarchy, tile) through the same parsers: the fuzz target.
// Fails on the first error; the points decoded come back.
Result<PointCloud> readEptBuffers(const std::string& eptJson, const std::string& hierarchyJson,
                                  const std::uint8_t* tile, std::size_t tileSize);

// The `traverse info` text for an EPT folder.
Result<std::string> describeEpt(const std::string& path);

}  // namespace traverse::octree
