#include "octree/EptReader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <iomanip>
#include <set>
#include <sstream>

namespace traverse::octree {
namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxJsonBytes = 256u << 20;

Result<std::string> readText(const fs::path& path, const std::string& shown) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Error::io(shown + " is missing");
  const auto size = fs::file_size(path, ec);
  if (ec) return Error::io("cannot read " + shown + ": " + ec.message());
  if (size > kMaxJsonBytes) return Error::format(shown + " is over 256 MB: not an EPT file");
  std::string text(size, '\0');
  std::FILE* f = std::fopen(path.c_str(), "rb");
  const bool ok = f && std::fread(text.data(), 1, text.size(), f) == text.size();
  if (f) std::fclose(f);
  if (!ok) return Error::io("cannot read " + shown);
  return text;
}

// Fills `bytes` from the start of `path`; false when they cannot all be read.
bool readBytes(const std::string& path, std::vector<std::uint8_t>& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  const bool ok = f && std::fread(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (f) std::fclose(f);
  return ok;
}

bool intersects(const Bounds& a, const Bounds& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

std::string formatCount(std::uint64_t n) {
  std::string s = std::to_string(n);
  for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(std::size_t(i), ",");
  return s;
}

const char* typeText(const EptDimension& d) {
  static const char* const names[3][4] = {{"int8", "int16", "int32", "int64"},
                                          {"uint8", "uint16", "uint32", "uint64"},
                                          {"float", "float", "float", "double"}};
  const int t = d.type == DimType::Signed ? 0 : d.type == DimType::Unsigned ? 1 : 2;
  const int s = d.size == 1 ? 0 : d.size == 2 ? 1 : d.size == 4 ? 2 : 3;
  return names[t][s];
}

// Walks the hierarchy pages from the root; a broken page loses its subtree only.
Status loadHierarchy(const fs::path& dir, std::vector<EptNode>& nodes,
                     std::vector<std::string>& warnings, const Bounds& cube) {
  std::deque<EptKey> pages{EptKey{}};
  std::set<EptKey> seenPages, seenNodes;
  bool rootRead = false;
  while (!pages.empty()) {
    const EptKey page = pages.front();
    pages.pop_front();
    if (!seenPages.insert(page).second) continue;
    const std::string shown = "ept-hierarchy/" + page.name() + ".json";
    auto text = readText(dir / "ept-hierarchy" / (page.name() + ".json"), shown);
    Result<Hierarchy> h = text ? parseHierarchyJson(*text) : Result<Hierarchy>(text.error());
    if (!h) {
      const std::string why = text ? shown + ": " + h.error().message : h.error().message;
      if (!rootRead && page == EptKey{}) return Error::format(why);
      warnings.push_back(why + "; the nodes below " + page.name() + " are left out");
      continue;
    }
    rootRead = true;
    for (const auto& [key, count] : *h) {
      if (count == -1) {
        if (!(key == page)) pages.push_back(key);
        continue;
      }
      if (!seenNodes.insert(key).second) {
        warnings.push_back(shown + " lists node " + key.name() + " again; the first count is kept");
        continue;
      }
      nodes.push_back({key, count, keyBounds(cube, key)});
    }
  }
  std::sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
  return {};
}

}  // namespace

Result<EptReader> EptReader::open(const std::string& path, const Progress& progress) {
  fs::path dir(path);
  std::error_code ec;
  if (dir.filename() == "ept.json") dir = dir.parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec)) return Error::io("no such EPT folder '" + path + "'");
  auto text = readText(dir / "ept.json", "'" + (dir / "ept.json").string() + "'");
  if (!text) return text.error();
  EptReader r;
  r.dir_ = dir.string();
  auto info = parseEptJson(*text, r.warnings_);
  if (!info) return info.error();
  r.info_ = *info;
  TRAVERSE_TRY(loadHierarchy(dir, r.nodes_, r.warnings_, r.info_.bounds));
  const std::uint64_t listed = r.hierarchyPoints();
  if (listed != r.info_.points) {
    r.warnings_.push_back("the hierarchy lists " + formatCount(listed) + " points, ept.json says " +
                          formatCount(r.info_.points));
  }
  const EptNode* root = r.find(EptKey{});
  if (r.info_.find("GpsTime") >= 0 && r.info_.dataType == "binary" && root && root->points > 0) {
    // The time base from the root tile's first point: one record read and decoded, not the tile.
    auto file = r.tileFile(*root);
    std::vector<std::uint8_t> record(r.info_.pointSize());
    auto first = file && readBytes(*file, record)
                     ? decodeBinaryTile(r.info_, record.data(), record.size(), 1, 0.0, *file)
                     : Result<PointCloud>(Error::io("cannot read the root tile"));
    if (first && !first->time.empty()) {
      const double t0 = double(first->time[0]);
      if (std::abs(t0) >= 1e5) r.timeBase_ = std::floor(t0);
    }
  }
  for (const auto& w : r.warnings_) progress.warn(w);
  return r;
}

