// The façade of io/cloud: sniff the format, open its reader, stream, write, convert, describe.
#include "io/cloud/CloudFile.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>

#include "io/cloud/CloudWriter.hpp"
#include "io/cloud/internal/Formats.hpp"

namespace traverse {

using cloudio::Input;
using cloudio::ReaderPtr;

namespace cloudio {

namespace {
bool looksLikePcd(const std::string& head) {
  if (head.rfind("# .PCD", 0) == 0) return true;
  std::size_t at = 0;
  while (at < head.size()) {  // first line that is not a comment
    const std::size_t end = head.find('\n', at);
    const std::string line = head.substr(at, end == std::string::npos ? std::string::npos : end - at);
    if (!line.empty() && line[0] != '#') {
      return line.rfind("VERSION", 0) == 0 || line.rfind("FIELDS", 0) == 0;
    }
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return false;
}

bool looksLikeText(const std::string& head) {
  return std::none_of(head.begin(), head.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u == 0 || (u < 32 && u != '\n' && u != '\r' && u != '\t' && u != '\f' && u != '\v');
  });
}
}  // namespace

Result<ReaderPtr> openReader(std::unique_ptr<Input> in) {
  std::string head(static_cast<std::size_t>(std::min<std::uint64_t>(in->size(), 4096)), '\0');
  in->read(head.data(), head.size());
  in->seek(0);
  if (head.empty()) return Error::format(in->name() + ": the file is empty");
  if (head.rfind("ply\n", 0) == 0 || head.rfind("ply\r\n", 0) == 0) return openPlyReader(std::move(in));
  if (head.rfind("LASF", 0) == 0) return openLasReader(std::move(in));
  if (looksLikePcd(head)) return openPcdReader(std::move(in));
  if (looksLikeText(head)) return openXyzReader(std::move(in));
  return Error::format(in->name() + ": not a recognised point-cloud file (PLY, PCD, LAS or " +
                       "XYZ text)");
}

}  // namespace cloudio

namespace {

Result<ReaderPtr> openPath(const std::string& path) {
  auto in = Input::openFile(path);
  if (!in.ok()) return in.error();
  return cloudio::openReader(std::move(in).value());
}

std::string lowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string e = path.substr(dot);
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// Reads everything a reader streams into one cloud, reserving once from the header count.
Result<PointCloud> readAll(cloudio::FormatReader& r, const Progress& progress) {
  const CloudFileInfo& info = r.info();
  PointCloud cloud;
  // Never reserve more points than bytes: a corrupt count must not allocate gigabytes.
  const std::size_t n = std::min<std::size_t>(info.pointCount, static_cast<std::size_t>(info.fileSize));
  cloud.positions.reserve(n);
  const std::uint32_t f = info.fields;
  if (f & kIntensity) cloud.intensity.reserve(n);
  if (f & kRing) cloud.ring.reserve(n);
  if (f & kTime) cloud.time.reserve(n);
  if (f & kPoseId) cloud.poseId.reserve(n);
  if (f & kLabel) cloud.label.reserve(n);
  if (f & kPlaneId) cloud.planeId.reserve(n);
  if (f & kScalar) cloud.scalar.reserve(n);
  if (f & kColor) cloud.color.reserve(n);
  if (f & kNormal) cloud.normal.reserve(n);
  bool first = true;
  TRAVERSE_TRY(r.stream(
      [&](const PointCloud& chunk) -> Status {
        if (first) {
          cloud.origin = chunk.origin;
          cloud.scalarName = chunk.scalarName;
          first = false;
        }
        cloud.append(chunk);
        return {};
      },
      1 << 20, progress));
  return cloud;
}

// Points [begin, end) of `c` into `out` (same origin and fields).
void slice(const PointCloud& c, std::size_t begin, std::size_t end, PointCloud& out) {
  out.origin = c.origin;
  out.scalarName = c.scalarName;
  auto copy = [&](const auto& src, auto& dst) {
    if (src.empty()) {
      dst.clear();
    } else {
      dst.assign(src.begin() + static_cast<long>(begin), src.begin() + static_cast<long>(end));
    }
  };
  copy(c.positions, out.positions);
  copy(c.intensity, out.intensity);
  copy(c.ring, out.ring);
  copy(c.time, out.time);
  copy(c.poseId, out.poseId);
  copy(c.label, out.label);
  copy(c.planeId, out.planeId);
  copy(c.scalar, out.scalar);
  copy(c.color, out.color);
  copy(c.normal, out.normal);
}

}  // namespace

CloudFormat cloudFormatFromExtension(const std::string& path) {
  const std::string e = lowerExtension(path);
  if (e == ".ply") return CloudFormat::Ply;
  if (e == ".pcd") return CloudFormat::Pcd;
  if (e == ".las" || e == ".laz") return CloudFormat::Las;
  if (e == ".xyz" || e == ".txt" || e == ".asc" || e == ".csv" || e == ".pts") return CloudFormat::Xyz;
  return CloudFormat::Unknown;
}

const char* cloudFormatName(CloudFormat format) {
  switch (format) {
    case CloudFormat::Ply: return "PLY";
    case CloudFormat::Pcd: return "PCD";
    case CloudFormat::Las: return "LAS";
    case CloudFormat::Xyz: return "XYZ";
    default: return "unknown";
  }
}

Result<CloudFileInfo> probeCloudFile(const std::string& path) {
  auto r = openPath(path);
  if (!r.ok()) return r.error();
  CloudFileInfo info = r.value()->info();
  info.path = path;
  return info;
}

Result<PointCloud> readCloudFile(const std::string& path, const Progress& progress) {
  auto r = openPath(path);
  if (!r.ok()) return r.error();
  return readAll(*r.value(), progress);
}

Result<PointCloud> readCloudBuffer(const void* data, std::size_t size, const std::string& name) {
  auto r = cloudio::openReader(
      Input::fromMemory(static_cast<const std::uint8_t*>(data), size, name));
  if (!r.ok()) return r.error();
  return readAll(*r.value(), Progress::none());
}

Status streamCloudFile(const std::string& path, const CloudChunkSink& sink,
                       std::size_t chunkPoints, const Progress& progress) {
  if (chunkPoints == 0) throw PreconditionError("streamCloudFile: chunkPoints must be > 0");
  auto r = openPath(path);
  if (!r.ok()) return r.error();
  return r.value()->stream(sink, chunkPoints, progress);
}

Status writeCloudFile(const std::string& path, const PointCloud& cloud,
                      const CloudWriteOptions& options, const Progress& progress) {
  TRAVERSE_TRY(cloud.validate());
  CloudWriteOptions o = options;
  if (o.bounds.empty()) o.bounds = cloud.bounds();
  CloudWriter writer;
  TRAVERSE_TRY(writer.open(path, cloud.fields(), o));
  constexpr std::size_t kSlice = 1 << 20;
  PointCloud part;
  if (cloud.empty()) {
    slice(cloud, 0, 0, part);
    TRAVERSE_TRY(writer.write(part));
  }
  for (std::size_t at = 0; at < cloud.size(); at += kSlice) {
    if (progress.cancelled()) return Error::cancelled();
    slice(cloud, at, std::min(cloud.size(), at + kSlice), part);
    TRAVERSE_TRY(writer.write(part));
    progress.report(static_cast<double>(at) / static_cast<double>(cloud.size()), "writing");
  }
  TRAVERSE_TRY(writer.close());
  progress.report(1.0, "writing");
  return {};
}

Status convertCloudFile(const std::string& in, const std::string& out,
                        const CloudWriteOptions& options, const Progress& progress) {
  auto r = openPath(in);
  if (!r.ok()) return r.error();
  const CloudFileInfo& info = r.value()->info();
  CloudWriteOptions o = options;
  if (o.bounds.empty()) o.bounds = info.bounds;
  CloudWriter writer;
  TRAVERSE_TRY(writer.open(out, info.fields, o));
  TRAVERSE_TRY(r.value()->stream([&](const PointCloud& chunk) { return writer.write(chunk); },
                                 1 << 20, progress));
  if (progress.cancelled()) return Error::cancelled();
  return writer.close();
}

Result<std::string> cloudPathOf(const std::string& fileOrSlamFolder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(fileOrSlamFolder, ec)) return fileOrSlamFolder;
  const fs::path cloud = fs::path(fileOrSlamFolder) / "cloud.ply";
  if (fs::exists(cloud, ec)) return cloud.string();
  return Error::io("'" + fileOrSlamFolder +
                   "' is a folder without cloud.ply (not a SLAM result)");
}

}  // namespace traverse
