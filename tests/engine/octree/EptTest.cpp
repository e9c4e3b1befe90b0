// The EPT octree: built from a generated building written to PLY (and from real LAS files),
// read back through EptReader; every input point must come back exactly once (to the
// resolution), inside its node's cube, one per grid cell of its node; queries against brute
// force; damaged tiles, hierarchies and foreign ept.json files.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "BuildingCloud.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"
#include "io/cloud/CloudWriter.hpp"
#include "octree/EptBuilder.hpp"
#include "octree/EptReader.hpp"

namespace traverse::octree {
namespace {

namespace fs = std::filesystem;
using Q = std::array<std::int64_t, 3>;

std::string writeBuilding(const std::string& dir, std::size_t points) {
  const std::string path = dir + "/building.ply";
  CloudWriter w;
  EXPECT_TRUE(w.open(path, kIntensity | kColor | kTime | kLabel).ok());
  test::generateBuilding(points, 50000, 7, [&](const PointCloud& c) { EXPECT_TRUE(w.write(c).ok()); });
  EXPECT_TRUE(w.close().ok());
  return path;
}

Q quantised(const EptInfo& info, const Eigen::Vector3d& w) {
  Q q{};
  for (int a = 0; a < 3; ++a) {
    const auto& d = info.schema[std::size_t(a)];
    q[std::size_t(a)] = std::llround((w[a] - d.offset) / d.scale);
  }
  return q;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string withCommas(std::uint64_t n) {
  std::string s = std::to_string(n);
  for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(std::size_t(i), ",");
  return s;
}

void spit(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

class EptBuild : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(test::processScratchDir("ept_build"));
    ply_ = new std::string(writeBuilding(*dir_, 200000));
    IndexSettings s;
    s.memoryMb = 256;
    s.maxBucketPoints = 6000;  // some buckets exceed it: the split path runs too
    s.topLevels = 2;
    s.span = 32;
    auto r = buildEpt({*ply_}, *dir_ + "/ept", s);
    ASSERT_TRUE(r.ok()) << r.error().message;
    report_ = new IndexReport(*r);
  }
  static std::string* dir_;
  static std::string* ply_;
  static IndexReport* report_;
};
std::string* EptBuild::dir_ = nullptr;
std::string* EptBuild::ply_ = nullptr;
IndexReport* EptBuild::report_ = nullptr;

TEST_F(EptBuild, EveryPointComesBackOnceInsideItsNodeOnePerCell) {
  auto reader = EptReader::open(*dir_ + "/ept");
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  const EptInfo& info = reader->info();
  EXPECT_TRUE(reader->warnings().empty()) << reader->warnings().front();
  EXPECT_EQ(info.points, 200000u);
  EXPECT_EQ(reader->hierarchyPoints(), 200000u);
  EXPECT_GT(report_->bucketsSplit, 0u);
  EXPECT_GT(reader->depth(), 3);
  auto input = readCloudFile(*ply_);
  ASSERT_TRUE(input.ok());
  std::vector<Q> expected, got;
  for (std::size_t i = 0; i < input->size(); ++i) expected.push_back(quantised(info, input->world(i)));
  const double scale = info.schema[0].scale;
  for (const auto& node : reader->nodes()) {
    if (node.key.d > 0) {
      EXPECT_NE(reader->find(node.key.parent()), nullptr) << node.key.name() << " has no parent";
    }
    auto cloud = reader->readNode(node.key);
    ASSERT_TRUE(cloud.ok()) << cloud.error().message;
    ASSERT_EQ(std::int64_t(cloud->size()), node.points);
    ASSERT_TRUE(cloud->has(kIntensity) && cloud->has(kColor) && cloud->has(kTime) && cloud->has(kLabel));
    const Eigen::Vector3d cell = (node.bounds.max - node.bounds.min) / info.span;
    std::set<std::array<std::int64_t, 3>> cells;
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      const Eigen::Vector3d w = cloud->world(i);
      got.push_back(quantised(info, w));
      // Inside the node's cube, to the resolution.
      ASSERT_TRUE(((w.array() >= node.bounds.min.array() - scale).all() &&
                   (w.array() <= node.bounds.max.array() + scale).all()))
          << node.key.name();
      const Eigen::Vector3d c = ((w - node.bounds.min).array() / cell.array()).floor();
      cells.insert({std::int64_t(c.x()), std::int64_t(c.y()), std::int64_t(c.z())});
    }
    // One point per grid cell (points on a cell's edge may round into the next: 1 % slack).
    EXPECT_GE(double(cells.size()), 0.99 * double(cloud->size())) << node.key.name();
  }
  std::sort(expected.begin(), expected.end());
  std::sort(got.begin(), got.end());
  EXPECT_TRUE(expected == got) << "the points read back differ from the input";
}

TEST_F(EptBuild, FieldsSurviveTheRoundTrip) {
  auto reader = EptReader::open(*dir_ + "/ept");
  ASSERT_TRUE(reader.ok());
  auto input = readCloudFile(*ply_);
  ASSERT_TRUE(input.ok());
  // Index the input by quantised position (the generator's points are distinct there).
  std::map<Q, std::size_t> where;
  for (std::size_t i = 0; i < input->size(); ++i) where[quantised(reader->info(), input->world(i))] = i;
  auto all = reader->query({});
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->cloud.size(), input->size());
  std::size_t checked = 0;
  for (std::size_t i = 0; i < all->cloud.size(); i += 97) {
    const std::size_t j = where.at(quantised(reader->info(), all->cloud.world(i)));
    EXPECT_EQ(all->cloud.intensity[i], input->intensity[j]);
    EXPECT_EQ(all->cloud.color[i], input->color[j]);
    EXPECT_EQ(all->cloud.label[i], input->label[j]);
    EXPECT_NEAR(all->cloud.time[i], input->time[j], 1e-5);
    ++checked;
  }
  EXPECT_GT(checked, 2000u);
}

