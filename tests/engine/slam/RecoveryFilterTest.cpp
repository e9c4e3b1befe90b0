// The filters a lost sweep goes through before re-registration (passthrough, SOR, MLS), on a
// simulated VLP-16 sweep of the corridor-55m building with stray points added: the strays
// go, the building stays, and the kept points lie closer to the reference surfaces.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "../sim/NearestNeighbour.hpp"
#include "sim/Simulator.hpp"
#include "slam/RecoveryFilter.hpp"

namespace traverse::slam {
namespace {

constexpr float kCell = 0.3f;  // [m] NN index cell: distances are exact up to this

TEST(RecoveryFilter, DropsStrayPointsAndBringsTheRestOntoTheSurfaces) {
  auto scene = sim::loadScene("corridor-55m");
  ASSERT_TRUE(scene.ok());
  sim::SimulationSettings settings;
  settings.duration = 2.0;
  settings.seed = 3;
  settings.rig = "backpack-vlp16";
  settings.cameras.enabled = false;
  settings.reference.spacing = 0.015;
  auto session = sim::Session::create(*scene, settings);
  ASSERT_TRUE(session.ok()) << session.error().message;
  auto reference = (*session)->referenceCloud();
  ASSERT_TRUE(reference.ok()) << reference.error().message;
  const test::VoxelIndex index(reference->positions, kCell);

  const auto sweep = (*session)->sweep(8);
  const auto& truth = (*session)->groundTruth();
  auto toWorld = [&](const Eigen::Vector3f& p, float time) -> Eigen::Vector3f {
    const auto pose = truth.at(sweep.startTime + time);
    return (pose->transform() * p.cast<double>()).cast<float>();
  };
  SweepPoints in;
  for (std::size_t i = 0; i < sweep.cloud.size(); ++i) {
    // The organised cloud keeps no-returns as NaN; the SLAM's reader drops them (and the
    // operator within minRange) before anything else.
    if (!sweep.cloud.positions[i].allFinite() || sweep.cloud.positions[i].norm() < 0.8f) continue;
    in.points.push_back(sweep.cloud.positions[i]);
    in.time.push_back(sweep.cloud.time[i]);
  }
  const std::size_t real = in.size();
  // Strays: points in the air of the corridor, each > 0.3 m from every surface.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-6.0f, 6.0f), h(-1.5f, 0.8f);
  std::size_t strays = 0;
  while (strays < 300) {
    const Eigen::Vector3f p(u(rng), 0.3f * u(rng), h(rng));
    if (p.norm() < 1.0f || index.nearest(toWorld(p, 0.0f)) < kCell) continue;
    in.points.push_back(p);
    in.time.push_back(0.0f);
    ++strays;
  }

  RecoveryFilterSettings s;  // the SLAM's defaults
  RecoveryFilterStats stats;
  const SweepPoints out = filterForRecovery(in, s, &stats);
  ASSERT_EQ(out.time.size(), out.size());
  std::size_t straysLeft = 0, realLeft = 0;
  double before = 0, after = 0;
  for (std::size_t i = 0; i < real; ++i) {
    if (in.points[i].norm() <= s.maxRange) before += index.nearest(toWorld(in.points[i], in.time[i]));
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    const float d = index.nearest(toWorld(out.points[i], out.time[i]));
    if (d >= kCell) {
      ++straysLeft;
      continue;
    }
    ++realLeft;
    after += d;
  }
  before /= static_cast<double>(stats.afterPassthrough - strays);
  after /= static_cast<double>(realLeft);
  std::cout << "[ figures  ] " << real << " sweep points + " << strays << " strays: "
            << stats.afterPassthrough << " within " << s.maxRange << " m, " << stats.afterSor
            << " after SOR (" << straysLeft << " strays left), " << stats.projected
            << " projected by MLS; mean distance to the reference " << before << " -> "
            << after << " m\n";
  EXPECT_LE(straysLeft, strays / 10);  // >= 90 % of the strays removed
  EXPECT_GE(realLeft, (stats.afterPassthrough - strays) * 8 / 10);  // <= 20 % of the building
  EXPECT_GT(stats.projected, realLeft / 2);
  EXPECT_LT(after, 0.8 * before);  // MLS takes the range noise off the planes
}

TEST(RecoveryFilter, PassthroughDropsFarPointsAndKeepsTimesWithTheirPoints) {
  SweepPoints in;
  for (int i = 0; i < 50; ++i) {
    in.points.emplace_back(0.1f * static_cast<float>(i), 0.0f, 0.0f);
    in.time.push_back(0.001f * static_cast<float>(i));
  }
  RecoveryFilterSettings s;
  s.maxRange = 2.45;
  s.sorNeighbours = 4;
  s.sorStdDev = 10.0;  // a regular line: nothing is an outlier
  const auto out = filterForRecovery(in, s);
  ASSERT_EQ(out.size(), 25u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_FLOAT_EQ(out.time[i], 0.01f * out.points[i].x());
  }
}

}  // namespace
}  // namespace traverse::slam
