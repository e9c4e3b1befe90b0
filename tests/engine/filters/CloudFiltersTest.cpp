// The cloud filters on the simulated lab-13m building (its dense reference of the visible
// surfaces, with sensor-like noise and stray points added) and on a real VLP-16 capture,
// each checked against a brute-force computation of what the filter promises.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <tuple>

#include "SceneReference.hpp"
#include "TestData.hpp"
#include "filters/CloudFilters.hpp"
#include "sensors/VelodynePcap.hpp"
#include "spatial/PlaneFit.hpp"
#include "spatial/PointGrid.hpp"

namespace traverse::filters {
namespace {

// The lab's reference surfaces, re-based far from the origin as a georeferenced survey is.
const PointCloud& lab() {
  static const PointCloud cloud = [] {
    PointCloud c = test::sceneReference("lab-13m").cloud;
    const Eigen::Vector3d shift(412345.25, 5612345.75, 102.5);
    c.origin += shift;
    return c;
  }();
  return cloud;
}

// The lab with 1 cm Gaussian noise on every point and 1 % stray points in the air of the
// rooms (what a moving sensor sees through dust and edges); `stray` marks those.
struct Noisy {
  PointCloud cloud;
  std::vector<bool> stray;
};
const Noisy& noisyLab() {
  static const Noisy n = [] {
    Noisy out;
    out.cloud = lab();
    std::mt19937 rng(5);
    std::normal_distribution<float> noise(0.0f, 0.01f);
    for (auto& p : out.cloud.positions) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
    out.stray.assign(out.cloud.size(), false);
    const Bounds b = lab().bounds();
    std::uniform_real_distribution<double> ux(b.min.x(), b.max.x()), uy(b.min.y(), b.max.y()),
        uz(b.min.z() + 0.3, b.max.z() - 0.3);
    const std::size_t strays = out.cloud.size() / 100;
    for (std::size_t k = 0; k < strays; ++k) {
      const Eigen::Vector3d w(ux(rng), uy(rng), uz(rng));
      out.cloud.pushFrom(out.cloud, rng() % lab().size());
      out.cloud.positions.back() = (w - out.cloud.origin).cast<float>();
      out.stray.push_back(true);
    }
    return out;
  }();
  return n;
}

// The part of the noisy lab inside a 2 m box at a room corner: small enough for
// brute-force neighbour searches.
PointCloud corner() {
  const Bounds b = lab().bounds();
  const Eigen::Vector3d lo = b.min + Eigen::Vector3d(0.5, 0.5, -1.0);
  return boxFilter(noisyLab().cloud, lo, lo + Eigen::Vector3d(2.0, 2.0, 10.0));
}

std::vector<float> bruteKnnMeans(const std::vector<Eigen::Vector3f>& p, int k) {
  std::vector<float> means(p.size());
  std::vector<float> d;
  for (std::size_t i = 0; i < p.size(); ++i) {
    d.clear();
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (j != i) d.push_back((p[j] - p[i]).squaredNorm());
    }
    std::partial_sort(d.begin(), d.begin() + k, d.end());
    double s = 0;
    for (int m = 0; m < k; ++m) s += std::sqrt(double(d[static_cast<std::size_t>(m)]));
    means[i] = static_cast<float>(s / k);
  }
  return means;
}

// The k-nearest means' mean and sample standard deviation: SOR cuts at mean + sigma x sd.
struct MeanSd {
  double mean = 0, sd = 0;
};
MeanSd meanSd(const std::vector<float>& means) {
  double s = 0, s2 = 0;
  for (float m : means) {
    s += m;
    s2 += double(m) * m;
  }
  const double mu = s / double(means.size());
  return {mu, std::sqrt((s2 - s * mu) / double(means.size() - 1))};
}

TEST(CloudFilters, VoxelCellsAreTheBruteForceCellsFromTheStatedGridOrigin) {
  const PointCloud& c = lab();
  ASSERT_GT(c.size(), 500000u);
  const Eigen::Vector3d gridOrigin(412000.0, 5612000.0, 100.0);
  for (double size : {0.05, 0.13}) {
    // The brute force: every point's cell from its world position, the cells' means.
    std::map<std::tuple<long, long, long>, std::pair<Eigen::Vector3d, int>> cells;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Eigen::Vector3d w = c.world(i) - gridOrigin;
      const auto key = std::make_tuple(long(std::floor(w.x() / size)), long(std::floor(w.y() / size)),
                                       long(std::floor(w.z() / size)));
      auto it = cells.try_emplace(key, Eigen::Vector3d::Zero(), 0).first;
      auto& cell = it->second;
      cell.first += w;
      ++cell.second;
    }
    const PointCloud out = voxelFilter(c, size, VoxelPoint::kCentroid, gridOrigin);
    ASSERT_EQ(out.size(), cells.size()) << size;
    std::size_t matched = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const Eigen::Vector3d w = out.world(i) - gridOrigin;
      const auto key = std::make_tuple(long(std::floor(w.x() / size)), long(std::floor(w.y() / size)),
                                       long(std::floor(w.z() / size)));
      const auto it = cells.find(key);
      ASSERT_NE(it, cells.end());
      matched += (w - it->second.first / it->second.second).norm() < 1e-4;
    }
    EXPECT_EQ(matched, out.size()) << "centroids equal to the cells' means within 0.1 mm";
    EXPECT_EQ(out.fields(), c.fields()) << "the fields ride along";
    // The real point nearest each centroid: the same cells, every point one of the input's.
    const PointCloud real = voxelFilter(c, size, VoxelPoint::kNearestReal, gridOrigin);
    ASSERT_EQ(real.size(), out.size());
    const spatial::PointGrid grid(c.positions, 0.05f);
    for (std::size_t i = 0; i < real.size(); i += 97) {
      const auto j = grid.nearest(real.positions[i], 1e-4f);
      ASSERT_GE(j, 0);
      EXPECT_EQ(c.positions[static_cast<std::size_t>(j)], real.positions[i]);
    }
  }
  // The same cloud with another local origin: the same cells (the grid is in world terms),
  // but for points on a cell face that the float re-basing moves across it (the simulated
  // surfaces are sampled on a lattice, so many lie on faces: measured 0.3 % of the cells).
  PointCloud moved = c;
  const Eigen::Vector3f by(3.21f, -1.5f, 0.75f);
  moved.origin -= by.cast<double>();
  for (auto& p : moved.positions) p += by;
  const double a = double(voxelFilter(moved, 0.05, VoxelPoint::kCentroid, gridOrigin).size());
  const double b = double(voxelFilter(c, 0.05, VoxelPoint::kCentroid, gridOrigin).size());
  EXPECT_NEAR(a / b, 1.0, 0.01);
  // Two sites 3 km apart at 1 mm cells (a box of 10^17 cells, past the 32-bit cell numbers):
  // the brute-force count of cells.
  PointCloud sites = corner();
  PointCloud siteB = sites;
  siteB.origin += Eigen::Vector3d(3000.0, 2000.0, 0.0);
  sites.append(siteB);
  std::set<std::tuple<long, long, long>> siteCells;
  for (std::size_t i = 0; i < sites.size(); ++i) {
    const Eigen::Vector3d w = ((sites.positions[i].cast<double>() + (sites.origin - gridOrigin)) /
                               0.001).array().floor();
    siteCells.emplace(long(w.x()), long(w.y()), long(w.z()));
  }
  EXPECT_EQ(voxelFilter(sites, 0.001, VoxelPoint::kCentroid, gridOrigin).size(), siteCells.size());
  // A grid origin half a cell off gives other cells (measured 1.5 % more or fewer).
  const double shifted = double(
      voxelFilter(c, 0.05, VoxelPoint::kCentroid, gridOrigin + Eigen::Vector3d::Constant(0.025))
          .size());
  EXPECT_GT(std::abs(shifted / b - 1.0), 0.005);
}