TEST_F(EptBuild, QueryByBoxAndDepthMatchesBruteForce) {
  auto reader = EptReader::open(*dir_ + "/ept");
  ASSERT_TRUE(reader.ok());
  auto input = readCloudFile(*ply_);
  ASSERT_TRUE(input.ok());
  const Bounds all = input->bounds();
  Bounds box;
  box.min = all.min + 0.2 * (all.max - all.min);
  box.max = all.min + 0.55 * (all.max - all.min);
  std::size_t inside = 0;
  for (std::size_t i = 0; i < input->size(); ++i) {
    const Eigen::Vector3d w = input->world(i);
    inside += (w.array() >= box.min.array()).all() && (w.array() <= box.max.array()).all();
  }
  EptQuery q;
  q.box = box;
  auto r = reader->query(q);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->problems.empty());
  // Points within the resolution of the box's faces may fall either way.
  EXPECT_NEAR(double(r->cloud.size()), double(inside), 5.0);
  EXPECT_LT(r->nodesRead, reader->nodes().size());
  q = {};
  q.maxDepth = 2;
  r = reader->query(q);
  ASSERT_TRUE(r.ok());
  std::uint64_t shallow = 0;
  for (const auto& n : reader->nodes()) shallow += n.key.d <= 2 ? std::uint64_t(n.points) : 0;
  EXPECT_EQ(r->cloud.size(), shallow);
  EXPECT_LT(shallow, 200000u);
}

// The viewer reads nodes off its UI thread: two threads reading every node at once get the
// same points as one.
TEST_F(EptBuild, NodesReadFromTwoThreadsAtOnce) {
  auto reader = EptReader::open(*dir_ + "/ept");
  ASSERT_TRUE(reader.ok());
  std::array<std::uint64_t, 2> points{0, 0};
  std::array<double, 2> sums{0, 0};
  std::array<int, 2> failures{0, 0};
  auto work = [&](int t) {
    for (const auto& n : reader->nodes()) {
      auto c = reader->readNode(n.key);
      if (!c) {
        ++failures[std::size_t(t)];
        continue;
      }
      points[std::size_t(t)] += c->size();
      for (const auto& p : c->positions) sums[std::size_t(t)] += double(p.x());
    }
  };
  std::thread other(work, 1);
  work(0);
  other.join();
  EXPECT_EQ(failures[0] + failures[1], 0);
  EXPECT_EQ(points[0], 200000u);
  EXPECT_EQ(points[1], 200000u);
  EXPECT_EQ(sums[0], sums[1]);
}