std::uint64_t EptReader::hierarchyPoints() const {
  std::uint64_t n = 0;
  for (const auto& node : nodes_) n += static_cast<std::uint64_t>(std::max<std::int64_t>(0, node.points));
  return n;
}

int EptReader::depth() const {
  int d = -1;
  for (const auto& n : nodes_) d = std::max(d, n.key.d);
  return d;
}

const EptNode* EptReader::find(const EptKey& key) const {
  auto it = std::lower_bound(nodes_.begin(), nodes_.end(), key,
                             [](const EptNode& n, const EptKey& k) { return n.key < k; });
  return it != nodes_.end() && it->key == key ? &*it : nullptr;
}

Result<PointCloud> EptReader::readNode(const EptKey& key) const {
  const EptNode* node = find(key);
  if (!node) return Error::invalid("node " + key.name() + " is not in the hierarchy");
  if (info_.dataType != "binary") {
    return Error::unsupported("tiles of dataType '" + info_.dataType +
                              "' cannot be read (only binary; LASzip and zstd tiles are not supported)");
  }
  if (node->points == 0) {
    PointCloud empty;
    empty.origin = 0.5 * (info_.bounds.min + info_.bounds.max);
    return empty;
  }
  const std::string shown = "ept-data/" + key.name() + ".bin";
  auto file = tileFile(*node);
  if (!file) return file.error();
  std::vector<std::uint8_t> bytes(std::uint64_t(node->points) * info_.pointSize());
  if (!readBytes(*file, bytes)) return Error::io("cannot read " + shown);
  return decodeBinaryTile(info_, bytes.data(), bytes.size(), node->points, timeBase_, shown);
}

Result<std::string> EptReader::tileFile(const EptNode& node) const {
  const std::string shown = "ept-data/" + node.key.name() + ".bin";
  const fs::path file = fs::path(dir_) / "ept-data" / (node.key.name() + ".bin");
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    return Error::format(shown + " is missing (the hierarchy lists " + formatCount(std::uint64_t(node.points)) +
                         " points there)");
  }
  const auto size = fs::file_size(file, ec);
  const std::uint64_t expected = std::uint64_t(node.points) * info_.pointSize();
  if (ec || size != expected) {
    return Error::format(shown + " holds " + formatCount(size) + " bytes, not the " + formatCount(expected) +
                         " of its " + formatCount(std::uint64_t(node.points)) + " points (" +
                         (size < expected ? "truncated" : "too long") + ")");
  }
  return file.string();
}

