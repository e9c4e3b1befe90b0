#include "octree/internal/Build.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "spatial/RadixSort.hpp"

namespace traverse::octree::build {
namespace {

template <class T>
void put(std::uint8_t* rec, std::size_t off, T v) {
  std::memcpy(rec + off, &v, sizeof v);  // little-endian: every target of Traverse is
}

std::int32_t quantise(double v, double offset, double scale) {
  const double q = std::round((v - offset) / scale);
  return static_cast<std::int32_t>(std::clamp(q, -2147483647.0, 2147483647.0));
}

std::uint16_t toU16(float v) {
  return std::isfinite(v) ? static_cast<std::uint16_t>(std::clamp(std::round(v), 0.0f, 65535.0f)) : 0;
}

std::size_t octantOf(const Norm& n, int d) {  // the child (at depth d + 1) holding n
  const int bit = 31 - d;
  return ((n[0] >> bit) & 1u) | (((n[1] >> bit) & 1u) << 1) | (((n[2] >> bit) & 1u) << 2);
}

}  // namespace

Layout Layout::make(std::uint32_t fields) {
  Layout l;
  l.label = (fields & kLabel) != 0;
  l.time = (fields & kTime) != 0;
  l.color = (fields & kColor) != 0;
  std::size_t off = 14;
  if (l.label) l.offLabel = off, off += 1;
  if (l.time) l.offTime = off, off += 8;
  if (l.color) l.offColor = off, off += 6;
  l.size = off;
  return l;
}

std::vector<EptDimension> Layout::schema() const {
  std::vector<EptDimension> s;
  for (int a = 0; a < 3; ++a) {
    s.push_back({std::string(1, char('X' + a)), DimType::Signed, 4, scale, offset[a]});
  }
  s.push_back({"Intensity", DimType::Unsigned, 2, 1.0, 0.0});
  if (label) s.push_back({"Classification", DimType::Unsigned, 1, 1.0, 0.0});
  if (time) s.push_back({"GpsTime", DimType::Float, 8, 1.0, 0.0});
  if (color) {
    for (const char* c : {"Red", "Green", "Blue"}) s.push_back({c, DimType::Unsigned, 2, 1.0, 0.0});
  }
  return s;
}

void Layout::encode(const PointCloud& cloud, std::size_t i, std::uint8_t* rec) const {
  const Eigen::Vector3d w = cloud.world(i);
  for (int a = 0; a < 3; ++a) put(rec, 4 * std::size_t(a), quantise(w[a], offset[a], scale));
  put(rec, 12, cloud.intensity.empty() ? std::uint16_t{0} : toU16(cloud.intensity[i]));
  if (label) {
    const std::uint16_t v = cloud.label.empty() ? 0 : cloud.label[i];
    put(rec, offLabel, static_cast<std::uint8_t>(std::min<std::uint16_t>(v, 255)));
  }
  if (time) put(rec, offTime, (cloud.time.empty() ? 0.0 : double(cloud.time[i])) + timeBase);
  if (color) {
    const Rgb c = cloud.color.empty() ? Rgb{} : cloud.color[i];
    put(rec, offColor, static_cast<std::uint16_t>(c.r * 257));
    put(rec, offColor + 2, static_cast<std::uint16_t>(c.g * 257));
    put(rec, offColor + 4, static_cast<std::uint16_t>(c.b * 257));
  }
}

Norm Layout::normalise(const std::uint8_t* rec) const {
  Norm n{};
  for (int a = 0; a < 3; ++a) {
    std::int32_t q = 0;
    std::memcpy(&q, rec + 4 * a, 4);
    const double u = (double(q) + halfUnits) / (2.0 * halfUnits) * 4294967296.0;
    n[std::size_t(a)] = static_cast<std::uint32_t>(std::clamp(u, 0.0, 4294967295.0));
  }
  return n;
}

void Appender::append(const std::uint8_t* data, std::size_t n) {
  if (buf_.size() + n > capacity_) (void)flush();  // a failure sticks and finish() reports it
  buf_.insert(buf_.end(), data, data + n);
  ++records_;
}

Status Appender::flush() {
  if (!buf_.empty() && !failed_) {
    std::FILE* f = std::fopen(path_.c_str(), "ab");
    const bool ok = f && std::fwrite(buf_.data(), 1, buf_.size(), f) == buf_.size();
    if (f && std::fclose(f) != 0) failed_ = true;
    failed_ = failed_ || !ok;
  }
  buf_.clear();
  if (failed_) return Error::io("cannot write '" + path_ + "' (disk full or no permission?)");
  return {};
}

Status writeWholeFile(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  bool ok = f && std::fwrite(data, 1, size, f) == size;
  if (f) ok = std::fclose(f) == 0 && ok;
  if (!ok) return Error::io("cannot write '" + path + "' (disk full or no permission?)");
  return {};
}

// ---- streaming splitter ------------------------------------------------------------------

struct Splitter::Impl {
  const Context& ctx;
  EptKey root;
  int levels;  // kept levels; 0 when the root is at the deepest level (everything kept)
  std::vector<std::vector<std::uint64_t>> occupied;   // per kept level, one bit per cell
  std::vector<std::vector<std::unique_ptr<Appender>>> tiles;  // per kept level, per node
  std::vector<std::unique_ptr<Appender>> spills;      // per node at root.d + levels
  std::unique_ptr<Appender> all;                      // deepest level: every point kept

