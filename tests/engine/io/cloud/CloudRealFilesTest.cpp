// Reads every real sample cloud and checks counts, bounds and values against the files'
// own headers, PROVENANCE facts and an independent numpy reader of the raw LAS records.
#include <gtest/gtest.h>

#include <cmath>

#include "CloudTestUtil.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse {
namespace {

using test::realData;

void expectBoundsNear(const Bounds& a, const Bounds& b, double tol) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(a.min[k], b.min[k], tol) << "axis " << k;
    EXPECT_NEAR(a.max[k], b.max[k], tol) << "axis " << k;
  }
}

class LasRealFile : public ::testing::TestWithParam<const char*> {};

TEST_P(LasRealFile, MatchesHeaderAndIndependentReader) {
  const std::string path = realData(std::string("pointcloud/las/") + GetParam());
  const auto ref = test::lasReference(path);
  ASSERT_FALSE(ref.empty()) << "las_reference.py failed on " << path;
  auto info = probeCloudFile(path);
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info->format, CloudFormat::Las);
  EXPECT_EQ(info->pointCount, static_cast<std::size_t>(ref.at("count")));
  auto cloud = readCloudFile(path);
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  ASSERT_EQ(cloud->size(), info->pointCount);
  ASSERT_TRUE(cloud->validate().ok());
  // Bounds: the header's, the numpy reader's and ours agree to float-offset precision.
  Bounds refBounds;
  refBounds.min = {ref.at("min_x"), ref.at("min_y"), ref.at("min_z")};
  refBounds.max = {ref.at("max_x"), ref.at("max_y"), ref.at("max_z")};
  expectBoundsNear(cloud->bounds(), refBounds, 1e-3);
  expectBoundsNear(info->bounds, refBounds, 1e-3);
  const Eigen::Vector3d first = cloud->world(0);
  EXPECT_NEAR(first.x(), ref.at("first_x"), 1e-3);
  EXPECT_NEAR(first.y(), ref.at("first_y"), 1e-3);
  EXPECT_NEAR(first.z(), ref.at("first_z"), 1e-3);
  double isum = 0, csum = 0;
  for (float v : cloud->intensity) isum += v;
  for (auto v : cloud->label) csum += v;
  EXPECT_EQ(isum, ref.at("intensity_sum"));
  EXPECT_EQ(csum, ref.at("class_sum"));
  if (ref.count("time_first")) {
    ASSERT_TRUE(cloud->has(kTime));
    EXPECT_NEAR(cloud->time.front() + info->timeBase, ref.at("time_first"), 0.05);
    EXPECT_NEAR(cloud->time.back() + info->timeBase, ref.at("time_last"), 0.05);
  }
  if (ref.count("red_sum")) {
    ASSERT_TRUE(cloud->has(kColor));
    double r = 0, b = 0;
    for (const auto& c : cloud->color) {
      r += c.r;
      b += c.b;
    }
    EXPECT_EQ(r, ref.at("red_sum"));
    EXPECT_EQ(b, ref.at("blue_sum"));
  }
  // Large coordinates keep precision through the double origin.
  if (std::fabs(first.x()) > 1000) {
    EXPECT_GT(cloud->origin.norm(), 1000.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Real, LasRealFile,
                         ::testing::Values("simple.las", "vegetation_1_3.las", "test1_4.las"));

TEST(LasRealFile, HeaderFactsFromProvenance) {
  auto simple = probeCloudFile(realData("pointcloud/las/simple.las"));
  ASSERT_TRUE(simple.ok());
  EXPECT_EQ(simple->pointCount, 1065u);
  EXPECT_EQ(simple->formatDetail, "LAS 1.2 point format 3");
  auto veg = probeCloudFile(realData("pointcloud/las/vegetation_1_3.las"));
  ASSERT_TRUE(veg.ok());
  EXPECT_EQ(veg->pointCount, 10683u);
  EXPECT_EQ(veg->formatDetail, "LAS 1.3 point format 1");
  EXPECT_LT(veg->bounds.max.x(), 0.0);  // local coordinates, negative values
  auto v14 = probeCloudFile(realData("pointcloud/las/test1_4.las"));
  ASSERT_TRUE(v14.ok());
  EXPECT_EQ(v14->pointCount, 1000u);
  EXPECT_EQ(v14->formatDetail, "LAS 1.4 point format 6");
  EXPECT_GT(v14->timeBase, 1e7);  // adjusted GPS time rebased into the float time field
}

TEST(LasRealFile, DescribeNamesHeaderFacts) {
  auto text = describeCloudFile(realData("pointcloud/las/simple.las"));
  ASSERT_TRUE(text.ok()) << text.error().message;
  EXPECT_NE(text->find("points:        1,065"), std::string::npos) << *text;
  EXPECT_NE(text->find("LAS version:   1.2, point format 3"), std::string::npos) << *text;
  EXPECT_NE(text->find("TerraScan"), std::string::npos) << *text;
  EXPECT_NE(text->find("scale:"), std::string::npos);
  EXPECT_NE(text->find("created:"), std::string::npos);
  auto v14 = describeCloudFile(realData("pointcloud/las/test1_4.las"));
  ASSERT_TRUE(v14.ok());
  EXPECT_NE(v14->find("Global Mapper"), std::string::npos) << *v14;
}

TEST(LazFile, GivesUnsupportedWithAdvice) {
  for (const char* f : {"pointcloud/las/simple.laz", "pointcloud/las/autzen_trim.laz"}) {
    auto r = readCloudFile(realData(f));
    ASSERT_FALSE(r.ok()) << f;
    EXPECT_EQ(r.error().kind, ErrorKind::Unsupported);
    EXPECT_NE(r.error().message.find("is LAZ-compressed; this build reads LAS only"),
              std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("laszip or pdal"), std::string::npos);
    EXPECT_FALSE(probeCloudFile(realData(f)).ok());
  }
}

TEST(PcdRealFile, OfficeKinectBinaryCompressed) {
  const std::string path = realData("pointcloud/pcd/office1_kinect_binary_compressed.pcd");
  auto info = probeCloudFile(path);
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info->pointCount, 307200u);
  EXPECT_EQ(info->formatDetail, "PCD 0.7 binary_compressed");
  EXPECT_EQ(info->fields, static_cast<std::uint32_t>(kColor));
  auto cloud = readCloudFile(path);
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  EXPECT_EQ(cloud->size(), 254456u);  // NaN points of the organized cloud skipped
  const Bounds b = cloud->bounds();
  EXPECT_NEAR(b.min.z(), 1.8, 0.05);
  EXPECT_NEAR(b.max.z(), 5.4, 0.1);
  // A real indoor colour image: colours vary, and not all channels are equal.
  std::size_t grey = 0;
  double sum = 0;
  for (const auto& c : cloud->color) {
    grey += (c.r == c.g && c.g == c.b);
    sum += c.r + c.g + c.b;
  }
  EXPECT_LT(grey, cloud->size() / 2);
  EXPECT_GT(sum / (3.0 * cloud->size()), 20.0);
  EXPECT_LT(sum / (3.0 * cloud->size()), 235.0);
}