TEST(CloudFilters, StatisticalOutliersAreThoseOfABruteForceNeighbourSearch) {
  const PointCloud part = corner();
  ASSERT_GT(part.size(), 5000u);
  ASSERT_LT(part.size(), 60000u);
  const int k = 12;
  const double sigma = 1.0;
  const std::vector<float> means = bruteKnnMeans(part.positions, k);
  const MeanSd stats = meanSd(means);
  const double limit = stats.mean + sigma * stats.sd;
  std::size_t want = 0;
  for (float m : means) want += m <= limit;
  const PointCloud out = statisticalOutlierFilter(part, k, sigma);
  // Points right at the limit may flip with the order of a float sum; none did when measured.
  EXPECT_NEAR(double(out.size()), double(want), 2.0) << "of " << part.size();
  EXPECT_LT(out.size(), part.size());
}

TEST(CloudFilters, StatisticalOutlierMeansAreTheBruteForceMeansToTheBitAlsoFarFromSurfaces) {
  // The corner with 300 points 1-3 m off its surfaces (their k nearest lie far beyond the
  // cells around them: the filter's far search) and 50 exact duplicates (neighbours at 0 m).
  // Every mean must be the brute force's to the bit (both sum the k distances nearest
  // first in double), so the kept points are exactly the brute force's.
  PointCloud part = corner();
  ASSERT_GT(part.size(), 5000u);
  Eigen::Vector3f lo = part.positions.front(), hi = lo;
  for (const auto& p : part.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const std::size_t inPart = part.size();
  for (int k = 0; k < 300; ++k) {
    part.pushFrom(part, rng() % inPart);
    const Eigen::Vector3f in = lo + (hi - lo).cwiseProduct(Eigen::Vector3f(u(rng), u(rng), u(rng)));
    const float up = hi.z() - in.z() + 1.0f + 2.0f * u(rng);  // 1-3 m above the top
    part.positions.back() = in + Eigen::Vector3f(0.0f, 0.0f, up);
  }
  for (int k = 0; k < 50; ++k) part.pushFrom(part, rng() % inPart);
  const int k = 16;
  const std::vector<float> means = bruteKnnMeans(part.positions, k);
  const auto [mu, sd] = meanSd(means);
  const double limit = mu + sd;
  std::vector<Eigen::Vector3f> want;
  for (std::size_t i = 0; i < part.size(); ++i) {
    if (means[i] <= limit) want.push_back(part.positions[i]);
  }
  const PointCloud out = statisticalOutlierFilter(part, k, 1.0);
  ASSERT_EQ(out.size(), want.size()) << "of " << part.size();
  EXPECT_TRUE(out.positions == want);
  for (const auto& p : out.positions) EXPECT_LE(p.z(), hi.z());  // every far point dropped
  // Limits halfway between two neighbouring means, from the far points' down to the cloud's
  // mean: a point whose mean were off by half that gap would land on the wrong side.
  std::vector<float> sorted = means;
  std::sort(sorted.begin(), sorted.end());
  const auto above = static_cast<std::size_t>(
      std::count_if(means.begin(), means.end(), [&](float m) { return m > mu; }));
  ASSERT_GT(above, 100u);
  int cuts = 0;
  for (std::size_t t = 0; t < 60; ++t) {
    const std::size_t at = sorted.size() - 2 - t * (above - 2) / 60;
    if (!(sorted[at] < sorted[at + 1])) continue;
    const double sigma = ((double(sorted[at]) + sorted[at + 1]) / 2.0 - mu) / sd;
    if (sigma < 0) continue;
    const double cut = mu + sigma * sd;
    const auto kept = static_cast<std::size_t>(
        std::count_if(means.begin(), means.end(), [&](float m) { return m <= cut; }));
    EXPECT_EQ(statisticalOutlierFilter(part, k, sigma).size(), kept) << "sigma " << sigma;
    ++cuts;
  }
  std::printf("%d limits between neighbouring means, %zu means above the mean\n", cuts, above);
  EXPECT_GT(cuts, 40);
}

TEST(CloudFilters, StatisticalAndRadiusFiltersDropTheStrayPointsAndKeepTheWalls) {
  const Noisy& n = noisyLab();
  const spatial::PointGrid clean(lab().positions, 0.1f);
  for (int which = 0; which < 2; ++which) {
    PointCloud tagged = n.cloud;
    tagged.setFields(tagged.fields() | kScalar);
    for (std::size_t i = 0; i < tagged.size(); ++i) {
      // 0 wall, 1 stray near a surface (not counted), 2 stray clear of every surface
      tagged.scalar[i] = !n.stray[i] ? 0.0f : clean.nearest(tagged.positions[i], 0.1f) >= 0 ? 1.0f : 2.0f;
    }
    const PointCloud out =
        which == 0 ? statisticalOutlierFilter(tagged, 16, 2.0) : radiusOutlierFilter(tagged, 0.05, 4);
    // Stray points within 10 cm of a surface look like its noise; the others must go.
    std::size_t strays = 0, walls = 0, strayKept = 0, wallKept = 0;
    for (float t : tagged.scalar) {
      strays += t > 1.5f;
      walls += t < 0.5f;
    }
    for (float t : out.scalar) {
      strayKept += t > 1.5f;
      wallKept += t < 0.5f;
    }
    const double strayRemoved = 1.0 - double(strayKept) / double(strays);
    const double wallsKept = double(wallKept) / double(walls);
    std::printf("%s: stray points removed %.2f %%, wall points kept %.2f %%\n",
                which == 0 ? "SOR k 16 sigma 2" : "radius 5 cm, 4", 100 * strayRemoved,
                100 * wallsKept);
    EXPECT_GT(strayRemoved, 0.95);
    EXPECT_GT(wallsKept, 0.97);
  }
}

TEST(CloudFilters, RadiusOutliersAreThoseOfABruteForceCount) {
  const PointCloud part = corner();
  const double r = 0.04;
  const int minOthers = 6;
  std::size_t want = 0;
  for (std::size_t i = 0; i < part.size(); ++i) {
    int others = 0;
    for (std::size_t j = 0; j < part.size() && others < minOthers; ++j) {
      others += j != i && (part.positions[j] - part.positions[i]).squaredNorm() <= float(r * r);
    }
    want += others >= minOthers;
  }
  const PointCloud out = radiusOutlierFilter(part, r, minOthers);
  EXPECT_EQ(out.size(), want);
  EXPECT_LT(out.size(), part.size());
  EXPECT_GT(out.size(), part.size() / 2);
}

// Distance of each point from the true surface at its own noise-free point: the plane fitted
// to the noise-free neighbours within 6 cm.
double meanSurfaceError(const PointCloud& clean, const std::vector<Eigen::Vector3f>& p,
                        std::size_t stride) {
  const spatial::PointGrid grid(clean.positions, 0.06f);
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < clean.size(); i += stride) {
    std::vector<Eigen::Vector3f> nb;
    grid.forEachWithin(clean.positions[i], 0.06f, [&](std::uint32_t j, float) {
      nb.push_back(clean.positions[j]);
    });
    const auto f = spatial::fitPlane(nb);
    if (!f.valid() || f.rms() > 1e-3) continue;  // an edge or corner: no single true plane
    sum += std::abs(f.distance(p[i].cast<double>()));
    ++n;
  }
  return sum / double(std::max<std::size_t>(n, 1));
}