TEST_F(EptBuild, SameTilesOnOneAndTwoThreads) {
  IndexSettings s;
  s.memoryMb = 256;
  s.maxBucketPoints = 6000;
  s.topLevels = 2;
  s.span = 32;
  s.workers = 1;
  const std::string one = test::scratchDir() + "/one";
  auto r = buildEpt({*ply_}, one, s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(slurp(one + "/ept.json"), slurp(*dir_ + "/ept/ept.json"));
  EXPECT_EQ(slurp(one + "/ept-hierarchy/0-0-0-0.json"), slurp(*dir_ + "/ept/ept-hierarchy/0-0-0-0.json"));
  std::size_t tiles = 0;
  for (const auto& e : fs::directory_iterator(one + "/ept-data")) {
    ASSERT_EQ(slurp(e.path().string()), slurp(*dir_ + "/ept/ept-data/" + e.path().filename().string()))
        << e.path().filename();
    ++tiles;
  }
  EXPECT_EQ(tiles, r->nodes);
  EXPECT_FALSE(fs::exists(one + "/ept-tmp"));
}

TEST_F(EptBuild, DamagedTilesAreErrorsOfTheirNodeOnly) {
  const std::string copy = test::scratchDir() + "/ept";
  fs::copy(*dir_ + "/ept", copy, fs::copy_options::recursive);
  auto reader = EptReader::open(copy);
  ASSERT_TRUE(reader.ok());
  const EptNode victim = reader->nodes()[3];
  fs::resize_file(copy + "/ept-data/" + victim.key.name() + ".bin",
                  std::uintmax_t(victim.points) * reader->info().pointSize() - 5);
  // A hierarchy entry pointing past the files: a node with no tile.
  std::string h = slurp(copy + "/ept-hierarchy/0-0-0-0.json");
  h.insert(1, "\"9-511-511-511\":42,");
  spit(copy + "/ept-hierarchy/0-0-0-0.json", h);
  reader = EptReader::open(copy);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  auto bad = reader->readNode(victim.key);
  ASSERT_FALSE(bad.ok());
  const std::uint64_t bytes = std::uint64_t(victim.points) * reader->info().pointSize();
  EXPECT_EQ(bad.error().message, "ept-data/" + victim.key.name() + ".bin holds " + withCommas(bytes - 5) +
                                     " bytes, not the " + withCommas(bytes) + " of its " +
                                     withCommas(std::uint64_t(victim.points)) + " points (truncated)");
  auto missing = reader->readNode(*EptKey::parse("9-511-511-511"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, "ept-data/9-511-511-511.bin is missing (the hierarchy lists 42 points there)");
  auto all = reader->query({});
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->problems.size(), 2u);
  EXPECT_EQ(all->cloud.size(), 200000u - std::size_t(victim.points));
  ASSERT_EQ(reader->warnings().size(), 1u);  // the hierarchy's sum differs from ept.json's
  EXPECT_NE(reader->warnings()[0].find("the hierarchy lists"), std::string::npos);
}

TEST_F(EptBuild, ForeignFieldsAndDimensionsAreWarningsNotErrors) {
  const std::string copy = test::scratchDir() + "/ept";
  fs::copy(*dir_ + "/ept", copy, fs::copy_options::recursive);
  std::string j = slurp(copy + "/ept.json");
  j.insert(j.find('{') + 1, "\"ticks\": 128, \"myVendorField\": {\"a\": 1},");
  spit(copy + "/ept.json", j);
  auto reader = EptReader::open(copy);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  ASSERT_EQ(reader->warnings().size(), 1u);
  EXPECT_EQ(reader->warnings()[0], "ept.json: fields not in EPT 1.0.0 are ignored (myVendorField, ticks)");
  EXPECT_EQ(reader->query({})->cloud.size(), 200000u);
  // A broken ept.json is one sentence.
  spit(copy + "/ept.json", j.substr(0, j.size() / 2));
  auto broken = EptReader::open(copy);
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.error().message, "ept.json is not valid JSON");
  spit(copy + "/ept.json", "{\"bounds\":[0,0,0,1,1,1],\"points\":1,\"span\":128,\"dataType\":\"binary\","
                           "\"schema\":[{\"name\":\"X\",\"type\":\"signed\",\"size\":3}]}");
  broken = EptReader::open(copy);
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.error().message,
            "ept.json: schema entry 0 ('X') has size 3, impossible for a signed value");
}