  Impl(const Context& c, const EptKey& r, int l) : ctx(c), root(r) {
    levels = std::max(0, std::min(l, ctx.geometry.maxDepth - root.d));
    for (int j = 0; j < levels; ++j) {
      const std::uint64_t cellsPerAxis = std::uint64_t(1) << (ctx.geometry.spanBits + j);
      occupied.emplace_back((cellsPerAxis * cellsPerAxis * cellsPerAxis + 63) / 64, 0);
      tiles.emplace_back(std::size_t(1) << (3 * j));
    }
    if (levels > 0) {
      spills.resize(std::size_t(1) << (3 * levels));
    } else {
      all = std::make_unique<Appender>(ctx.dataDir + "/" + root.name() + ".bin", 1 << 20);
    }
  }

  // The key at depth root.d + j of the point and its slot among the 8^j nodes there.
  std::pair<EptKey, std::size_t> nodeAt(const Norm& n, int j) const {
    const int d = root.d + j;
    EptKey k{d, std::int64_t(Geometry::nodeCoord(n[0], d)), std::int64_t(Geometry::nodeCoord(n[1], d)),
             std::int64_t(Geometry::nodeCoord(n[2], d))};
    const std::uint64_t m = (std::uint64_t(1) << j) - 1;
    const std::size_t slot = std::size_t(((std::uint64_t(k.x) & m) << (2 * j)) |
                                         ((std::uint64_t(k.y) & m) << j) | (std::uint64_t(k.z) & m));
    return {k, slot};
  }