TEST(PcdRealFile, BunnyAscii) {
  const std::string path = realData("pointcloud/pcd/bun0_ascii.pcd");
  auto cloud = readCloudFile(path);
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  EXPECT_EQ(cloud->size(), 397u);
  // The first data line of the file.
  EXPECT_FLOAT_EQ(cloud->positions[0].x(), 0.0054215998f);
  EXPECT_FLOAT_EQ(cloud->positions[0].y(), 0.11349f);
  EXPECT_FLOAT_EQ(cloud->positions[0].z(), 0.040748999f);
  // PCL's normal_x/y/z are the normals; the first unknown field becomes the generic scalar.
  ASSERT_TRUE(cloud->has(kNormal));
  EXPECT_FLOAT_EQ(cloud->normal[0].x(), -0.16884723f);
  EXPECT_FLOAT_EQ(cloud->normal[0].y(), -0.45159745f);
  EXPECT_FLOAT_EQ(cloud->normal[0].z(), -0.87609947f);
  ASSERT_TRUE(cloud->has(kScalar));
  EXPECT_EQ(cloud->scalarName, "curvature");
  EXPECT_FLOAT_EQ(cloud->scalar[0], 0.0030943851f);
  auto info = probeCloudFile(path);
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info->fileFields.size(), 7u);
  EXPECT_EQ(info->fileFields.back(), "curvature");
  // The Stanford bunny scan is ~15 cm across.
  const Bounds b = cloud->bounds();
  EXPECT_GT(b.max.x() - b.min.x(), 0.1);
  EXPECT_LT(b.max.x() - b.min.x(), 0.2);
}

TEST(PcdRealFile, DescribeScansBoundsAndValidPoints) {
  auto text = describeCloudFile(realData("pointcloud/pcd/office1_kinect_binary_compressed.pcd"));
  ASSERT_TRUE(text.ok()) << text.error().message;
  EXPECT_NE(text->find("points:        307,200 (254,456 valid)"), std::string::npos) << *text;
  EXPECT_NE(text->find("PCD 0.7 binary_compressed"), std::string::npos) << *text;
  EXPECT_NE(text->find("file fields:   x y z rgb"), std::string::npos) << *text;
  EXPECT_NE(text->find("bounds:"), std::string::npos) << *text;
  EXPECT_NE(text->find("size:          1,878,399 bytes"), std::string::npos) << *text;
}

TEST(PcdRealFile, StreamsInBoundedChunks) {
  const std::string path = realData("pointcloud/pcd/office1_kinect_binary_compressed.pcd");
  std::size_t total = 0, chunks = 0, largest = 0;
  Status s = streamCloudFile(
      path,
      [&](const PointCloud& c) -> Status {
        ++chunks;
        total += c.size();
        largest = std::max(largest, c.size());
        return {};
      },
      50000);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(total, 254456u);
  EXPECT_LE(largest, 50000u);
  EXPECT_EQ(chunks, (254456u + 49999u) / 50000u);
}

}  // namespace
}  // namespace traverse