TEST(CloudFilters, MovingLeastSquaresBringsNoisyWallsBackToTheirSurface) {
  const PointCloud& clean = lab();
  PointCloud noisy = clean;
  std::mt19937 rng(9);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  for (auto& p : noisy.positions) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
  const double before = meanSurfaceError(clean, noisy.positions, 53);
  for (bool quadric : {false, true}) {
    const PointCloud out = mlsFilter(noisy, 0.08, quadric);
    ASSERT_EQ(out.size(), noisy.size());
    const double after = meanSurfaceError(clean, out.positions, 53);
    std::printf("MLS 8 cm %s: mean distance from the true surface %.2f mm -> %.2f mm\n",
                quadric ? "quadric" : "plane", 1000 * before, 1000 * after);
    EXPECT_GT(before, 0.007);
    // A quadric has the freedom to follow some of the noise on flat walls: measured 3.8x
    // (plane) and 2.5x (quadric) closer; bounds 3x and 2x.
    EXPECT_LT(after, before / (quadric ? 2.0 : 3.0));
  }
}

TEST(CloudFilters, SpacingKeepsNoTwoPointsCloserAndCoversEveryPoint) {
  const PointCloud& c = noisyLab().cloud;
  const float m = 0.03f;
  const PointCloud out = spacingFilter(c, m);
  ASSERT_GT(out.size(), 1000u);
  ASSERT_LT(out.size(), c.size());
  const spatial::PointGrid kept(out.positions, m);
  std::size_t crowded = 0, uncovered = 0;
  for (const auto& p : out.positions) crowded += kept.countWithin(p, m * 0.9999f, 2) > 1;
  for (std::size_t i = 0; i < c.size(); i += 7) {
    uncovered += kept.nearest(c.positions[i] + (c.origin - out.origin).cast<float>(), m) < 0;
  }
  EXPECT_EQ(crowded, 0u);
  EXPECT_EQ(uncovered, 0u);
}

