// Normals on the simulated lab-13m building's reference with 1.5 cm noise (the known trap:
// a fixed 16-neighbour PCA is narrower than the noise), against the true surface normals of
// the noise-free reference.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "SceneReference.hpp"
#include "filters/Normals.hpp"
#include "spatial/PlaneFit.hpp"
#include "spatial/PointGrid.hpp"

namespace traverse::filters {
namespace {

struct Truth {
  std::vector<Eigen::Vector3f> normal;  // zero where the surface is not flat (edges, corners)
};

// The noise-free reference's plane around each point (6 cm), where it is flat.
Truth trueNormals(const PointCloud& clean) {
  Truth t;
  t.normal.assign(clean.size(), Eigen::Vector3f::Zero());
  const spatial::PointGrid grid(clean.positions, 0.06f);
  std::vector<Eigen::Vector3f> nb;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    nb.clear();
    grid.forEachWithin(clean.positions[i], 0.06f, [&](std::uint32_t j, float) {
      nb.push_back(clean.positions[j]);
    });
    const auto f = spatial::fitPlane(nb);
    if (f.valid() && f.rms() < 1e-3) t.normal[i] = f.normal.cast<float>();
  }
  return t;
}

// The share of wall points (flat, horizontal true normal) whose normal is within 10 degrees.
double wallShareWithin10Degrees(const std::vector<Eigen::Vector3f>& normal, const Truth& truth) {
  std::size_t walls = 0, good = 0;
  const float cos10 = std::cos(10.0f * 3.14159265f / 180.0f);
  for (std::size_t i = 0; i < normal.size(); ++i) {
    const Eigen::Vector3f& t = truth.normal[i];
    if (t.squaredNorm() == 0.0f || std::abs(t.z()) > 0.1f) continue;
    ++walls;
    good += std::abs(normal[i].dot(t)) >= cos10;
  }
  return double(good) / double(std::max<std::size_t>(walls, 1));
}

TEST(Normals, AdaptiveNeighbourhoodsGetNoisyWallsRightWhereSixteenNeighboursDoNot) {
  const PointCloud clean = test::sceneReference("lab-13m").cloud;
  ASSERT_GT(clean.size(), 500000u);
  const Truth truth = trueNormals(clean);
  PointCloud noisy = clean;
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.015f);
  for (auto& p : noisy.positions) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));

  auto report = estimateNormals(noisy, {});
  ASSERT_TRUE(report.ok()) << report.error().message;
  const double adaptive = wallShareWithin10Degrees(noisy.normal, truth);

  // The trap: PCA of the 16 nearest neighbours.
  std::vector<Eigen::Vector3f> k16(noisy.size(), Eigen::Vector3f::Zero());
  {
    const spatial::PointGrid grid(noisy.positions, 0.03f);
    std::vector<std::pair<float, std::uint32_t>> nn;
    for (std::size_t i = 0; i < noisy.size(); i += 1) {
      if (truth.normal[i].squaredNorm() == 0.0f || std::abs(truth.normal[i].z()) > 0.1f) continue;
      grid.kNearest(noisy.positions[i], 16, 1.0f, nn);
      spatial::PlaneMoments m;
      for (const auto& e : nn) m.add(noisy.positions[e.second]);
      const auto f = m.fit();
      if (f.valid()) k16[i] = f.normal.cast<float>();
    }
  }
  const double fixed = wallShareWithin10Degrees(k16, truth);
  std::printf("wall normals within 10 deg at 1.5 cm noise: adaptive %.2f %%, 16 neighbours %.2f %%\n",
              100 * adaptive, 100 * fixed);
  std::printf("points per scale:");
  for (auto c : report->pointsPerScale) std::printf(" %zu", c);
  std::printf("; no flat scale: %zu\n", report->unflat);
  EXPECT_GE(adaptive, 0.95);
  EXPECT_LT(fixed, adaptive - 0.2) << "the fixed neighbourhood should fall into the trap";
}

TEST(Normals, PointTowardsTheSensorThatSawThemOrOutward) {
  PointCloud c = test::sceneReference("lab-13m").cloud;
  const Bounds b = c.bounds();
  // Two stations inside the building, each seeing the points of its half.
  std::map<std::uint32_t, Eigen::Vector3d> sensors;
  const Eigen::Vector3d mid = (b.min + b.max) / 2.0;
  sensors[4] = {b.min.x() + 0.3 * (b.max.x() - b.min.x()), mid.y(), 1.2};
  sensors[9] = {b.min.x() + 0.7 * (b.max.x() - b.min.x()), mid.y(), 1.2};
  c.setFields(c.fields() | kPoseId);
  for (std::size_t i = 0; i < c.size(); ++i) c.poseId[i] = c.world(i).x() < mid.x() ? 4 : 9;
  auto r = estimateNormals(c, sensors);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->towardsSensors);
  std::size_t with = 0, facing = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.normal[i].squaredNorm() == 0.0f) continue;
    ++with;
    const Eigen::Vector3d toSensor = sensors[c.poseId[i]] - c.world(i);
    facing += c.normal[i].cast<double>().dot(toSensor) > 0;
    ASSERT_NEAR(c.normal[i].norm(), 1.0f, 1e-4f);
  }
  EXPECT_GT(with, c.size() * 99 / 100);
  EXPECT_EQ(facing, with);
  // Without sensors: away from the centre of the cloud's box.
  PointCloud d = test::sceneReference("lab-13m").cloud;
  ASSERT_TRUE(estimateNormals(d, {}).ok());
  const Eigen::Vector3f centre = ((d.bounds().min + d.bounds().max) / 2.0 - d.origin).cast<float>();
  std::size_t outward = 0, count = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d.normal[i].squaredNorm() == 0.0f) continue;
    ++count;
    outward += d.normal[i].dot(d.positions[i] - centre) >= 0;
  }
  EXPECT_EQ(outward, count);
  // Bad input: a pose the list lacks, absurd settings; an empty cloud passes.
  c.poseId[7] = 1234;
  EXPECT_FALSE(estimateNormals(c, sensors).ok());
  NormalSettings bad;
  bad.finestVoxel = -1;
  EXPECT_FALSE(estimateNormals(d, {}, bad).ok());
  PointCloud empty;
  EXPECT_TRUE(estimateNormals(empty, {}).ok());
}

}  // namespace
}  // namespace traverse::filters
