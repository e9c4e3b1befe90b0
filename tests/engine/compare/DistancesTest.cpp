// C2C distances and their statistics on the lab-13m scene's reference cloud (13.0 x 5.5 x
// 2.3 m, pillars, windows, furniture): against a brute-force nearest neighbour and an
// independent computation of the statistics, and a known offset measured with each model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "SceneReference.hpp"
#include "compare/DistanceStats.hpp"
#include "compare/Distances.hpp"

namespace traverse {
namespace {

using compare::DistanceModel;

// Every `step`-th point of the reference from `first`, moved by `shift` and with Gaussian
// noise of `sigma` on each axis.
PointCloud every(const PointCloud& ref, std::size_t first, std::size_t step, float sigma,
                 std::uint32_t seed, const Eigen::Vector3f& shift = Eigen::Vector3f::Zero()) {
  PointCloud c;
  c.origin = ref.origin;
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, sigma > 0 ? sigma : 1.0f);
  for (std::size_t i = first; i < ref.size(); i += step) {
    Eigen::Vector3f p = ref.positions[i] + shift;
    if (sigma > 0) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
    c.positions.push_back(p);
  }
  return c;
}

const PointCloud& lab() {
  static const PointCloud ref = test::sceneReference("lab-13m").cloud;
  return ref;
}

TEST(Distances, NearestEqualsBruteForceAndStatisticsToo) {
  ASSERT_GT(lab().size(), 500000u);
  const PointCloud a = every(lab(), 0, 4, 0.0f, 1);    // 148 k points
  const PointCloud b = every(lab(), 7, 24, 0.005f, 2,  // 25 k points, 5 mm noise, 3 cm off
                             Eigen::Vector3f(0.03f, -0.01f, 0.0f));
  std::cout << "A " << a.size() << " points, B " << b.size() << "\n";
  auto d = compare::cloudToCloud(a, b);
  ASSERT_TRUE(d.ok()) << d.error().message;
  ASSERT_EQ(d->distance.size(), b.size());
  EXPECT_EQ(d->beyond, 0u);
  std::vector<float> brute(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    float best = 3e38f;
    for (const auto& p : a.positions) best = std::min(best, (p - b.positions[i]).squaredNorm());
    brute[i] = std::sqrt(best);
  }
  for (std::size_t i = 0; i < b.size(); ++i) ASSERT_EQ(d->distance[i], brute[i]) << i;

  auto s = compare::distanceStatistics(d->distance);
  ASSERT_TRUE(s.ok()) << s.error().message;
  // The statistics computed again from their definitions (DistanceStats.hpp), the plain way.
  std::vector<double> sorted(brute.begin(), brute.end());
  std::sort(sorted.begin(), sorted.end());
  const double n = static_cast<double>(sorted.size());
  double mean = 0, sq = 0;
  for (const double v : sorted) mean += v / n;
  for (const double v : sorted) sq += (v - mean) * (v - mean) / n;
  double ms = 0;
  for (const double v : sorted) ms += v * v / n;
  const std::size_t m = sorted.size();
  const double median = m % 2 ? sorted[m / 2] : 0.5 * (sorted[m / 2 - 1] + sorted[m / 2]);
  EXPECT_NEAR(s->mean, mean, 1e-9);
  EXPECT_NEAR(s->std, std::sqrt(sq), 1e-9);
  EXPECT_NEAR(s->rms, std::sqrt(ms), 1e-9);
  EXPECT_DOUBLE_EQ(s->median, median);
  EXPECT_DOUBLE_EQ(s->max, sorted.back());
  std::vector<std::size_t> hist(100, 0);
  const double width = sorted.back() / 100;
  for (const double v : sorted) ++hist[std::min<std::size_t>(99, std::size_t(std::floor(v / width)))];
  ASSERT_EQ(s->histogram.size(), 100u);
  std::size_t most = 0, greatest = 0;
  const std::size_t significant = std::max<std::size_t>(10, std::size_t(std::ceil(1e-5 * n)));
  for (std::size_t k = 0; k < 100; ++k) {
    EXPECT_EQ(s->histogram[k].count, hist[k]) << "bin " << k;
    EXPECT_NEAR(s->histogram[k].from, k * width, 1e-12);
    if (hist[k] > hist[most]) most = k;
    if (hist[k] >= significant) greatest = k;
  }
  EXPECT_EQ(s->mostPopulated.count, hist[most]);
  EXPECT_NEAR(s->mostPopulated.distance, (most + 1) * width, 1e-12);
  EXPECT_EQ(s->greatest.count, hist[greatest]);
  EXPECT_NEAR(s->greatest.distance, (greatest + 1) * width, 1e-12);
  std::cout << "C2C nearest: mean " << s->mean << " std " << s->std << " median " << s->median
            << " most populated <" << s->mostPopulated.distance << " (" << s->mostPopulated.count
            << ") greatest <" << s->greatest.distance << " (" << s->greatest.count << ")\n";
}

TEST(Distances, SameOnOneAndTwoThreadsAndAcrossOrigins) {
  const PointCloud a = every(lab(), 0, 8, 0.0f, 1);
  PointCloud b = every(lab(), 3, 8, 0.004f, 3);
  compare::DistanceSettings s;
  s.model = DistanceModel::Plane;
  auto two = compare::cloudToCloud(a, b, s);
  s.threads = 1;
  auto one = compare::cloudToCloud(a, b, s);
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_EQ(one->distance, two->distance);
  // Both clouds georeferenced (far origins, B's 12 m from A's): the same distances, up to
  // the float rounding of B's points re-expressed 12 m away (~1 um).
  PointCloud a2 = a, b2 = b;
  const Eigen::Vector3d far(512000.0, 4700000.0, 120.0);
  const Eigen::Vector3f delta(10.0f, -6.0f, 1.5f);
  a2.origin += far;
  b2.origin += far + delta.cast<double>();
  for (auto& p : b2.positions) p -= delta;
  auto moved = compare::cloudToCloud(a2, b2, s);
  ASSERT_TRUE(moved.ok());
  for (std::size_t i = 0; i < b.size(); ++i) {
    ASSERT_NEAR(moved->distance[i], one->distance[i], 1e-5f) << i;
  }
}

// B: other samples of the same building, 1 cm off along the floor's and ceiling's normal.
// The local models measure the offset; the nearest neighbour adds the sampling gap.
TEST(Distances, KnownOffsetOfTheLevelsMeasuredByTheLocalModels) {
  PointCloud levels;
  for (std::size_t i = 0; i < lab().size(); ++i) {
    const float z = lab().positions[i].z() + float(lab().origin.z());
    if (z < 0.005f || z > 2.295f) levels.positions.push_back(lab().positions[i]);
  }
  levels.origin = lab().origin;
  ASSERT_GT(levels.size(), 100000u);
  const PointCloud a = every(levels, 0, 4, 0.0f, 1);
  const PointCloud b = every(levels, 1, 16, 0.0f, 1, Eigen::Vector3f(0, 0, 0.01f));
  for (auto model : {DistanceModel::Nearest, DistanceModel::Plane, DistanceModel::Quadric}) {
    compare::DistanceSettings s;
    s.model = model;
    auto d = compare::cloudToCloud(a, b, s);
    ASSERT_TRUE(d.ok());
    auto st = compare::distanceStatistics(d->distance);
    ASSERT_TRUE(st.ok());
    std::cout << compare::distanceModelName(model) << ": mean " << st->mean << " median "
              << st->median << " std " << st->std << " fallbacks " << d->modelFallbacks << "\n";
    if (model == DistanceModel::Nearest) {
      EXPECT_GT(st->mean, 0.0102);  // the sampling gap adds to the offset
    } else {
      EXPECT_NEAR(st->median, 0.010, 0.0002);
      EXPECT_NEAR(st->mean, 0.010, 0.0005);
    }
  }
}

TEST(Distances, BadInputIsAClearError) {
  PointCloud one;
  one.positions.push_back(Eigen::Vector3f::Zero());
  PointCloud empty;
  EXPECT_FALSE(compare::cloudToCloud(empty, one).ok());
  EXPECT_FALSE(compare::cloudToCloud(one, empty).ok());
  PointCloud nan = one;
  nan.positions.push_back(Eigen::Vector3f(0, std::nanf(""), 0));
  auto r = compare::cloudToCloud(one, nan);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("NaN"), std::string::npos) << r.error().message;
  compare::DistanceSettings s;
  s.modelRadius = -1;
  EXPECT_FALSE(compare::cloudToCloud(one, one, s).ok());
  s = {};
  s.model = DistanceModel::Quadric;
  s.neighbours = 4;
  EXPECT_FALSE(s.validate().ok());
  // A 1-point reference: the nearest distance is exact; a plane falls back to it.
  PointCloud b;
  b.positions = {Eigen::Vector3f(3, 4, 0), Eigen::Vector3f(0, 0, 2)};
  s = {};
  s.model = DistanceModel::Plane;
  auto d = compare::cloudToCloud(one, b, s);
  ASSERT_TRUE(d.ok());
  EXPECT_FLOAT_EQ(d->distance[0], 5.0f);
  EXPECT_FLOAT_EQ(d->distance[1], 2.0f);
  EXPECT_EQ(d->modelFallbacks, 2u);
  s.maxDistance = 3.0;
  d = compare::cloudToCloud(one, b, s);
  ASSERT_TRUE(d.ok());
  EXPECT_TRUE(std::isnan(d->distance[0]));
  EXPECT_EQ(d->beyond, 1u);
  EXPECT_FALSE(compare::distanceStatistics({std::nanf("")}).ok());
}

}  // namespace
}  // namespace traverse