TEST(CloudFilters, RandomKeepsTheCountInOrderAndDependsOnlyOnTheSeed) {
  PointCloud c = lab();
  c.setFields(c.fields() | kScalar);
  for (std::size_t i = 0; i < c.size(); ++i) c.scalar[i] = static_cast<float>(i);
  const PointCloud a = randomFilter(c, 10000, 3), b = randomFilter(c, 10000, 3);
  const PointCloud other = randomFilter(c, 10000, 4);
  ASSERT_EQ(a.size(), 10000u);
  EXPECT_EQ(a.scalar, b.scalar);
  EXPECT_NE(a.scalar, other.scalar);
  EXPECT_TRUE(std::is_sorted(a.scalar.begin(), a.scalar.end()));
  EXPECT_EQ(std::adjacent_find(a.scalar.begin(), a.scalar.end()), a.scalar.end());
  // Uniform over the cloud: each tenth of it holds about a tenth of the draw.
  std::vector<int> tenth(10, 0);
  for (float s : a.scalar) tenth[static_cast<std::size_t>(s / float(c.size()) * 10.0f)]++;
  for (int t : tenth) EXPECT_NEAR(t, 1000, 150);
}

TEST(CloudFilters, RangeAndBoxKeepExactlyWhatTheyName) {
  // A real VLP-16 capture, its sweeps in the sensor frame.
  auto capture = sensors::decodeVelodynePcap(test::realData("velodyne/vlp16_gps_mrpt.pcap"));
  ASSERT_TRUE(capture.ok()) << capture.error().message;
  auto real = std::make_unique<PointCloud>();
  for (const auto& sweep : capture->sweeps) real->append(sweep.cloud);
  std::size_t want = 0;
  for (std::size_t i = 0; i < real->size(); ++i) {
    const double d2 = real->world(i).squaredNorm();
    want += d2 >= 1.0 && d2 <= 9.0;
  }
  EXPECT_EQ(rangeFilter(*real, 1.0, 3.0).size(), want);
  EXPECT_GT(want, 1000u);
  // From the pose that measured each point: three stations in the lab.
  PointCloud c = lab();
  SensorOrigins sensors;
  const Bounds b = c.bounds();
  for (std::uint32_t id = 0; id < 3; ++id) {
    sensors.byPose[10 * id] = b.min + (b.max - b.min) * (0.25 + 0.25 * id);
  }
  c.setFields(c.fields() | kPoseId);
  for (std::size_t i = 0; i < c.size(); ++i) c.poseId[i] = 10 * static_cast<std::uint32_t>(i % 3);
  want = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double d2 = (c.world(i) - sensors.byPose[c.poseId[i]]).squaredNorm();
    want += d2 >= 4.0 && d2 <= 36.0;
  }
  EXPECT_EQ(rangeFilter(c, 2.0, 6.0, sensors).size(), want);
  const Eigen::Vector3d lo = b.min + Eigen::Vector3d(1, 2, 0.5), hi = lo + Eigen::Vector3d(4, 3, 1);
  want = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector3d w = c.world(i);
    want += (w.array() >= lo.array()).all() && (w.array() <= hi.array()).all();
  }
  EXPECT_EQ(boxFilter(c, lo, hi).size(), want);
}