TEST_F(EptBuild, AMissingHierarchyPageLosesItsSubtreeOnly) {
  IndexSettings s;
  s.memoryMb = 256;
  s.topLevels = 1;
  s.span = 16;
  s.hierarchyPageNodes = 1000;  // the hierarchy is paged at depth 1
  const std::string out = test::scratchDir() + "/paged";
  auto r = buildEpt({*ply_}, out, s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_GT(r->nodes, 1000u);
  EXPECT_TRUE(fs::exists(out + "/ept-hierarchy/1-0-0-0.json"));
  auto reader = EptReader::open(out);
  ASSERT_TRUE(reader.ok());
  EXPECT_EQ(reader->hierarchyPoints(), 200000u);
  EXPECT_EQ(reader->nodes().size(), r->nodes);
  fs::remove(out + "/ept-hierarchy/1-0-0-0.json");
  reader = EptReader::open(out);
  ASSERT_TRUE(reader.ok());
  EXPECT_LT(reader->hierarchyPoints(), 200000u);
  EXPECT_GT(reader->hierarchyPoints(), 0u);
  EXPECT_EQ(reader->warnings().front(),
            "ept-hierarchy/1-0-0-0.json is missing; the nodes below 1-0-0-0 are left out");
}

TEST(EptIndex, RealLasAndPcdFilesAndASlamResultFolder) {
  const std::string dir = test::scratchDir();
  for (const char* name : {"las/simple.las", "las/test1_4.las", "las/vegetation_1_3.las",
                           "pcd/bun0_ascii.pcd", "pcd/office1_kinect_binary_compressed.pcd"}) {
    const std::string las = test::realData(std::string("pointcloud/") + name);
    auto info = probeCloudFile(las);
    ASSERT_TRUE(info.ok()) << info.error().message;
    auto input = readCloudFile(las);
    ASSERT_TRUE(input.ok());
    const std::string out = dir + "/" + fs::path(name).filename().string();
    auto r = buildEpt({las}, out);
    ASSERT_TRUE(r.ok()) << name << ": " << r.error().message;
    auto reader = EptReader::open(out);
    ASSERT_TRUE(reader.ok());
    // The reader's points: a Kinect cloud's NaN (invalid) pixels are not points.
    EXPECT_EQ(reader->info().points, input->size()) << name;
    EXPECT_LE(input->size(), info->pointCount) << name;
    auto all = reader->query({});
    ASSERT_TRUE(all.ok());
    ASSERT_EQ(all->cloud.size(), input->size()) << name;
    const Bounds a = input->bounds(), b = all->cloud.bounds();
    EXPECT_LT((a.min - b.min).cwiseAbs().maxCoeff(), 1e-4) << name;
    EXPECT_LT((a.max - b.max).cwiseAbs().maxCoeff(), 1e-4) << name;
    if (input->has(kTime)) {
      EXPECT_TRUE(all->cloud.has(kTime)) << name;
    }
  }
  // A SLAM result folder: its cloud.ply is indexed.
  fs::create_directories(dir + "/result");
  writeBuilding(dir + "/result", 5000);
  fs::rename(dir + "/result/building.ply", dir + "/result/cloud.ply");
  auto r = buildEpt({dir + "/result"}, dir + "/result-ept");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->points, 5000u);
}

TEST(EptIndex, BadArgumentsAndCancelLeaveNothing) {
  const std::string dir = test::scratchDir();
  auto r = buildEpt({dir + "/nope.ply"}, dir + "/out");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "no such file '" + dir + "/nope.ply'");
  EXPECT_FALSE(fs::exists(dir + "/out"));
  r = buildEpt({dir}, dir + "/out");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "'" + dir + "' is a folder without cloud.ply (not a SLAM result)");
  const std::string ply = writeBuilding(dir, 20000);
  IndexSettings s;
  s.span = 100;
  EXPECT_EQ(buildEpt({ply}, dir + "/out", s).error().message,
            "the span must be a power of 2 from 16 to 1024");
  Progress cancelled;
  cancelled.cancel();
  r = buildEpt({ply}, dir + "/out", {}, cancelled);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::Cancelled);
  EXPECT_FALSE(fs::exists(dir + "/out"));
  fs::create_directories(dir + "/full");
  spit(dir + "/full/x", "x");
  EXPECT_EQ(buildEpt({ply}, dir + "/full").error().message,
            "'" + dir + "/full' exists and is not an empty folder: choose a new one");
}

// Entwine's own output (potree-core 1.0.7 ships one, version 0.0.0, 16 dimensions): read with
// warnings for its version and the dimensions Traverse skips, every tile whole.
TEST(EptForeign, EntwineOutputShippedWithPotree) {
  std::string root = test::commandOutput("npm root -g 2>/dev/null");
  while (!root.empty() && root.back() == '\n') root.pop_back();
  const std::string ept = root + "/potree-core/data/lion_takanawa_ept_bin";
  ASSERT_TRUE(fs::exists(ept + "/ept.json"))
      << "potree-core@1.0.7 is not installed (npm root -g): run installer/install-deps.sh";
  auto reader = EptReader::open(ept);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  ASSERT_EQ(reader->warnings().size(), 2u);
  EXPECT_EQ(reader->warnings()[0],
            "ept.json: version '0.0.0' is not 1.0.0; read as EPT 1.0.0");
  EXPECT_NE(reader->warnings()[1].find("dimensions Traverse does not use are skipped (ReturnNumber"),
            std::string::npos);
  EXPECT_EQ(reader->info().points, 341989u);
  EXPECT_EQ(reader->hierarchyPoints(), 341989u);
  auto all = reader->query({});
  ASSERT_TRUE(all.ok());
  EXPECT_TRUE(all->problems.empty()) << all->problems.front();
  EXPECT_EQ(all->cloud.size(), 341989u);
  const Bounds b = all->cloud.bounds(), c = reader->info().boundsConforming;
  // Entwine's boundsConforming is rounded outward to whole metres.
  EXPECT_TRUE(((b.min.array() >= c.min.array()).all() && (b.max.array() <= c.max.array()).all()));
  EXPECT_LT((b.min - c.min).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_TRUE(all->cloud.has(kColor) && all->cloud.has(kIntensity) && all->cloud.has(kLabel));
}

}  // namespace
}  // namespace traverse::octree
