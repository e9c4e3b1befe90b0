// bench_bag: read throughput of a generated ~200 MB PointCloud2 bag (uncompressed and lz4),
// Traverse vs python3-rosbag (`for m in bag.read_messages(raw=True)`), in the same run.
// Usage: bench_bag [--dir DIR] [--mb N] [--python /usr/bin/python3] [--script rosbag_read.py]
// Files are read warm (page cache): the figure is parser + decompression speed, not disk.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "io/bag/BagReader.hpp"
#include "io/bag/BagWriter.hpp"
#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"

using namespace traverse;
namespace fs = std::filesystem;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool generate(const std::string& path, BagCompression c, double mb) {
  auto w = BagWriter::open(path, {c});
  if (!w.ok()) return false;
  const auto& t = ros::typeInfo<msg::PointCloud2>();
  const auto id = w->addConnection("/velodyne_points", t.type, t.md5sum, t.definition);
  PointCloud cloud;
  cloud.setFields(kIntensity | kRing | kTime);
  for (int i = 0; i < 30000; ++i) {
    const float a = 0.000209f * i;
    const float r = 4.f + std::fmod(i * 0.37f, 3.f);
    cloud.positions.emplace_back(r * std::cos(a), r * std::sin(a), 0.1f * (i % 16) - 0.8f);
    cloud.intensity.push_back(static_cast<float>(i % 97));
    cloud.ring.push_back(static_cast<std::uint16_t>(i % 16));
    cloud.time.push_back(i * 3.3e-6f);
  }
  const int n = static_cast<int>(mb * 1024 * 1024 / (30000 * 22.0));
  for (int k = 0; k < n; ++k) {
    const msg::Time stamp = msg::Time::fromNsec(1700000000ull * 1000000000ull + k * 100000000ull);
    cloud.positions[k % 30000].x() += 0.01f;  // clouds differ from each other
    if (!w->write(id, stamp, ros::encode(ros::toPointCloud2(cloud, {0, stamp, "velodyne"}))).ok())
      return false;
  }
  return w->close().ok();
}

// Returns seconds for one full read, or -1.
double traverseRead(const std::string& path, std::uint64_t& payload) {
  const double t0 = now();
  auto r = BagReader::open(path);
  if (!r.ok()) return -1;
  payload = 0;
  std::uint64_t checksum = 0;
  Status s = r->read({}, [&](const BagMessageView& m) {
    payload += m.size;
    checksum += m.data[m.size / 2];
    return Status{};
  });
  const double dt = now() - t0;
  if (checksum == 42) std::printf(" ");  // keep the loop observable
  return s.ok() ? dt : -1;
}

double pythonRead(const std::string& python, const std::string& script, const std::string& path) {
  const std::string cmd = python + " " + script + " " + path;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return -1;
  double secs = -1;
  if (std::fscanf(p, "%lf", &secs) != 1) secs = -1;
  pclose(p);
  return secs;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = "/tmp/traverse_bench_bag", python = "/usr/bin/python3";
  std::string script = fs::path(__FILE__).parent_path() / "rosbag_read.py";
  double mb = 200;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--dir") dir = argv[i + 1];
    if (a == "--mb") mb = std::atof(argv[i + 1]);
    if (a == "--python") python = argv[i + 1];
    if (a == "--script") script = argv[i + 1];
  }
  fs::create_directories(dir);
  std::printf("%-14s %9s %14s %14s %8s\n", "bag", "size MB", "traverse MB/s", "rosbag MB/s", "ratio");
  for (auto [name, c] : {std::pair{"uncompressed", BagCompression::None},
                         std::pair{"lz4", BagCompression::Lz4}}) {
    const std::string path = dir + "/clouds_" + name + ".bag";
    if (!fs::exists(path) && !generate(path, c, mb)) {
      std::fprintf(stderr, "cannot write %s\n", path.c_str());
      return 1;
    }
    const double size = static_cast<double>(fs::file_size(path)) / (1024 * 1024);
    std::uint64_t payload = 0;
    traverseRead(path, payload);  // warm the page cache
    double best = 1e9;
    for (int k = 0; k < 3; ++k) best = std::min(best, traverseRead(path, payload));
    const double py = pythonRead(python, script, path);
    std::printf("%-14s %9.1f %14.1f %14.1f %7.1fx\n", name, size, size / best,
                py > 0 ? size / py : 0.0, py > 0 ? py / best : 0.0);
  }
  std::printf("(MB/s = bag file MB / wall time of open + reading every message; warm cache)\n");
  return 0;
}
