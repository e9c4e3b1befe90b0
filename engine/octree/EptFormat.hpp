#pragma once
// Entwine Point Tile (EPT 1.0.0) metadata: node keys, the ept.json description, the JSON
// hierarchy and binary tiles, as plain data with parsers and writers (no file access here).
//
// Frames and units: bounds are world coordinates [m] as ept.json stores them, [xmin, ymin,
// zmin, xmax, ymax, zmax]; `bounds` is the octree's cube, `boundsConforming` the data's tight
// box. A node D-X-Y-Z is the cube's octant at depth D with integer position (X, Y, Z) along
// the x, y, z axes (child of D-X-Y-Z: D+1-(2X+a)-(2Y+b)-(2Z+c), a b c in {0, 1}).
// Binary tiles hold the schema's dimensions packed per point, little-endian, no header.
// Parsers take untrusted bytes: every failure is an Error with one sentence, never a crash.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"

namespace traverse::octree {

struct EptKey {
  int d = 0;
  std::int64_t x = 0, y = 0, z = 0;

  std::string name() const;  // "D-X-Y-Z"
  static Result<EptKey> parse(const std::string& text);
  EptKey child(int octant) const;  // octant bit 0 = x, 1 = y, 2 = z
  EptKey parent() const;           // precondition: d > 0
  bool operator<(const EptKey& o) const;
  bool operator==(const EptKey& o) const { return d == o.d && x == o.x && y == o.y && z == o.z; }
};

// The cube of `key` inside the root cube `root` [m].
Bounds keyBounds(const Bounds& root, const EptKey& key);

enum class DimType { Signed, Unsigned, Float };

struct EptDimension {
  std::string name;  // "X", "Intensity", "GpsTime", ...
  DimType type = DimType::Float;
  int size = 8;        // [bytes]: 1, 2, 4 or 8 (float: 4 or 8)
  double scale = 1.0;  // value = raw * scale + offset
  double offset = 0.0;
};

struct EptInfo {
  Bounds bounds;            // the octree cube [m]
  Bounds boundsConforming;  // the points' tight box [m]
  std::string dataType = "binary";  // "binary", "laszip" or "zstandard"
  std::string hierarchyType = "json";
  std::uint64_t points = 0;
  std::vector<EptDimension> schema;
  int span = 128;  // grid cells along each edge of a node
  std::string srsJson = "{}";  // the "srs" object as JSON text
  std::string version = "1.0.0";

  std::size_t pointSize() const;  // bytes per point of a binary tile
  // Index of the dimension `name` in schema, or -1.
  int find(const std::string& name) const;
};

// Parses ept.json. Fields and dimensions EPT does not define (or Traverse does not use)
// are kept and named in `warnings`; missing or malformed required fields are an error.
Result<EptInfo> parseEptJson(const std::string& text, std::vector<std::string>& warnings);
std::string eptJsonText(const EptInfo& info);

// One hierarchy file: key -> point count; -1 marks a key whose subtree is listed in its own
// file ept-hierarchy/KEY.json.
using Hierarchy = std::map<EptKey, std::int64_t>;
Result<Hierarchy> parseHierarchyJson(const std::string& text);
std::string hierarchyJsonText(const Hierarchy& hierarchy);

// Decodes a binary tile of `info`'s schema into a cloud with its origin at the cube's
// centre: X Y Z become positions, Intensity intensity, Classification label, GpsTime time
// (minus `timeBase` [s]), Red Green Blue colour (16-bit values are shifted down to 8 bits
// when any exceeds 255). `expectedPoints` < 0 accepts any whole number of points; otherwise
// a tile of another size is an error naming both counts.
Result<PointCloud> decodeBinaryTile(const EptInfo& info, const std::uint8_t* data,
                                    std::size_t size, std::int64_t expectedPoints,
                                    double timeBase, const std::string& name);
// The CloudField bits of the fields decodeBinaryTile gives a tile of `info`'s schema.
std::uint32_t tileFields(const EptInfo& info);

}  // namespace traverse::octree
