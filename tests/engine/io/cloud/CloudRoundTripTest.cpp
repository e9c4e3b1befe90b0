// Write-then-read round trips for every writer, the LAS->PLY->PCD->LAS conversion chain,
// streaming writes with patched counts, cancellation and atomic (.part) writes.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "CloudTestUtil.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"
#include "io/cloud/CloudWriter.hpp"

namespace traverse {
namespace {

const Eigen::Vector3d kUtm(500123.0, 5400456.0, 312.0);  // a UTM-like site origin

struct Tolerance {
  double position;
  bool exactFields;
};

void expectSamePoints(const PointCloud& a, const PointCloud& b, std::uint32_t fields, Tolerance t) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d d = a.world(i) - b.world(i);
    ASSERT_LT(d.cwiseAbs().maxCoeff(), t.position) << "point " << i;
  }
  auto same = [&](CloudField f, const auto& x, const auto& y) {
    if (!(fields & f)) return;
    ASSERT_EQ(x.size(), y.size()) << "field " << f;
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(x[i], y[i]) << "field " << f << " point " << i;
  };
  same(kIntensity, a.intensity, b.intensity);
  same(kRing, a.ring, b.ring);
  same(kTime, a.time, b.time);
  same(kPoseId, a.poseId, b.poseId);
  same(kLabel, a.label, b.label);
  same(kPlaneId, a.planeId, b.planeId);
  same(kScalar, a.scalar, b.scalar);
  same(kColor, a.color, b.color);
}

constexpr std::uint32_t kAll = kIntensity | kRing | kTime | kPoseId | kLabel | kPlaneId | kScalar | kColor;

class TableRoundTrip : public ::testing::TestWithParam<std::tuple<const char*, bool, bool>> {};

TEST_P(TableRoundTrip, PreservesEveryField) {
  const auto [ext, binary, utm] = GetParam();
  const PointCloud cloud = test::makeRoomCloud(20000, utm ? kUtm : Eigen::Vector3d::Zero());
  const std::string path = test::scratchDir() + "/room" + ext;
  CloudWriteOptions o;
  o.binary = binary;
  ASSERT_TRUE(writeCloudFile(path, cloud, o).ok());
  auto back = readCloudFile(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->fields(), kAll);
  EXPECT_EQ(back->scalarName, "distance");
  // float positions at a zero origin are exact; doubles keep 1e-6 m at UTM coordinates.
  expectSamePoints(cloud, *back, kAll, {utm ? 1e-4 : 1e-6, true});
  auto info = probeCloudFile(path);
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info->pointCount, cloud.size());
  EXPECT_FALSE(std::filesystem::exists(path + ".part"));
}

INSTANTIATE_TEST_SUITE_P(Formats, TableRoundTrip,
                         ::testing::Combine(::testing::Values(".ply", ".pcd"), ::testing::Bool(),
                                            ::testing::Bool()));

class LasRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(LasRoundTrip, KeepsPositionsToScaleAndLasFields) {
  const int minor = GetParam();
  PointCloud cloud = test::makeRoomCloud(20000, kUtm);
  for (auto& l : cloud.label) l = static_cast<std::uint16_t>(l % 32);
  const std::string path = test::scratchDir() + "/room.las";
  CloudWriteOptions o;
  o.lasVersionMinor = minor;
  ASSERT_TRUE(writeCloudFile(path, cloud, o).ok());
  auto info = probeCloudFile(path);
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info->formatDetail, minor == 4 ? "LAS 1.4 point format 7" : "LAS 1.2 point format 3");
  EXPECT_EQ(info->pointCount, cloud.size());
  const Bounds b = cloud.bounds();
  for (int k = 0; k < 3; ++k) {  // header bounds are the quantized extremes
    EXPECT_NEAR(info->bounds.min[k], b.min[k], 0.0005 + 1e-9);
    EXPECT_NEAR(info->bounds.max[k], b.max[k], 0.0005 + 1e-9);
  }
  auto back = readCloudFile(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  expectSamePoints(cloud, *back, kIntensity | kTime | kLabel | kColor, {0.0005 + 1e-4, true});
  // LAS 1.4 point formats 6-10 keep the legacy 32-bit count at zero; 1.2 uses only it.
  const auto bytes = test::readBytes(path);
  std::uint32_t legacy = 0;
  std::memcpy(&legacy, bytes.data() + 107, 4);
  EXPECT_EQ(legacy, minor == 4 ? 0u : cloud.size());
  EXPECT_EQ(bytes.size(), (minor == 4 ? 375u : 227u) + cloud.size() * (minor == 4 ? 36u : 34u));
  // The independent reader sees the same count and bounds.
  const auto ref = test::lasReference(path);
  ASSERT_FALSE(ref.empty());
  EXPECT_EQ(ref.at("count"), static_cast<double>(cloud.size()));
  EXPECT_NEAR(ref.at("min_x"), info->bounds.min.x(), 1e-6);
  EXPECT_NEAR(ref.at("max_z"), info->bounds.max.z(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Versions, LasRoundTrip, ::testing::Values(2, 4));

TEST(XyzRoundTrip, KeepsPositionsAndIntensityToSixDecimals) {
  PointCloud cloud = test::makeRoomCloud(5000, kUtm);
  cloud.setFields(kIntensity);
  for (auto& v : cloud.intensity) v += 0.25f;
  for (const char* ext : {".xyz", ".csv"}) {
    const std::string path = test::scratchDir() + "/room" + ext;
    ASSERT_TRUE(writeCloudFile(path, cloud).ok());
    auto back = readCloudFile(path);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->fields(), static_cast<std::uint32_t>(kIntensity));
    expectSamePoints(cloud, *back, kIntensity, {1e-4, true});
  }
}

TEST(XyzReader, HeaderCommentsAndSeparators) {
  const std::string path = test::scratchDir() + "/pts.csv";
  std::ofstream(path) << "# exported\n// by hand\nX;Y;Z;Intensity;R;G;B\n"
                         "1.5;2.5;3.5;10;255;0;7\n"
                         "# a comment in between\n"
                         "-1;-2;-3;20;1;2;3\n";
  auto c = readCloudFile(path);
  ASSERT_TRUE(c.ok()) << c.error().message;
  ASSERT_EQ(c->size(), 2u);
  EXPECT_EQ(c->fields(), static_cast<std::uint32_t>(kIntensity | kColor));
  EXPECT_FLOAT_EQ(c->positions[1].z(), -3.0f);
  EXPECT_EQ(c->intensity[1], 20.0f);
  EXPECT_EQ(c->color[0], (Rgb{255, 0, 7}));
  const std::string ws = test::scratchDir() + "/pts.txt";
  std::ofstream(ws) << "1 2 3\n4\t5   6\n7,8,9\n";
  auto w = readCloudFile(ws);
  ASSERT_TRUE(w.ok()) << w.error().message;
  ASSERT_EQ(w->size(), 3u);
  EXPECT_FLOAT_EQ(w->positions[2].x(), 7.0f);
}

TEST(ConvertChain, LasToPlyToPcdToLasKeepsPointsWithinOneMillimetre) {
  const std::string dir = test::scratchDir();
  const std::string src = test::realData("pointcloud/las/test1_4.las");
  ASSERT_TRUE(convertCloudFile(src, dir + "/a.ply").ok());
  ASSERT_TRUE(convertCloudFile(dir + "/a.ply", dir + "/b.pcd").ok());
  CloudWriteOptions v12;
  v12.lasVersionMinor = 2;
  Status s = convertCloudFile(dir + "/b.pcd", dir + "/c.las", v12);
  ASSERT_TRUE(s.ok()) << s.error().message;
  auto a = readCloudFile(src);
  auto c = readCloudFile(dir + "/c.las");
  ASSERT_TRUE(a.ok() && c.ok());
  ASSERT_EQ(a->size(), c->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    ASSERT_LT((a->world(i) - c->world(i)).cwiseAbs().maxCoeff(), 0.001) << i;
    ASSERT_EQ(a->intensity[i], c->intensity[i]);
    ASSERT_EQ(a->label[i], c->label[i]);
  }
}

TEST(CloudWriter, StreamsChunksAndPatchesCounts) {
  const PointCloud cloud = test::makeRoomCloud(25000, Eigen::Vector3d::Zero());
  for (const char* ext : {".ply", ".pcd", ".las"}) {
    const std::string path = test::scratchDir() + "/stream" + ext;
    CloudWriter w;
    ASSERT_TRUE(w.open(path, cloud.fields()).ok());
    std::size_t chunks = 0;
    for (std::size_t at = 0; at < cloud.size(); at += 7000, ++chunks) {
      PointCloud part;
      for (std::size_t i = at; i < std::min(cloud.size(), at + 7000); ++i) part.pushFrom(cloud, i);
      ASSERT_TRUE(w.write(part).ok());
    }
    EXPECT_TRUE(std::filesystem::exists(path + ".part"));
    EXPECT_FALSE(std::filesystem::exists(path));
    ASSERT_TRUE(w.close().ok());
    EXPECT_FALSE(std::filesystem::exists(path + ".part"));
    auto info = probeCloudFile(path);
    ASSERT_TRUE(info.ok()) << info.error().message;
    EXPECT_EQ(info->pointCount, cloud.size()) << ext;
    EXPECT_EQ(chunks, 4u);
  }
}

TEST(CloudWriter, AbandonedWriteLeavesNoFile) {
  const std::string path = test::scratchDir() + "/gone.ply";
  {
    CloudWriter w;
    ASSERT_TRUE(w.open(path, 0).ok());
    ASSERT_TRUE(w.write(test::makeRoomCloud(100, Eigen::Vector3d::Zero())).ok());
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".part"));
}

