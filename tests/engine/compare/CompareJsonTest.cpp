// stats.json (the CLI's and the window's) and moving a cloud by a registration.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "compare/CompareJson.hpp"

namespace traverse::compare {
namespace {

TEST(CompareJson, HoldsTheStatisticsAndTheRegistration) {
  CompareReport r;
  r.a = "a.ply";
  r.b = "b.ply";
  r.stats.count = 3;
  r.stats.mean = 0.05;
  r.stats.histogram = {{0.0, 0.1, 3}};
  auto j = nlohmann::json::parse(compareJson(r));
  EXPECT_TRUE(j["registration"].is_null());
  EXPECT_EQ(j["distances"]["model"], "nearest");
  EXPECT_DOUBLE_EQ(j["distances"]["mean"].get<double>(), 0.05);
  EXPECT_EQ(j["distances"]["histogram"][0]["count"], 3);
  Registration reg;
  reg.T_a_b.translation() = Eigen::Vector3d(0.05, 0, 0);
  reg.rmse = 0.004;
  r.registration = reg;
  j = nlohmann::json::parse(compareJson(r));
  EXPECT_DOUBLE_EQ(j["registration"]["T_a_b"][0][3].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(j["registration"]["rmse"].get<double>(), 0.004);
}

TEST(CompareJson, MoveCloudTurnsOffsetsAndMovesTheOrigin) {
  PointCloud c;
  c.origin = {1000, 0, 0};
  c.positions = {Eigen::Vector3f(1, 0, 0)};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0, 0, 1);
  const Eigen::Vector3d expected = T * c.world(0);
  moveCloud(c, T);
  EXPECT_LT((c.world(0) - expected).norm(), 1e-6);
}

}  // namespace
}  // namespace traverse::compare
