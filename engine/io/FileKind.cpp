#include "io/FileKind.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace traverse {
namespace {

std::string lowerExtension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool startsWith(const std::array<char, 16>& head, std::size_t n, const char* magic) {
  const std::size_t m = std::strlen(magic);
  return n >= m && std::memcmp(head.data(), magic, m) == 0;
}

}  // namespace

FileKind detectFileKind(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  if (!fs::exists(p, ec)) return FileKind::Missing;
  if (fs::is_directory(p, ec)) {
    if (fs::exists(p / "metadata.yaml", ec)) return FileKind::RosBag2;
    if (fs::is_regular_file(p / "ept.json", ec)) return FileKind::Ept;
    for (const auto& e : fs::directory_iterator(p, ec)) {  // rosbag2 files without metadata
      if (e.path().extension() == ".mcap" || e.path().extension() == ".db3") {
        return FileKind::RosBag2;
      }
    }
    return FileKind::Unknown;
  }
  if (p.filename() == "ept.json") return FileKind::Ept;
  std::ifstream in(path, std::ios::binary);
  std::array<char, 16> head{};
  in.read(head.data(), head.size());
  const auto n = static_cast<std::size_t>(in.gcount());
  if (startsWith(head, n, "#ROSBAG V2.0")) return FileKind::RosBag1;
  if (startsWith(head, n, "SQLite format 3")) return FileKind::RosBag2;
  if (startsWith(head, n, "\x89MCAP0\r\n")) return FileKind::Mcap;
  if (n >= 4) {
    std::uint32_t magic = 0;
    std::memcpy(&magic, head.data(), 4);
    if (magic == 0xa1b2c3d4u || magic == 0xd4c3b2a1u || magic == 0xa1b23c4du ||
        magic == 0x4d3cb2a1u) {
      return FileKind::Pcap;
    }
  }
  if (startsWith(head, n, "ply") || startsWith(head, n, "LASF") ||
      startsWith(head, n, "# .PCD") || startsWith(head, n, "VERSION")) {
    return FileKind::PointCloud;
  }
  const std::string ext = lowerExtension(p);
  for (const char* e : {".ply", ".pcd", ".las", ".laz", ".xyz", ".csv", ".txt", ".pts"}) {
    if (ext == e) return FileKind::PointCloud;
  }
  return FileKind::Unknown;
}

const char* fileKindName(FileKind kind) {
  switch (kind) {
    case FileKind::Missing: return "missing";
    case FileKind::RosBag1: return "ROS bag v2.0";
    case FileKind::RosBag2: return "ROS 2 bag";
    case FileKind::Pcap: return "pcap capture";
    case FileKind::Mcap: return "MCAP file";
    case FileKind::PointCloud: return "point cloud";
    case FileKind::Ept: return "EPT octree";
    case FileKind::Unknown: break;
  }
  return "unknown";
}

}  // namespace traverse
