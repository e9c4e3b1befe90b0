// Point-cloud I/O throughput: Traverse's PLY binary, PCD binary and LAS 1.4 readers/writers
// against PCL's own (pcl::io::loadPLYFile / loadPCDFile / savePLYFileBinary /
// savePCDFileBinary) on the same generated cloud (x y z intensity), and the peak memory of
// reading a large PLY with readCloudFile.
//
//   cloud_bench [--points N] [--dir DIR]       throughput table
//   cloud_bench --peak N [--dir DIR]           writes an N-point PLY (streamed), then
//                                              re-executes itself to read it and report ru_maxrss
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <random>
#include <string>

#include "io/cloud/CloudFile.hpp"
#include "io/cloud/CloudWriter.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using traverse::PointCloud;

double seconds(const std::function<void()>& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Noisy room walls, like a scan, with intensities.
PointCloud makeChunk(std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  PointCloud c;
  c.positions.resize(n);
  c.intensity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int wall = static_cast<int>(rng() % 4);
    float x = 20.0f * u(rng) - 10.0f, y = 15.0f * u(rng) - 7.5f;
    if (wall == 0) x = -10.0f + 0.01f * u(rng);
    if (wall == 1) y = 7.5f - 0.01f * u(rng);
    c.positions[i] = {x, y, 3.0f * u(rng)};
    c.intensity[i] = std::round(255.0f * u(rng));
  }
  return c;
}

std::uint64_t fileSize(const std::string& p) { return std::filesystem::file_size(p); }

void row(const char* what, std::size_t n, std::uint64_t bytes, double ours, double pcl) {
  const double mp = static_cast<double>(n) / 1e6;
  const double mb = static_cast<double>(bytes) / 1e6;
  if (pcl > 0) {
    std::printf("%-22s %8.2f Mpt/s %8.1f MB/s | PCL %8.2f Mpt/s %8.1f MB/s | ours/PCL %5.2fx\n",
                what, mp / ours, mb / ours, mp / pcl, mb / pcl, pcl / ours);
  } else {
    std::printf("%-22s %8.2f Mpt/s %8.1f MB/s | PCL has no reader/writer\n", what, mp / ours,
                mb / ours);
  }
}

int throughput(std::size_t n, const std::string& dir) {
  std::mt19937 rng(1);
  const PointCloud cloud = makeChunk(n, rng);
  pcl::PointCloud<pcl::PointXYZI> pc;
  pc.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    pc[i].x = cloud.positions[i].x();
    pc[i].y = cloud.positions[i].y();
    pc[i].z = cloud.positions[i].z();
    pc[i].intensity = cloud.intensity[i];
  }
  std::printf("cloud: %zu points (x y z intensity), files in %s\n", n, dir.c_str());
  const std::string ply = dir + "/ours.ply", pcd = dir + "/ours.pcd", las = dir + "/ours.las";
  const std::string pclPly = dir + "/pcl.ply", pclPcd = dir + "/pcl.pcd";
  bool ok = true;
  // Writes.
  const double wPly = seconds([&] { ok &= traverse::writeCloudFile(ply, cloud).ok(); });
  const double wPclPly = seconds([&] { ok &= pcl::io::savePLYFileBinary(pclPly, pc) == 0; });
  const double wPcd = seconds([&] { ok &= traverse::writeCloudFile(pcd, cloud).ok(); });
  const double wPclPcd = seconds([&] { ok &= pcl::io::savePCDFileBinary(pclPcd, pc) == 0; });
  const double wLas = seconds([&] { ok &= traverse::writeCloudFile(las, cloud).ok(); });
  if (!ok) {
    std::fprintf(stderr, "cloud_bench: a write failed\n");
    return 1;
  }
  // Reads: each reader on its own library's file and on the other's.
  std::size_t got = 0;
  auto ours = [&](const std::string& p) {
    auto r = traverse::readCloudFile(p);
    ok &= r.ok();
    got = r.ok() ? r->size() : 0;
  };
  const double rPly = seconds([&] { ours(ply); });
  const double rPclPly = seconds([&] {
    pcl::PointCloud<pcl::PointXYZI> in;
    ok &= pcl::io::loadPLYFile(ply, in) == 0;
    ok &= in.size() == n;
  });
  const double rPcd = seconds([&] { ours(pcd); });
  const double rPclPcd = seconds([&] {
    pcl::PointCloud<pcl::PointXYZI> in;
    ok &= pcl::io::loadPCDFile(pcd, in) == 0;
    ok &= in.size() == n;
  });
  const double rLas = seconds([&] { ours(las); });
  const double rOursOnPclPcd = seconds([&] { ours(pclPcd); });
  if (!ok || got != n) {
    std::fprintf(stderr, "cloud_bench: a read failed\n");
    return 1;
  }
  std::printf("%-22s %-27s | %-31s |\n", "", "Traverse", "PCL 1.13");
  row("write PLY binary", n, fileSize(ply), wPly, wPclPly);
  row("write PCD binary", n, fileSize(pcd), wPcd, wPclPcd);
  row("write LAS 1.4 fmt 7", n, fileSize(las), wLas, 0);
  row("read PLY binary", n, fileSize(ply), rPly, rPclPly);
  row("read PCD binary", n, fileSize(pcd), rPcd, rPclPcd);
  row("read LAS 1.4 fmt 7", n, fileSize(las), rLas, 0);
  row("read PCL's PCD", n, fileSize(pclPcd), rOursOnPclPcd, 0);
  std::printf("(ours/PCL > 1 means Traverse is faster)\n");
  return 0;
}

