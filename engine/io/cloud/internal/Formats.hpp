#pragma once
// The per-format readers and writers behind CloudFile.hpp (private to io/cloud).
//
// A FormatReader parses its header when opened (so probe is cheap) and then streams the
// points once. A FormatWriter writes its header from the first chunk (so it knows the origin
// and the scalar name), appends chunks, and patches its point counts at finish().
#include <memory>
#include <string>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "io/cloud/CloudFile.hpp"
#include "io/cloud/internal/ByteIo.hpp"

namespace traverse::cloudio {

class FormatReader {
 public:
  virtual ~FormatReader() = default;
  virtual const CloudFileInfo& info() const = 0;
  // Hands out every point once, in chunks of at most chunkPoints.
  virtual Status stream(const CloudChunkSink& sink, std::size_t chunkPoints,
                        const Progress& progress) = 0;
  // Extra lines for `traverse info` (LAS header facts); empty by default.
  virtual std::string describeExtra() const { return {}; }
};

using ReaderPtr = std::unique_ptr<FormatReader>;

Result<ReaderPtr> openPlyReader(std::unique_ptr<Input> in);
Result<ReaderPtr> openPcdReader(std::unique_ptr<Input> in);
Result<ReaderPtr> openLasReader(std::unique_ptr<Input> in);
Result<ReaderPtr> openXyzReader(std::unique_ptr<Input> in);

// Chooses the reader from the first bytes ("ply", "LASF", a PCD keyword, else text).
Result<ReaderPtr> openReader(std::unique_ptr<Input> in);

class FormatWriter {
 public:
  virtual ~FormatWriter() = default;
  virtual Status begin(Output& out, const PointCloud& first) = 0;
  virtual Status write(Output& out, const PointCloud& chunk) = 0;
  virtual Status finish(Output& out, std::uint64_t points) = 0;
};

using WriterPtr = std::unique_ptr<FormatWriter>;

// `fields`: CloudField bits to write (each format keeps what it can store).
WriterPtr makePlyWriter(std::uint32_t fields, const CloudWriteOptions& options);
WriterPtr makePcdWriter(std::uint32_t fields, const CloudWriteOptions& options);
WriterPtr makeLasWriter(std::uint32_t fields, const CloudWriteOptions& options);
WriterPtr makeXyzWriter(std::uint32_t fields, char separator);  // ' ' or ',' (.csv)

// Progress every ~1 % of the input bytes, and the cancel check, for a streaming loop.
class StreamTicker {
 public:
  StreamTicker(const Progress& p, const Input& in, const char* stage)
      : p_(p), in_(in), stage_(stage) {}
  // Returns Error::cancelled() when the user cancelled.
  Status tick() {
    if (p_.cancelled()) return Error::cancelled();
    const double f = in_.size() ? static_cast<double>(in_.tell()) / in_.size() : 1.0;
    if (f >= next_) {
      p_.report(f, stage_);
      next_ = f + 0.01;
    }
    return {};
  }

 private:
  const Progress& p_;
  const Input& in_;
  const char* stage_;
  double next_ = 0.0;
};

}  // namespace traverse::cloudio
