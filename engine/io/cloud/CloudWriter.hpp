#pragma once
// Streaming point-cloud writer: open(path, fields, options), write(chunk) any number of times,
// close(). The format comes from the extension (.ply .pcd .las .xyz/.txt/.asc/.csv).
//
// The file is written as `path.part` and renamed onto `path` by close(), so an error, a cancel
// or a crash never leaves a half-written file under the final name (the .part is removed when
// the writer is destroyed without a successful close). Headers are written from the first
// chunk (PLY/PCD store x y z as double when its coordinates reach 1 km, else float; its
// scalarName names the scalar column) and their point counts and bounds are patched at close().
// Not thread-safe: one thread drives one writer.
#include <cstdint>
#include <memory>
#include <string>

#include "io/cloud/CloudFile.hpp"

namespace traverse {

class CloudWriter {
 public:
  CloudWriter();
  ~CloudWriter();
  CloudWriter(CloudWriter&&) noexcept;
  CloudWriter& operator=(CloudWriter&&) noexcept;

  // `fields`: CloudField bits to write; each format keeps what it can store (LAS: intensity,
  // label as classification, time as GPS time, colour; XYZ: intensity). A chunk lacking a
  // requested field writes zeros for it.
  Status open(const std::string& path, std::uint32_t fields, const CloudWriteOptions& options = {});
  Status write(const PointCloud& chunk);
  Status close();
  std::uint64_t pointsWritten() const;
  bool isOpen() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace traverse