int peakWrite(std::size_t n, const std::string& dir, const char* self) {
  const std::string ply = dir + "/peak.ply";
  traverse::CloudWriter w;
  if (!w.open(ply, traverse::kIntensity).ok()) return 1;
  std::mt19937 rng(2);
  for (std::size_t at = 0; at < n; at += 1000000) {
    if (!w.write(makeChunk(std::min<std::size_t>(1000000, n - at), rng)).ok()) return 1;
  }
  if (!w.close().ok()) return 1;
  const std::string cmd = std::string(self) + " --peak-read " + ply;
  return std::system(cmd.c_str()) == 0 ? 0 : 1;
}

int peakRead(const std::string& ply) {
  struct rusage before{};
  getrusage(RUSAGE_SELF, &before);
  double secs = 0;
  std::size_t n = 0, bytes = 0;
  {
    std::optional<traverse::Result<PointCloud>> r;
    secs = seconds([&] { r.emplace(traverse::readCloudFile(ply)); });
    if (!r->ok()) {
      std::fprintf(stderr, "cloud_bench: %s\n", r->error().message.c_str());
      return 1;
    }
    n = r->value().size();
    bytes = n * (sizeof(Eigen::Vector3f) + sizeof(float));
  }
  struct rusage after{};
  getrusage(RUSAGE_SELF, &after);
  const double rssMb = static_cast<double>(after.ru_maxrss) / 1024.0;
  const double cloudMb = static_cast<double>(bytes) / 1e6 * (1e6 / 1048576.0);
  std::printf("peak: readCloudFile of %zu points (%.0f MB file) in %.2f s: ru_maxrss %.0f MiB, "
              "cloud in memory %.0f MiB, ratio %.2f (contract <= ~2)\n",
              n, static_cast<double>(fileSize(ply)) / 1e6, secs, rssMb, cloudMb, rssMb / cloudMb);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t points = 10000000, peak = 0;
  std::string dir = "/tmp/traverse-cloud-bench";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--points") && i + 1 < argc) points = std::stoull(argv[++i]);
    else if (!std::strcmp(argv[i], "--dir") && i + 1 < argc) dir = argv[++i];
    else if (!std::strcmp(argv[i], "--peak") && i + 1 < argc) peak = std::stoull(argv[++i]);
    else if (!std::strcmp(argv[i], "--peak-read") && i + 1 < argc) return peakRead(argv[++i]);
  }
  std::filesystem::create_directories(dir);
  if (peak) return peakWrite(peak, dir, argv[0]);
  return throughput(points, dir);
}