TEST(CloudFilters, StepsRunInOrderAndBadInputGetsOneSentence) {
  using K = FilterStep::Kind;
  PointCloud c = noisyLab().cloud;
  c.positions[5] = Eigen::Vector3f::Constant(std::nanf(""));
  std::vector<std::string> warnings;
  const Progress progress({}, [&](const std::string& w) { warnings.push_back(w); });
  FilterStep voxel{K::kVoxel, {0.1}};
  FilterStep random{K::kRandom, {5000}};
  std::vector<StepReport> report;
  auto a = runFilters(c, {voxel, random}, {}, &report, progress);
  ASSERT_TRUE(a.ok()) << a.error().message;
  ASSERT_EQ(report.size(), 3u);
  EXPECT_EQ(report[0].in - report[0].kept, 1u) << "the NaN point";
  EXPECT_EQ(report[2].kept, 5000u);
  ASSERT_EQ(warnings.size(), 1u);
  report.clear();
  auto b = runFilters(c, {random, voxel}, {}, &report, progress);
  ASSERT_TRUE(b.ok());
  EXPECT_LT(b->size(), 5000u) << "voxels of 5000 random points";
  // Absurd settings, empty and one-point clouds.
  for (const FilterStep& bad :
       {FilterStep{K::kStatistical, {0, 1}}, FilterStep{K::kRadius, {-0.1, 3}},
        FilterStep{K::kVoxel, {0}}, FilterStep{K::kRange, {5, 1}}, FilterStep{K::kMls, {}},
        FilterStep{K::kRandom, {2.5}}, FilterStep{K::kVoxel, {1e-6}}}) {
    auto r = runFilters(c, {bad}, {}, nullptr);
    ASSERT_FALSE(r.ok()) << bad.describe();
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
  }
  PointCloud one;
  one.positions.emplace_back(1, 2, 3);
  for (K kind : {K::kVoxel, K::kStatistical, K::kRadius, K::kMls, K::kSpacing, K::kRandom}) {
    FilterStep s{kind, {0.1}};
    if (kind == K::kStatistical) s.values = {8, 1};
    if (kind == K::kRadius) s.values = {0.1, 1};
    if (kind == K::kRandom) s.values = {10};
    auto r1 = runFilters(one, {s}, {}, nullptr);
    ASSERT_TRUE(r1.ok()) << s.describe();
    EXPECT_LE(r1->size(), 1u);
    auto r0 = runFilters(PointCloud{}, {s}, {}, nullptr);
    ASSERT_TRUE(r0.ok()) << s.describe();
    EXPECT_EQ(r0->size(), 0u);
  }
}

}  // namespace
}  // namespace traverse::filters