  void add(const std::uint8_t* rec) {
    if (levels == 0) {
      all->append(rec, ctx.layout.size);
      return;
    }
    const Norm n = ctx.layout.normalise(rec);
    const Geometry& g = ctx.geometry;
    for (int j = 0; j < levels; ++j) {
      const int d = root.d + j;
      const int bitsPerAxis = g.spanBits + j;
      const std::uint64_t cell = (g.cellFrom(n[0], d, root.d) << (2 * bitsPerAxis)) |
                                 (g.cellFrom(n[1], d, root.d) << bitsPerAxis) |
                                 g.cellFrom(n[2], d, root.d);
      std::uint64_t& word = occupied[std::size_t(j)][cell >> 6];
      const std::uint64_t bit = std::uint64_t(1) << (cell & 63);
      if (word & bit) continue;
      word |= bit;
      auto [key, slot] = nodeAt(n, j);
      auto& tile = tiles[std::size_t(j)][slot];
      if (!tile) tile = std::make_unique<Appender>(ctx.dataDir + "/" + key.name() + ".bin", 64 << 10);
      tile->append(rec, ctx.layout.size);
      return;
    }
    auto [key, slot] = nodeAt(n, levels);
    auto& spill = spills[slot];
    if (!spill) spill = std::make_unique<Appender>(ctx.spillDir + "/" + key.name() + ".spill", 128 << 10);
    spill->append(rec, ctx.layout.size);
  }
};

Splitter::Splitter(const Context& ctx, const EptKey& root, int levels)
    : impl_(std::make_unique<Impl>(ctx, root, levels)) {}
Splitter::~Splitter() = default;

void Splitter::add(const std::uint8_t* rec) { impl_->add(rec); }

Status Splitter::finish(std::vector<NodeCount>& nodes, std::vector<Bucket>& buckets) {
  Impl& m = *impl_;
  auto keyOf = [](const Appender& a) {
    const std::string file = a.path().substr(a.path().find_last_of('/') + 1);
    return EptKey::parse(file.substr(0, file.find('.'))).value();
  };
  if (m.all) {
    TRAVERSE_TRY(m.all->flush());
    if (m.all->records()) nodes.push_back({m.root, m.all->records()});
  }
  for (auto& level : m.tiles) {
    for (auto& tile : level) {
      if (!tile) continue;
      TRAVERSE_TRY(tile->flush());
      nodes.push_back({keyOf(*tile), tile->records()});
    }
  }
  for (auto& spill : m.spills) {
    if (!spill) continue;
    TRAVERSE_TRY(spill->flush());
    buckets.push_back({keyOf(*spill), spill->path(), spill->records()});
  }
  std::sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
  std::sort(buckets.begin(), buckets.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
  m.tiles.clear();
  m.spills.clear();
  m.occupied.clear();
  return {};
}

// ---- in-memory subtree -------------------------------------------------------------------

namespace {

struct Subtree {
  const Context& ctx;
  const std::vector<std::uint8_t>& records;
  const std::vector<Norm>& norm;
  std::vector<NodeCount>& nodes;
  const Progress& progress;

  Status writeTile(const EptKey& key, const std::vector<std::uint32_t>& kept) {
    const std::size_t r = ctx.layout.size;
    std::vector<std::uint8_t> tile(kept.size() * r);
    for (std::size_t i = 0; i < kept.size(); ++i) {
      std::memcpy(tile.data() + i * r, records.data() + std::size_t(kept[i]) * r, r);
    }
    nodes.push_back({key, kept.size()});
    return writeWholeFile(ctx.dataDir + "/" + key.name() + ".bin", tile.data(), tile.size());
  }

  // `idx` ascending, so the earliest point of a cell is the one kept.
  Status build(const EptKey& key, std::vector<std::uint32_t> idx) {
    if (progress.cancelled()) return Error::cancelled();
    const Geometry& g = ctx.geometry;
    if (key.d >= g.maxDepth) return writeTile(key, idx);
    std::vector<std::uint64_t> words(idx.size());
    const int b = g.spanBits;
    for (std::size_t i = 0; i < idx.size(); ++i) {
      const Norm& n = norm[idx[i]];
      const std::uint64_t cell = (g.cellFrom(n[0], key.d, key.d) << (2 * b)) |
                                 (g.cellFrom(n[1], key.d, key.d) << b) | g.cellFrom(n[2], key.d, key.d);
      words[i] = (cell << 32) | idx[i];
    }
    idx = {};  // the words hold the indices now; free them before the children are built
    spatial::radixSortBits(words, 32, 3 * b);
    std::vector<std::uint32_t> kept;
    std::array<std::vector<std::uint32_t>, 8> children;
    std::uint64_t last = ~std::uint64_t(0);
    for (const std::uint64_t w : words) {
      const auto i = static_cast<std::uint32_t>(w);
      if ((w >> 32) != last) {
        kept.push_back(i);
        last = w >> 32;
      } else {
        children[octantOf(norm[i], key.d)].push_back(i);
      }
    }
    words = {};
    TRAVERSE_TRY(writeTile(key, kept));
    kept = {};
    for (int o = 0; o < 8; ++o) {
      auto& c = children[std::size_t(o)];
      if (c.empty()) continue;
      std::sort(c.begin(), c.end());
      TRAVERSE_TRY(build(key.child(o), std::move(c)));
    }
    return {};
  }
};

Result<std::vector<std::uint8_t>> readWholeFile(const std::string& path, std::uint64_t bytes) {
  std::vector<std::uint8_t> data(bytes);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  const bool ok = f && std::fread(data.data(), 1, data.size(), f) == data.size();
  if (f) std::fclose(f);
  if (!ok) return Error::io("cannot read the scratch file '" + path + "' back");
  return data;
}

}  // namespace

Status buildInMemory(const Context& ctx, const Bucket& bucket, std::vector<NodeCount>& nodes,
                     std::size_t& deepest, const Progress& progress) {
  auto records = readWholeFile(bucket.path, bucket.points * ctx.layout.size);
  if (!records) return records.error();
  std::vector<Norm> norm(bucket.points);
  for (std::size_t i = 0; i < norm.size(); ++i) {
    norm[i] = ctx.layout.normalise(records->data() + i * ctx.layout.size);
  }
  std::vector<std::uint32_t> idx(bucket.points);
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::uint32_t>(i);
  const std::size_t before = nodes.size();
  Subtree s{ctx, *records, norm, nodes, progress};
  TRAVERSE_TRY(s.build(bucket.key, std::move(idx)));
  for (std::size_t i = before; i < nodes.size(); ++i) {
    deepest = std::max<std::size_t>(deepest, std::size_t(nodes[i].key.d));
  }
  return {};
}

}  // namespace traverse::octree::build