Result<EptQueryResult> EptReader::query(const EptQuery& q, const Progress& progress) const {
  EptQueryResult out;
  out.cloud.origin = 0.5 * (info_.bounds.min + info_.bounds.max);
  std::vector<const EptNode*> todo;
  for (const auto& n : nodes_) {
    if (q.maxDepth >= 0 && n.key.d > q.maxDepth) continue;
    if (!q.box.empty() && !intersects(n.bounds, q.box)) continue;
    todo.push_back(&n);
  }
  for (std::size_t i = 0; i < todo.size(); ++i) {
    if (progress.cancelled()) return Error::cancelled();
    progress.report(double(i) / double(todo.size()), "reading tiles");
    auto cloud = readNode(todo[i]->key);
    if (!cloud) {
      out.problems.push_back(cloud.error().message);
      progress.warn(cloud.error().message);
      continue;
    }
    ++out.nodesRead;
    if (q.box.empty()) {
      out.cloud.append(*cloud);
      continue;
    }
    for (std::size_t p = 0; p < cloud->size(); ++p) {
      const Eigen::Vector3d w = cloud->world(p);
      if ((w.array() >= q.box.min.array()).all() && (w.array() <= q.box.max.array()).all()) {
        out.cloud.pushFrom(*cloud, p);
      }
    }
  }
  progress.report(1.0, "reading tiles");
  return out;
}

Result<PointCloud> readEptBuffers(const std::string& eptJson, const std::string& hierarchyJson,
                                  const std::uint8_t* tile, std::size_t tileSize) {
  std::vector<std::string> warnings;
  auto info = parseEptJson(eptJson, warnings);
  if (!info) return info.error();
  auto h = parseHierarchyJson(hierarchyJson);
  if (!h) return h.error();
  std::int64_t expected = -1;
  auto root = h->find(EptKey{});
  if (root != h->end() && root->second >= 0) expected = root->second;
  if (expected >= 0 && info->pointSize() * std::uint64_t(expected) > (std::uint64_t(1) << 32)) {
    return Error::format("hierarchy: the root's point count is impossibly large");
  }
  return decodeBinaryTile(*info, tile, tileSize, expected, 0.0, "0-0-0-0.bin");
}

Result<std::string> describeEpt(const std::string& path) {
  auto r = EptReader::open(path);
  if (!r) return r.error();
  const EptInfo& info = r->info();
  std::ostringstream os;
  os << std::fixed << std::setprecision(3);
  auto box = [&os](const Bounds& b) {
    os << "x " << b.min.x() << " .. " << b.max.x() << ", y " << b.min.y() << " .. " << b.max.y()
       << ", z " << b.min.z() << " .. " << b.max.z() << " m\n";
  };
  os << "path:       " << path << "\n";
  os << "format:     Entwine Point Tile " << info.version << " (" << info.dataType << " tiles, "
     << info.hierarchyType << " hierarchy)\n";
  os << "points:     " << formatCount(info.points) << "\n";
  os << "nodes:      " << formatCount(r->nodes().size()) << ", depth 0-" << r->depth()
     << ", span " << info.span << "\n";
  os << "bounds:     ";
  box(info.boundsConforming);
  os << "cube:       ";
  box(info.bounds);
  os << "schema:     ";
  for (std::size_t i = 0; i < info.schema.size(); ++i) {
    const auto& d = info.schema[i];
    os << (i ? ", " : "") << d.name << " " << typeText(d);
    if (d.scale != 1.0) os << " x" << std::defaultfloat << d.scale << std::fixed;
  }
  os << " (" << info.pointSize() << " bytes per point)\n";
  if (info.srsJson != "{}" && !info.srsJson.empty()) os << "srs:        " << info.srsJson << "\n";
  std::vector<std::uint64_t> perDepth(std::size_t(std::max(0, r->depth() + 1)), 0);
  for (const auto& n : r->nodes()) perDepth[std::size_t(n.key.d)] += std::uint64_t(std::max<std::int64_t>(0, n.points));
  os << "per depth:  ";
  for (std::size_t d = 0; d < perDepth.size(); ++d) os << (d ? ", " : "") << d << ": " << formatCount(perDepth[d]);
  os << "\n";
  for (const auto& w : r->warnings()) os << "warning:    " << w << "\n";
  return os.str();
}

}  // namespace traverse::octree
