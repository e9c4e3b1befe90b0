#pragma once
// The parts of the EPT builder (private to engine/octree): the point record layout, the
// octree geometry on normalised coordinates, buffered appends, the streaming splitter and
// the in-memory subtree build.
//
// Normalised coordinates: each axis of the cube maps to [0, 2^32) as a uint32, so the node
// of a point at depth d is its top d bits and its grid cell in that node the next log2(span)
// bits; the deepest level is therefore 32 - log2(span).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "octree/EptFormat.hpp"

namespace traverse::octree::build {

using Norm = std::array<std::uint32_t, 3>;

// The record of one point: X Y Z int32, Intensity uint16, then the optional dimensions.
struct Layout {
  bool label = false, time = false, color = false;
  std::size_t size = 14;
  std::size_t offLabel = 0, offTime = 0, offColor = 0;
  double scale = 0.0001;           // [m]
  Eigen::Vector3d offset{0, 0, 0};  // [m], the cube's centre
  double halfUnits = 1.0;          // the cube's half edge in scale units
  double timeBase = 0.0;           // [s] added to the cloud's time to give GpsTime

  static Layout make(std::uint32_t fields);
  std::vector<EptDimension> schema() const;
  void encode(const PointCloud& cloud, std::size_t i, std::uint8_t* rec) const;
  Norm normalise(const std::uint8_t* rec) const;
};

struct Geometry {
  int spanBits = 7;   // log2(span)
  int maxDepth = 25;  // 32 - spanBits
  // Node position at depth d along one axis.
  static std::uint64_t nodeCoord(std::uint32_t n, int d) {
    return d == 0 ? 0 : static_cast<std::uint64_t>(n) >> (32 - d);
  }
  // Cell along one axis at depth d, counted from the corner of the depth-`d0` node holding it.
  std::uint64_t cellFrom(std::uint32_t n, int d, int d0) const {
    const std::uint64_t cells = std::uint64_t(1) << (spanBits + d - d0);
    return (static_cast<std::uint64_t>(n) >> (32 - d - spanBits)) & (cells - 1);
  }
};

// Appends to a file through a buffer; the file is opened only to flush, so hundreds of them
// can be open at once without file handles.
class Appender {
 public:
  Appender(std::string path, std::size_t capacity) : path_(std::move(path)), capacity_(capacity) {}
  void append(const std::uint8_t* data, std::size_t n);
  Status flush();
  std::uint64_t records() const { return records_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::size_t capacity_;
  std::vector<std::uint8_t> buf_;
  std::uint64_t records_ = 0;
  bool failed_ = false;
};

struct NodeCount {
  EptKey key;
  std::uint64_t points = 0;
};

struct Bucket {
  EptKey key;
  std::string path;
  std::uint64_t points = 0;
};

struct Context {
  Layout layout;
  Geometry geometry;
  std::string dataDir;   // ept-data/
  std::string spillDir;  // scratch files
};

// Keeps points at the levels root.d .. root.d + levels - 1 (first free cell wins, appended to
// the node's tile) and spills the rest by their node at depth root.d + levels.
class Splitter {
 public:
  Splitter(const Context& ctx, const EptKey& root, int levels);
  ~Splitter();
  void add(const std::uint8_t* rec);
  // Flushes everything; the kept nodes and the non-empty buckets come back in key order.
  Status finish(std::vector<NodeCount>& nodes, std::vector<Bucket>& buckets);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Builds the subtree of `bucket` in memory from its spilled records: tiles written, their
// counts appended to `nodes`.
Status buildInMemory(const Context& ctx, const Bucket& bucket, std::vector<NodeCount>& nodes,
                     std::size_t& deepest, const Progress& progress);

Status writeWholeFile(const std::string& path, const std::uint8_t* data, std::size_t size);

}  // namespace traverse::octree::build
