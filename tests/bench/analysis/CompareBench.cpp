// Two scans of one generated office floor (40 x 25 m, 5 x 5 m rooms with 1 m doorways, 3 m
// high; 1.5 cm Gaussian noise, 0.5 % stray points in the air), each sampled on its own, B
// moved by a small known transform, for comparing Traverse's C2C and ICP with CloudCompare's.
//
//   compare_bench --points N --write-a A.ply --write-b B.ply [--time]
//
// --time also runs C2C (B to A, nearest) and ICP (from the identity) in-process
// and prints their times and results.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "compare/DistanceStats.hpp"
#include "compare/Distances.hpp"
#include "compare/Registration.hpp"
#include "io/cloud/CloudFile.hpp"

using namespace traverse;

namespace {

struct Rect {
  Eigen::Vector3f corner, u, v;  // the rectangle corner + s u + t v, s and t in [0, 1]
  float area() const { return u.norm() * v.norm(); }
};

std::vector<Rect> officeFloor() {
  const float W = 40, D = 25, H = 3;
  std::vector<Rect> r = {{{0, 0, 0}, {W, 0, 0}, {0, D, 0}}, {{0, 0, H}, {W, 0, 0}, {0, D, 0}}};
  // Walls every 5 m in x and y, each 5 m piece with a 1 m doorway in its middle.
  for (float x = 0; x <= W; x += 5) {
    for (float y = 0; y < D; y += 5) {
      r.push_back({{x, y, 0}, {0, 2, 0}, {0, 0, H}});
      r.push_back({{x, y + 3, 0}, {0, 2, 0}, {0, 0, H}});
    }
  }
  for (float y = 0; y <= D; y += 5) {
    for (float x = 0; x < W; x += 5) {
      r.push_back({{x, y, 0}, {2, 0, 0}, {0, 0, H}});
      r.push_back({{x + 3, y, 0}, {2, 0, 0}, {0, 0, H}});
    }
  }
  r.push_back({{7, 7, 0.75f}, {1.6f, 0, 0}, {0, 0.8f, 0}});  // a table top
  return r;
}

PointCloud scan(std::size_t n, std::uint32_t seed, const Eigen::Isometry3d& T_b_world) {
  const auto rects = officeFloor();
  std::vector<double> cumulative;
  double total = 0;
  for (const auto& r : rects) cumulative.push_back(total += r.area());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pick(0, total);
  std::uniform_real_distribution<float> unit(0, 1);
  std::normal_distribution<float> noise(0.0f, 0.015f);
  PointCloud c;
  c.positions.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f p;
    if (i % 200 == 199) {  // a stray return in the air
      p = {40 * unit(rng), 25 * unit(rng), 3 * unit(rng)};
    } else {
      const double at = pick(rng);
      const auto k = std::lower_bound(cumulative.begin(), cumulative.end(), at) - cumulative.begin();
      const Rect& r = rects[std::min<std::size_t>(k, rects.size() - 1)];
      p = r.corner + r.u * unit(rng) + r.v * unit(rng) +
          Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
    }
    c.positions.push_back((T_b_world * p.cast<double>()).cast<float>());
  }
  return c;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 1000000;
  std::string fileA, fileB;
  bool time = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--points") && i + 1 < argc) n = std::stoul(argv[++i]);
    else if (!std::strcmp(argv[i], "--write-a") && i + 1 < argc) fileA = argv[++i];
    else if (!std::strcmp(argv[i], "--write-b") && i + 1 < argc) fileB = argv[++i];
    else if (!std::strcmp(argv[i], "--time")) time = true;
  }
  // B's frame: turned 1 degree about the floor's centre (points move up to 41 cm) and
  // shifted 11 cm, so that an ICP from the identity can converge; T_a_b is its inverse.
  const Eigen::Vector3d centre(20.0, 12.5, 1.5);
  Eigen::Isometry3d T_b_a = Eigen::Isometry3d::Identity();
  T_b_a.linear() = Eigen::AngleAxisd(1.0 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_b_a.translation() = centre - T_b_a.linear() * centre + Eigen::Vector3d(0.10, -0.05, 0.02);
  const PointCloud a = scan(n, 1, Eigen::Isometry3d::Identity());
  const PointCloud b = scan(n, 2, T_b_a);
  if (!fileA.empty() && !writeCloudFile(fileA, a).ok()) return 1;
  if (!fileB.empty() && !writeCloudFile(fileB, b).ok()) return 1;
  std::printf("A %zu points, B %zu points; B turned 1 deg about the floor's centre, shifted 11 cm\n",
              a.size(), b.size());
  if (!time) return 0;
  auto t0 = std::chrono::steady_clock::now();
  auto d = compare::cloudToCloud(a, b);
  auto s = compare::distanceStatistics(d->distance);
  std::printf("in-process C2C nearest (B as is): %.2f s, mean %.4f m\n", seconds(t0), s->mean);
  t0 = std::chrono::steady_clock::now();
  // From B as it lies, as CloudCompare's -ICP: the floor is symmetric under a half turn, so a
  // coarse alignment from its planes may pick the turned solution.
  auto r = compare::registerClouds(a, b, Eigen::Isometry3d::Identity(), {});
  if (!r) {
    std::printf("ICP failed: %s\n", r.error().message.c_str());
    return 1;
  }
  const Eigen::Isometry3d e = T_b_a * r->T_a_b;
  std::printf("in-process ICP: %.2f s, rmse %.4f m, %d iterations, error %.4f deg %.2f mm\n",
              seconds(t0), r->rmse, r->iterations,
              Eigen::AngleAxisd(e.linear()).angle() * 180 / M_PI, e.translation().norm() * 1000);
  return 0;
}
