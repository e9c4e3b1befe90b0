#pragma once
// Point-cloud files: PLY (ascii, binary little/big endian), PCD (ascii, binary,
// binary_compressed), LAS 1.2-1.4 uncompressed, XYZ/CSV text. The format is chosen from the
// file's content when reading and from its extension when writing.
//
// Streaming: streamCloudFile() hands out chunks of at most `chunkPoints` points, so a 30 M
// point file is read in bounded memory; readCloudFile() fills one cloud, reserving once from
// the header's count, so it needs about the cloud's own size (not twice).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse {

enum class CloudFormat { Ply, Pcd, Las, Xyz, Unknown };

struct CloudFileInfo {
  std::string path;
  CloudFormat format = CloudFormat::Unknown;
  std::string formatDetail;        // "PLY binary_little_endian 1.0", "LAS 1.4 point format 6"
  std::size_t pointCount = 0;      // from the header; for text formats, counted
  std::uint32_t fields = 0;        // CloudField bits the file provides
  std::vector<std::string> fileFields;  // the file's own field names, in order
  Bounds bounds;                   // from the header when it has one (LAS), else empty
  std::uint64_t fileSize = 0;      // [bytes]
  // LAS: GPS time of the cloud's `time` zero [s]. Large GPS times do not fit a float, so when
  // the first point's time is >= 1e5 s the time field holds (GPS time - timeBase); else 0.
  double timeBase = 0.0;
};

struct CloudWriteOptions {
  bool binary = true;               // PLY/PCD: binary (default) or ascii
  double lasScale = 0.001;          // LAS: coordinate resolution [m]
  int lasVersionMinor = 4;          // LAS: 2 (1.2, point format 3) or 4 (1.4, point format 7)
  // LAS: the bounds of what will be written, when known (world [m]); the writer picks its
  // offset (and a coarser scale if lasScale cannot span them) from these. Empty: from the
  // first chunk.
  Bounds bounds;
};

CloudFormat cloudFormatFromExtension(const std::string& path);
const char* cloudFormatName(CloudFormat format);

Result<CloudFileInfo> probeCloudFile(const std::string& path);
Result<PointCloud> readCloudFile(const std::string& path, const Progress& progress = Progress::none());
Status streamCloudFile(const std::string& path, const CloudChunkSink& sink,
                       std::size_t chunkPoints = 1 << 20,
                       const Progress& progress = Progress::none());
Status writeCloudFile(const std::string& path, const PointCloud& cloud,
                      const CloudWriteOptions& options = {},
                      const Progress& progress = Progress::none());
// Streams IN to OUT (any supported pair) without holding the whole cloud.
Status convertCloudFile(const std::string& in, const std::string& out,
                        const CloudWriteOptions& options = {},
                        const Progress& progress = Progress::none());

// Parses a whole file held in memory (the fuzz target's entry point); `name` is used in
// messages as the file name.
Result<PointCloud> readCloudBuffer(const void* data, std::size_t size, const std::string& name);

// The `traverse info` text for a cloud file (scans the points for bounds when the header
// has none).
Result<std::string> describeCloudFile(const std::string& path);

// The cloud a user names: a file as it is (whether it exists is the reader's business), a
// SLAM result folder's cloud.ply, else Error::invalid "'DIR' is a folder without cloud.ply
// (not a SLAM result)".
Result<std::string> cloudPathOf(const std::string& fileOrSlamFolder);

}  // namespace traverse
