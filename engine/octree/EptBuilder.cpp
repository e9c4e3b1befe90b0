#include "octree/EptBuilder.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <thread>

#include "core/AtomicFile.hpp"
#include "core/Parallel.hpp"
#include "io/cloud/CloudFile.hpp"
#include "octree/EptFormat.hpp"
#include "octree/internal/Build.hpp"

namespace traverse::octree {
namespace {

namespace fs = std::filesystem;
using build::Bucket;
using build::NodeCount;

constexpr std::size_t kChunkPoints = 1 << 18;
constexpr std::size_t kFixedBytes = 160u << 20;  // reader chunks, spill buffers, bit grids

struct Source {
  std::string path;
  CloudFileInfo info;
};

Result<std::string> resolveInput(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error::io("no such file '" + path + "'");
  return cloudPathOf(path);
}

// Pass 1: each source's header, and its bounds (streamed when the header has none).
Result<std::vector<Source>> probeSources(const std::vector<std::string>& inputs, Bounds& bounds,
                                         std::uint64_t& points, const Progress& progress) {
  std::vector<Source> sources;
  for (std::size_t s = 0; s < inputs.size(); ++s) {
    auto path = resolveInput(inputs[s]);
    if (!path) return path.error();
    auto info = probeCloudFile(*path);
    if (!info) return info.error();
    Source src{*path, *info};
    if (src.info.bounds.empty()) {
      std::uint64_t n = 0;
      Bounds b;
      const Progress child = progress.child(double(s) / inputs.size(), double(s + 1) / inputs.size());
      TRAVERSE_TRY(streamCloudFile(*path, [&](const PointCloud& chunk) -> Status {
        for (std::size_t i = 0; i < chunk.size(); ++i) {
          const Eigen::Vector3d w = chunk.world(i);
          if (!w.allFinite()) continue;  // left out in pass 2 too
          b.min = b.min.cwiseMin(w);
          b.max = b.max.cwiseMax(w);
          ++n;
        }
        return {};
      }, kChunkPoints, child));
      src.info.bounds = b;
      src.info.pointCount = n;
    }
    if (!src.info.bounds.empty()) {
      bounds.min = bounds.min.cwiseMin(src.info.bounds.min);
      bounds.max = bounds.max.cwiseMax(src.info.bounds.max);
    }
    points += src.info.pointCount;
    sources.push_back(std::move(src));
  }
  if (points == 0 || bounds.empty()) return Error::invalid("the inputs hold no points to index");
  return sources;
}

// The cube around `bounds`, its resolution and the record layout.
build::Layout makeLayout(const std::vector<Source>& sources, const Bounds& bounds,
                         const IndexSettings& settings, Bounds& cube) {
  std::uint32_t fields = 0;
  for (const auto& s : sources) fields |= s.info.fields;
  build::Layout layout = build::Layout::make(fields);
  const Eigen::Vector3d centre = 0.5 * (bounds.min + bounds.max);
  // Half an edge, padded so that header bounds rounded by a LAS scale still hold every point.
  const double half = std::max(0.5 * (bounds.max - bounds.min).maxCoeff(), 0.5) * 1.001 + 0.01;
  layout.scale = settings.scale;
  while (half / layout.scale > 2.0e9) layout.scale *= 10.0;
  layout.offset = centre;
  layout.halfUnits = half / layout.scale;
  for (const auto& s : sources) {
    if (s.info.timeBase != 0.0) {
      layout.timeBase = s.info.timeBase;
      break;
    }
  }
  cube.min = centre - Eigen::Vector3d::Constant(half);
  cube.max = centre + Eigen::Vector3d::Constant(half);
  return layout;
}

// Pass 2: every point through the top splitter, on two threads: this one reads and encodes
// chunks of records, a second one splits them (a queue of at most two chunks between them,
// so the order, and so the tiles, do not depend on timing).
Status streamSources(const std::vector<Source>& sources, const build::Context& ctx,
                     build::Splitter& splitter, std::uint64_t total, const Progress& progress) {
  std::mutex m;
  std::condition_variable changed;
  std::deque<std::vector<std::uint8_t>> queue;
  bool finished = false;
  std::thread splitting([&] {
    for (;;) {
      std::vector<std::uint8_t> batch;
      {
        std::unique_lock<std::mutex> lock(m);
        changed.wait(lock, [&] { return !queue.empty() || finished; });
        if (queue.empty()) return;
        batch = std::move(queue.front());
        queue.pop_front();
      }
      changed.notify_all();
      for (std::size_t off = 0; off < batch.size(); off += ctx.layout.size) splitter.add(batch.data() + off);
    }
  });
  std::uint64_t done = 0, nonFinite = 0;
  Status status;
  for (const auto& s : sources) {
    status = streamCloudFile(s.path, [&](const PointCloud& chunk) -> Status {
      if (progress.cancelled()) return Error::cancelled();
      std::vector<std::uint8_t> batch(chunk.size() * ctx.layout.size);
      std::size_t kept = 0;
      for (std::size_t i = 0; i < chunk.size(); ++i) {
        if (!chunk.world(i).allFinite()) {
          ++nonFinite;
          continue;
        }
        ctx.layout.encode(chunk, i, batch.data() + kept++ * ctx.layout.size);
      }
      batch.resize(kept * ctx.layout.size);
      {
        std::unique_lock<std::mutex> lock(m);
        changed.wait(lock, [&] { return queue.size() < 2; });
        queue.push_back(std::move(batch));
      }
      changed.notify_all();
      done += chunk.size();
      progress.report(double(done) / double(total), "sorting points into the top levels");
      return {};
    }, kChunkPoints);
    if (!status) break;
  }
  {
    std::lock_guard<std::mutex> lock(m);
    finished = true;
  }
  changed.notify_all();
  splitting.join();
  if (nonFinite) {
    progress.warn(std::to_string(nonFinite) + " points with coordinates that are not finite numbers were left out");
  }
  return status;
}

// Step 3 for one bucket and, if it is too big for memory, the buckets it is split into.
Status buildBucket(const build::Context& ctx, const Bucket& first, std::size_t maxInMemory,
                   std::vector<NodeCount>& nodes, IndexReport& stats, std::mutex& statsMutex,
                   std::atomic<std::uint64_t>& done, std::uint64_t total, const Progress& progress) {
  std::vector<Bucket> todo{first};
  while (!todo.empty()) {
    const Bucket b = todo.back();
    todo.pop_back();
    if (b.points <= maxInMemory) {
      std::size_t deepest = 0;
      TRAVERSE_TRY(build::buildInMemory(ctx, b, nodes, deepest, progress));
      std::lock_guard<std::mutex> lock(statsMutex);
      stats.largestBucket = std::max<std::size_t>(stats.largestBucket, b.points);
    } else {
      build::Splitter split(ctx, b.key, 1);
      std::vector<std::uint8_t> buf(std::size_t(1 << 16) * ctx.layout.size);
      std::FILE* f = std::fopen(b.path.c_str(), "rb");
      if (!f) return Error::io("cannot read the scratch file '" + b.path + "' back");
      std::size_t got = 0;
      while ((got = std::fread(buf.data(), ctx.layout.size, 1 << 16, f)) > 0) {
        for (std::size_t i = 0; i < got; ++i) split.add(buf.data() + i * ctx.layout.size);
      }
      std::fclose(f);
      std::vector<Bucket> more;
      TRAVERSE_TRY(split.finish(nodes, more));
      std::uint64_t spilled = 0;
      for (const auto& m : more) spilled += m.points;
      done += b.points - spilled;
      todo.insert(todo.end(), more.begin(), more.end());
      std::lock_guard<std::mutex> lock(statsMutex);
      ++stats.bucketsSplit;
    }
    std::error_code ec;
    fs::remove(b.path, ec);
    if (b.points <= maxInMemory) done += b.points;
    progress.report(double(done) / double(total), "building subtrees");
  }
  return {};
}

Status writeHierarchy(const std::string& dir, std::vector<NodeCount> nodes, int pageDepth,
                      std::size_t pageNodes) {
  std::sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
  const std::string hdir = dir + "/ept-hierarchy/";
  if (nodes.size() <= pageNodes) {
    Hierarchy h;
    for (const auto& n : nodes) h[n.key] = std::int64_t(n.points);
    return writeFileAtomically(hdir + "0-0-0-0.json", hierarchyJsonText(h));
  }
  // Paged: the root file lists the levels above pageDepth and -1 for each node at pageDepth,
  // whose subtree goes to its own file (which lists that node's count itself).
  Hierarchy root;
  std::map<EptKey, Hierarchy> pages;
  for (const auto& n : nodes) {
    if (n.key.d < pageDepth) {
      root[n.key] = std::int64_t(n.points);
      continue;
    }
    const int up = n.key.d - pageDepth;
    const EptKey page{pageDepth, n.key.x >> up, n.key.y >> up, n.key.z >> up};
    root[page] = -1;
    pages[page][n.key] = std::int64_t(n.points);
  }
  TRAVERSE_TRY(writeFileAtomically(hdir + "0-0-0-0.json", hierarchyJsonText(root)));
  for (const auto& [key, page] : pages) {
    TRAVERSE_TRY(writeFileAtomically(hdir + key.name() + ".json", hierarchyJsonText(page)));
  }
  return {};
}

Status prepareOutput(const std::string& outDir, bool& created) {
  std::error_code ec;
  created = false;
  if (fs::exists(outDir, ec)) {
    if (!fs::is_directory(outDir, ec) || !fs::is_empty(outDir, ec)) {
      return Error::invalid("'" + outDir + "' exists and is not an empty folder: choose a new one");
    }
  } else {
    created = true;
  }
  for (const char* sub : {"ept-data", "ept-hierarchy", "ept-tmp"}) {
    fs::create_directories(fs::path(outDir) / sub, ec);
    if (ec) return Error::io("cannot create '" + (fs::path(outDir) / sub).string() + "': " + ec.message());
  }
  return {};
}

void cleanUp(const std::string& outDir, bool created) {
  std::error_code ec;
  if (created) {
    fs::remove_all(outDir, ec);
    return;
  }
  for (const char* sub : {"ept-data", "ept-hierarchy", "ept-tmp", "ept.json"}) {
    fs::remove_all(fs::path(outDir) / sub, ec);
  }
}

Result<IndexReport> buildAll(const std::vector<std::string>& inputs, const std::string& outDir,
                             const IndexSettings& settings, const Progress& progress) {
  IndexReport report;
  Bounds bounds;
  std::uint64_t total = 0;
  auto sources = probeSources(inputs, bounds, total, progress.child(0.0, 0.15));
  if (!sources) return sources.error();
  Bounds cube;
  build::Context ctx;
  ctx.layout = makeLayout(*sources, bounds, settings, cube);
  ctx.geometry.spanBits = static_cast<int>(std::lround(std::log2(settings.span)));
  ctx.geometry.maxDepth = 32 - ctx.geometry.spanBits;
  ctx.dataDir = outDir + "/ept-data";
  ctx.spillDir = outDir + "/ept-tmp";

  std::vector<NodeCount> nodes;
  std::vector<Bucket> buckets;
  {
    build::Splitter top(ctx, EptKey{}, settings.topLevels);
    TRAVERSE_TRY(streamSources(*sources, ctx, top, total, progress.child(0.15, 0.6)));
    TRAVERSE_TRY(top.finish(nodes, buckets));
  }
  std::uint64_t inTop = 0;
  for (const auto& n : nodes) inTop += n.points;

  const std::size_t budget = settings.memoryMb << 20;
  const std::size_t perWorker = (budget > kFixedBytes ? budget - kFixedBytes : budget / 4) /
                                std::size_t(std::max(1, settings.workers));
  // A bucket in memory: its records, the kept points' tile copy, and per point 12 bytes of
  // normalised coordinates, 16 of sort words and scratch, 8 of index lists.
  const std::size_t perPoint = 2 * ctx.layout.size + 36;
  const std::size_t maxInMemory = settings.maxBucketPoints
                                      ? std::min(settings.maxBucketPoints, perWorker / perPoint)
                                      : perWorker / perPoint;
  std::vector<std::vector<NodeCount>> bucketNodes(buckets.size());
  std::vector<Status> results(buckets.size());
  std::atomic<std::uint64_t> done{inTop};
  std::mutex statsMutex;
  const Progress buildProgress = progress.child(0.6, 0.98);
  parallelFor(buckets.size(), [&](std::size_t i) {
    if (buildProgress.cancelled()) {
      results[i] = Error::cancelled();
      return;
    }
    results[i] = buildBucket(ctx, buckets[i], maxInMemory, bucketNodes[i], report, statsMutex,
                             done, total, buildProgress);
  }, settings.workers);
  for (const auto& r : results) TRAVERSE_TRY(r);
  for (auto& b : bucketNodes) nodes.insert(nodes.end(), b.begin(), b.end());

  EptInfo info;
  info.bounds = cube;
  info.boundsConforming = bounds;
  info.points = 0;
  for (const auto& n : nodes) {
    info.points += n.points;
    report.depth = std::max(report.depth, n.key.d);
  }
  info.schema = ctx.layout.schema();
  info.span = settings.span;
  TRAVERSE_TRY(writeHierarchy(outDir, nodes, settings.topLevels, settings.hierarchyPageNodes));
  std::error_code ec;
  fs::remove_all(ctx.spillDir, ec);
  // ept.json last: a folder without it is not an EPT, so a crash never leaves a half index.
  TRAVERSE_TRY(writeFileAtomically(outDir + "/ept.json", eptJsonText(info)));
  report.points = info.points;
  report.nodes = nodes.size();
  report.bounds = bounds;
  report.cube = cube;
  report.scale = ctx.layout.scale;
  return report;
}

}  // namespace

Status IndexSettings::validate() const {
  if (memoryMb < 256) return Error::invalid("the memory budget must be at least 256 MB");
  if (span < 16 || span > 1024 || (span & (span - 1)) != 0) {
    return Error::invalid("the span must be a power of 2 from 16 to 1024");
  }
  if (!(scale > 0.0) || !std::isfinite(scale)) return Error::invalid("the scale must be > 0 m");
  if (workers < 1) return Error::invalid("at least one worker thread is needed");
  if (topLevels < 1 || topLevels > 3) return Error::invalid("topLevels must be 1, 2 or 3");
  return {};
}

Result<IndexReport> buildEpt(const std::vector<std::string>& inputs, const std::string& outDir,
                             const IndexSettings& settings, const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  if (inputs.empty()) return Error::invalid("give at least one input cloud");
  const auto t0 = std::chrono::steady_clock::now();
  bool created = false;
  TRAVERSE_TRY(prepareOutput(outDir, created));
  auto report = buildAll(inputs, outDir, settings, progress);
  if (!report) {
    cleanUp(outDir, created);
    return report.error();
  }
  report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.report(1.0, "done");
  return report;
}

}  // namespace traverse::octree
