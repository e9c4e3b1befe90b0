// describeCloudFile: the `traverse info` text for a cloud file.
#include <cstdio>

#include "io/cloud/CloudFile.hpp"
#include "io/cloud/internal/Formats.hpp"

namespace traverse {

namespace {
std::string fieldNames(std::uint32_t f) {
  static const std::pair<CloudField, const char*> names[] = {
      {kIntensity, "intensity"}, {kRing, "ring"}, {kTime, "time"}, {kPoseId, "pose_id"},
      {kLabel, "label"}, {kPlaneId, "plane_id"}, {kScalar, "scalar"}, {kColor, "color"},
      {kNormal, "nx ny nz"}};
  std::string s = "x y z";
  for (const auto& [bit, name] : names) {
    if (f & bit) s += std::string(" ") + name;
  }
  return s;
}

std::string grouped(std::uint64_t n) {
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<std::size_t>(i), ",");
  return s;
}
}  // namespace

Result<std::string> describeCloudFile(const std::string& path) {
  auto in = cloudio::Input::openFile(path);
  if (!in.ok()) return in.error();
  auto r = cloudio::openReader(std::move(in).value());
  if (!r.ok()) return r.error();
  const CloudFileInfo& info = r.value()->info();
  Bounds b = info.bounds;
  std::uint64_t valid = 0;
  if (b.empty() || info.format != CloudFormat::Las) {  // no bounds in the header: scan
    Bounds scanned;
    TRAVERSE_TRY(r.value()->stream(
        [&](const PointCloud& chunk) -> Status {
          const Bounds cb = chunk.bounds();
          if (!cb.empty()) {
            scanned.min = scanned.min.cwiseMin(cb.min);
            scanned.max = scanned.max.cwiseMax(cb.max);
          }
          valid += chunk.size();
          return {};
        },
        1 << 20, Progress::none()));
    b = scanned;
  } else {
    valid = info.pointCount;
  }
  std::string fileFields;
  for (const auto& f : info.fileFields) fileFields += (fileFields.empty() ? "" : " ") + f;
  std::string s;
  s += "path:          " + path + "\n";
  s += "format:        " + info.formatDetail + "\n";
  s += "points:        " + grouped(info.pointCount);
  if (valid != info.pointCount) s += " (" + grouped(valid) + " valid)";
  s += "\nfile fields:   " + fileFields + "\n";
  s += "read as:       " + fieldNames(info.fields) + "\n";
  char buf[256];
  if (!b.empty()) {
    std::snprintf(buf, sizeof buf,
                  "bounds:        x %.3f .. %.3f, y %.3f .. %.3f, z %.3f .. %.3f\n", b.min.x(),
                  b.max.x(), b.min.y(), b.max.y(), b.min.z(), b.max.z());
    s += buf;
  }
  s += "size:          " + grouped(info.fileSize) + " bytes\n";
  s += r.value()->describeExtra();
  return s;
}

}  // namespace traverse
