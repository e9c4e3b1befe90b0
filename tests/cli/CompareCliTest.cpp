// `traverse compare` end to end: two samplings of the simulated lab-13m building, B moved by a
// known transform, registered and compared; and the bad inputs the issue lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "CliRun.hpp"
#include "SceneReference.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse {
namespace {

using test::CliRun;
using test::traverseCli;

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

TEST(CompareCli, RegistersAndComparesAMovedBuilding) {
  const std::string dir = test::scratchDir();
  const PointCloud ref = test::sceneReference("lab-13m").cloud;
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = Eigen::AngleAxisd(4.0 * M_PI / 180, Eigen::Vector3d(0.2, 0.1, 1).normalized())
                       .toRotationMatrix();
  truth.translation() = Eigen::Vector3d(0.3, -0.2, 0.05);
  PointCloud a, b;
  a.origin = ref.origin;
  b.origin = truth.inverse() * ref.origin;
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.003f);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (i % 8 == 0) a.positions.push_back(ref.positions[i]);
    if (i % 8 == 3) {
      const Eigen::Vector3d p = truth.inverse() * ref.world(i) - b.origin;
      b.positions.push_back(p.cast<float>() + Eigen::Vector3f(noise(rng), noise(rng), noise(rng)));
    }
  }
  ASSERT_TRUE(writeCloudFile(dir + "/a.ply", a).ok());
  ASSERT_TRUE(writeCloudFile(dir + "/b.ply", b).ok());
  CliRun r = traverseCli({"compare", dir + "/a.ply", dir + "/b.ply", "--out", dir + "/stats.json",
                          "--register", "--model", "plane", "--cloud", dir + "/d.ply"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::cout << r.out;
  std::ifstream in(dir + "/stats.json");
  const auto j = nlohmann::json::parse(in);
  Eigen::Matrix4d T;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) T(row, col) = j["registration"]["T_a_b"][row][col];
  Eigen::Isometry3d got(T);
  const Eigen::Vector3d centre = a.world(a.size() / 2);
  const double angle = Eigen::AngleAxisd((truth.inverse() * got).linear()).angle() * 180 / M_PI;
  const double shift = (got * centre - truth * centre).norm();
  std::cout << "registration error " << angle << " deg, " << shift * 1000 << " mm, rmse "
            << j["registration"]["rmse"] << "\n";
  EXPECT_LT(angle, 0.05);
  EXPECT_LT(shift, 0.001);
  const auto& d = j["distances"];
  // 3 mm of noise on each axis: |N(0, 3 mm)| along a normal averages 2.4 mm; corners and
  // furniture edges, where a local plane does not fit, add to it (measured 3.87 mm).
  EXPECT_GT(d["mean"].get<double>(), 0.0024);
  EXPECT_LT(d["mean"].get<double>(), 0.0050);
  std::size_t total = 0;
  for (const auto& bin : d["histogram"]) total += bin["count"].get<std::size_t>();
  EXPECT_EQ(total, b.size());
  for (const char* key : {"std", "median", "rms"}) EXPECT_TRUE(d.contains(key)) << key;
  EXPECT_TRUE(d["mostPopulated"].contains("count"));
  EXPECT_TRUE(d["greatest"].contains("distance"));
  auto out = readCloudFile(dir + "/d.ply");
  ASSERT_TRUE(out.ok()) << out.error().message;
  ASSERT_EQ(out->size(), b.size());
  EXPECT_EQ(out->scalarName, "distance");
  double mean = 0;
  for (const float v : out->scalar) mean += v;
  EXPECT_NEAR(mean / out->size(), d["mean"].get<double>(), 1e-6);
}