TEST(CloudWriter, EmptyCloudIsAValidFile) {
  for (const char* ext : {".ply", ".pcd", ".las"}) {
    const std::string path = test::scratchDir() + "/empty" + ext;
    ASSERT_TRUE(writeCloudFile(path, PointCloud{}).ok()) << ext;
    auto c = readCloudFile(path);
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(c->size(), 0u);
  }
}

TEST(Progress, CancelStopsReadingAndConversion) {
  const PointCloud cloud = test::makeRoomCloud(300000, Eigen::Vector3d::Zero());
  const std::string dir = test::scratchDir();  // (each call empties the folder)
  const std::string path = dir + "/big.ply";
  ASSERT_TRUE(writeCloudFile(path, cloud).ok());
  double last = -1;
  Progress p([&](double f, const std::string&) { last = f; });
  auto ok = readCloudFile(path, p);
  ASSERT_TRUE(ok.ok());
  EXPECT_DOUBLE_EQ(last, 1.0);
  Progress cancelled;
  cancelled.cancel();
  auto r = readCloudFile(path, cancelled);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::Cancelled);
  Status c = convertCloudFile(path, dir + "/out.las", {}, cancelled);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().kind, ErrorKind::Cancelled);
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.las"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.las.part"));
}

TEST(PlyReader, BigEndianAndFacesAndAliases) {
  // A mesh-style PLY: a face element with list properties BEFORE the vertices, int8..float64
  // aliases, CloudCompare's scalar_Intensity, big-endian bytes.
  std::string h = "ply\nformat binary_big_endian 1.0\ncomment made by a test\n"
                  "element face 2\nproperty list uchar int vertex_indices\n"
                  "element vertex 3\nproperty float64 x\nproperty float64 y\nproperty float32 z\n"
                  "property uint8 red\nproperty uint8 green\nproperty uint8 blue\n"
                  "property float scalar_Intensity\nproperty int16 extra\nend_header\n";
  std::vector<std::uint8_t> bytes(h.begin(), h.end());
  auto be = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    for (std::size_t i = 0; i < n; ++i) bytes.push_back(b[n - 1 - i]);
  };
  for (int f = 0; f < 2; ++f) {
    bytes.push_back(3);
    for (std::int32_t k = 0; k < 3; ++k) be(&k, 4);
  }
  for (int i = 0; i < 3; ++i) {
    const double x = 700000.25 + i, y = 4000000.375 - i;
    const float z = 10.0f * static_cast<float>(i), in = 0.5f + static_cast<float>(i);
    const std::int16_t e = static_cast<std::int16_t>(-i);
    be(&x, 8);
    be(&y, 8);
    be(&z, 4);
    bytes.push_back(static_cast<std::uint8_t>(10 * i));
    bytes.push_back(20);
    bytes.push_back(30);
    be(&in, 4);
    be(&e, 2);
  }
  const std::string path = test::scratchDir() + "/mesh.ply";
  test::writeBytes(path, bytes);
  auto c = readCloudFile(path);
  ASSERT_TRUE(c.ok()) << c.error().message;
  ASSERT_EQ(c->size(), 3u);
  EXPECT_EQ(c->origin, Eigen::Vector3d(700000.0, 4000000.0, 0.0));  // from the first point
  EXPECT_NEAR(c->world(2).x(), 700002.25, 1e-6);
  EXPECT_NEAR(c->world(2).y(), 3999998.375, 1e-6);
  EXPECT_EQ(c->intensity[2], 2.5f);
  EXPECT_EQ(c->color[1], (Rgb{10, 20, 30}));
  EXPECT_EQ(c->scalarName, "extra");
  EXPECT_EQ(c->scalar[2], -2.0f);
}

}  // namespace
}  // namespace traverse
