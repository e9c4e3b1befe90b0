// Cloud filters against PCL's own on the same points in the same run: voxel grid (PCL
// VoxelGrid), statistical outlier removal (PCL StatisticalOutlierRemoval, k 16, sigma 1),
// radius outlier removal (PCL RadiusOutlierRemoval) and MLS (PCL MovingLeastSquares, on a
// smaller cloud: it is slow). The points: a floor of noisy rooms (walls every 5 m, floor and
// ceiling, 1.5 cm noise), like a SLAM cloud of an office floor.
//
//   filter_bench [--points N] [--mls-points N] [--write FILE] [--only voxel|sor|radius|mls]
//                [--ours-only 1]
//
// --ours-only 1 skips PCL (for profiling ours on a smaller N).
// --write FILE also writes the cloud as binary PLY, for CloudCompare's command line
// (tests/bench/filters/run.sh times it on the same file). Prints one row per filter: our
// time, PCL's, the ratio, and both kept counts.
#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>

#include "BenchClock.hpp"
#include "filters/CloudFilters.hpp"
#include "io/cloud/CloudFile.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using traverse::PointCloud;

using traverse::bench::cpuSeconds;

double lastCpu = 0;  // CPU seconds (both threads, user + system) of the last seconds() call

// Wall seconds of f; its CPU seconds go to lastCpu (on a busy machine the wall figure of the
// two-threaded side suffers more than the single-threaded one's; the CPU figure shows that).
bool skipPeer = false;  // --ours-only: the PCL side is not run (0 s, 0 kept)

double seconds(const std::function<void()>& f) {
  const double c0 = cpuSeconds();
  const auto t0 = Clock::now();
  f();
  lastCpu = cpuSeconds() - c0;
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// seconds(f) of a peer's run, or 0 when --ours-only skips it.
double peer(const std::function<void()>& f) {
  lastCpu = 0;
  return skipPeer ? 0.0 : seconds(f);
}

// A 40 x 20 m floor of 5 x 5 m rooms, 3 m high: every point on the floor, the ceiling or a
// wall, with 1.5 cm Gaussian noise, and 0.5 % stray points in the air.
PointCloud makeFloor(std::size_t n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.015f);
  PointCloud c;
  c.positions.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    float x = 40.0f * u(rng), y = 20.0f * u(rng), z = 3.0f * u(rng);
    const std::uint32_t what = rng() % 200;
    if (what < 60) {
      z = 0.0f;
    } else if (what < 110) {
      z = 3.0f;
    } else if (what < 155) {
      x = 5.0f * std::floor(x / 5.0f + 0.5f);
    } else if (what < 199) {
      y = 5.0f * std::floor(y / 5.0f + 0.5f);
    }
    Eigen::Vector3f p(x, y, z);
    if (what != 199) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
    c.positions[i] = p;
  }
  return c;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr toPcl(const PointCloud& c) {
  auto pc = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pc->resize(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    (*pc)[i].x = c.positions[i].x();
    (*pc)[i].y = c.positions[i].y();
    (*pc)[i].z = c.positions[i].z();
  }
  return pc;
}

void row(const char* what, double ours, double oursCpu, std::size_t oursKept, double pcl,
         double pclCpu, std::size_t pclKept) {
  std::printf("%-28s ours %6.2f s (cpu %6.2f, %9zu kept) | PCL %6.2f s (cpu %6.2f, %9zu kept)"
              " | ours/PCL %5.2f\n",
              what, ours, oursCpu, oursKept, pcl, pclCpu, pclKept, ours / pcl);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 10'000'000, mlsN = 200'000;
  std::string write, only;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--points")) n = std::stoul(argv[i + 1]);
    if (!std::strcmp(argv[i], "--mls-points")) mlsN = std::stoul(argv[i + 1]);
    if (!std::strcmp(argv[i], "--write")) write = argv[i + 1];
    if (!std::strcmp(argv[i], "--only")) only = argv[i + 1];
    if (!std::strcmp(argv[i], "--ours-only")) skipPeer = std::strcmp(argv[i + 1], "0") != 0;
  }
  std::printf("filter_bench: %zu points (noisy office floor), MLS on %zu; both cores for ours,\n"
              "PCL as it ships (single-threaded filters)\n",
              n, mlsN);
  const PointCloud cloud = makeFloor(n);
  if (!write.empty()) {
    if (auto st = traverse::writeCloudFile(write, cloud); !st) {
      std::fprintf(stderr, "filter_bench: %s\n", st.error().message.c_str());
      return 1;
    }
  }
  const auto pc = toPcl(cloud);
  namespace f = traverse::filters;
  const auto run = [&](const char* name) { return only.empty() || only == name; };
  if (run("voxel")) {
    PointCloud out;
    const double ours = seconds([&] { out = f::voxelFilter(cloud, 0.05); });
    const double oursCpu = lastCpu;
    pcl::PointCloud<pcl::PointXYZ> pout;
    const double theirs = peer([&] {
      pcl::VoxelGrid<pcl::PointXYZ> vg;
      vg.setInputCloud(pc);
      vg.setLeafSize(0.05f, 0.05f, 0.05f);
      vg.filter(pout);
    });
    const double theirsCpu = lastCpu;
    row("voxel 5 cm (centroid)", ours, oursCpu, out.size(), theirs, theirsCpu, pout.size());
  }
  if (run("sor")) {
    PointCloud out;
    const double ours = seconds([&] { out = f::statisticalOutlierFilter(cloud, 16, 1.0); });
    const double oursCpu = lastCpu;
    pcl::PointCloud<pcl::PointXYZ> pout;
    const double theirs = peer([&] {
      pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
      sor.setInputCloud(pc);
      sor.setMeanK(16);  // neighbours besides the point itself, as ours
      sor.setStddevMulThresh(1.0);
      sor.filter(pout);
    });
    const double theirsCpu = lastCpu;
    row("SOR k 16, sigma 1", ours, oursCpu, out.size(), theirs, theirsCpu, pout.size());
  }
  if (run("radius")) {
    PointCloud out;
    const double ours = seconds([&] { out = f::radiusOutlierFilter(cloud, 0.05, 8); });
    const double oursCpu = lastCpu;
    pcl::PointCloud<pcl::PointXYZ> pout;
    const double theirs = peer([&] {
      pcl::RadiusOutlierRemoval<pcl::PointXYZ> ror;
      ror.setInputCloud(pc);
      ror.setRadiusSearch(0.05);
      ror.setMinNeighborsInRadius(8);
      ror.filter(pout);
    });
    const double theirsCpu = lastCpu;
    row("radius 5 cm, 8 neighbours", ours, oursCpu, out.size(), theirs, theirsCpu, pout.size());
  }
  if (run("mls")) {
    const PointCloud small = f::randomFilter(cloud, mlsN);
    const auto psmall = toPcl(small);
    PointCloud out;
    const double ours = seconds([&] { out = f::mlsFilter(small, 0.1); });
    const double oursCpu = lastCpu;
    pcl::PointCloud<pcl::PointXYZ> pout;
    const double theirs = peer([&] {
      pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointXYZ> mls;
      mls.setInputCloud(psmall);
      mls.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
      mls.setSearchRadius(0.1);
      mls.setPolynomialOrder(1);
      mls.process(pout);
    });
    const double theirsCpu = lastCpu;
    row("MLS 10 cm (plane)", ours, oursCpu, out.size(), theirs, theirsCpu, pout.size());
  }
  return 0;
}