// A real recorded cloud (a Kinect's view of an office, PROVENANCE.md), turned 5 degrees and
// shifted 10 cm: the coarse planes and ICP find the move again. Before the normals were
// widened along the depth camera's quantised rows this stalled at 5.14 degrees.
TEST(CompareCli, RegistersARealKinectOfficeCloudMovedByAKnownTransform) {
  const std::string dir = test::scratchDir();
  auto office = readCloudFile(test::realData("pointcloud/pcd/office1_kinect_binary_compressed.pcd"));
  ASSERT_TRUE(office.ok()) << office.error().message;
  Eigen::Isometry3d T_b_a = Eigen::Isometry3d::Identity();
  T_b_a.linear() = Eigen::AngleAxisd(5.0 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T_b_a.translation() = Eigen::Vector3d(0.08, -0.05, 0.03);
  PointCloud b;
  b.origin = office->origin;
  for (std::size_t i = 0; i < office->size(); ++i) {
    b.positions.push_back((T_b_a * office->world(i) - b.origin).cast<float>());
  }
  ASSERT_TRUE(writeCloudFile(dir + "/a.ply", *office).ok());
  ASSERT_TRUE(writeCloudFile(dir + "/b.ply", b).ok());
  const CliRun r = traverseCli({"compare", dir + "/a.ply", dir + "/b.ply", "--out",
                                dir + "/stats.json", "--register"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir + "/stats.json");
  const auto j = nlohmann::json::parse(in);
  Eigen::Matrix4d T;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) T(row, col) = j["registration"]["T_a_b"][row][col];
  const Eigen::Isometry3d e = T_b_a * Eigen::Isometry3d(T);  // identity when exact
  const Eigen::Vector3d centre = office->world(office->size() / 2);
  const double angle = Eigen::AngleAxisd(e.linear()).angle() * 180 / M_PI;
  const double shift = (e * centre - centre).norm();
  std::cout << "Kinect office: error " << angle << " deg, " << shift * 1000 << " mm, mean "
            << j["distances"]["mean"] << " m\n";
  EXPECT_LT(angle, 0.05);
  EXPECT_LT(shift, 0.001);
  EXPECT_LT(j["distances"]["mean"].get<double>(), 0.001);  // B is A's own points
}

TEST(CompareCli, BadInputGivesOneSentenceAndTheRightExitCode) {
  const std::string dir = test::scratchDir();
  writeText(dir + "/good.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0.5 0.5 0.01\n");
  writeText(dir + "/one.xyz", "0 0 1\n");
  writeText(dir + "/empty.xyz", "");
  // The cloud readers skip points with a NaN coordinate (organised clouds); an infinite one
  // reaches the comparison, which refuses it.
  PointCloud nan;
  nan.positions = {Eigen::Vector3f::Zero(), Eigen::Vector3f(std::nanf(""), 1, 0)};
  ASSERT_TRUE(writeCloudFile(dir + "/nan.ply", nan).ok());
  PointCloud inf;
  inf.positions = {Eigen::Vector3f::Zero(), Eigen::Vector3f(INFINITY, 1, 0)};
  ASSERT_TRUE(writeCloudFile(dir + "/inf.ply", inf).ok());
  const std::string good = dir + "/good.xyz", out = dir + "/s.json";
  struct Case {
    std::vector<std::string> args;
    int code;
  };
  const std::vector<Case> cases = {
      {{"compare", dir + "/empty.xyz", good, "--out", out}, 1},
      {{"compare", good, dir + "/empty.xyz", "--out", out}, 1},
      {{"compare", good, dir + "/inf.ply", "--out", out}, 1},
      {{"compare", dir + "/inf.ply", good, "--out", out}, 1},
      {{"compare", good, dir + "/one.xyz", "--out", out, "--register"}, 1},
      {{"compare", good, dir + "/missing.xyz", "--out", out}, 1},
      {{"compare", good, good, "--out", out, "--max-distance", "-1"}, 2},
      {{"compare", good, good, "--out", out, "--max-correspondence", "-0.5", "--register"}, 2},
      {{"compare", good, good, "--out", out, "--model", "cubic"}, 2},
      {{"compare", good, good, "--out", out, "--bins", "0"}, 2},
      {{"compare", good, good, "--out", out, "--frobnicate"}, 2},
      {{"compare", good, good, "--out", out, "--m3c2", "-0.2,0.1,0.5"}, 2},
      {{"compare", good, good, "--out", out, "--m3c2", "0.2,0.1"}, 2},
      {{"compare", good, good, "--out", out, "--m3c2-cloud", dir + "/m.ply"}, 2},
      {{"compare", good, "--out", out}, 2},
      {{"compare", good, good}, 2},
  };
  for (const auto& c : cases) {
    const CliRun r = traverseCli(c.args);
    EXPECT_EQ(r.code, c.code) << c.args[2] << " " << c.args.back() << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("traverse compare: ", 0), 0u) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args.back();
    std::filesystem::remove(out);
  }
  // A 1-point cloud is still a cloud to measure from or to.
  CliRun r = traverseCli({"compare", dir + "/one.xyz", good, "--out", out, "--model", "plane"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["distances"]["max"].get<double>(), std::sqrt(3.0), 1e-6);  // (1 1 0) to (0 0 1)
  EXPECT_TRUE(j["registration"].is_null());
  r = traverseCli({"compare", good, dir + "/nan.ply", "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream nanIn(out);
  EXPECT_EQ(nlohmann::json::parse(nanIn)["distances"]["points"], 1);  // the NaN point skipped
  EXPECT_EQ(traverseCli({"compare", "--help"}).code, 0);
}

}  // namespace
}  // namespace traverse
