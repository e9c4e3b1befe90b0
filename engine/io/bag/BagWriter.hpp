#pragma once
// Writing ROS bag v2.0 files that rosbag (C++ and python3-rosbag) reads.
//
// Messages are gathered into chunks; a chunk is compressed and written when its data
// reaches `chunkThreshold` or spans `chunkMaxSpan` of message time, then the file is
// flushed. Each chunk carries its connection records and is followed by its index records,
// so a recorder killed mid-run loses at most the open chunk (~1 s) and reindexBag() /
// BagReader recover the rest. close() writes connection records and chunk infos and
// patches the bag header's index_pos. Not thread-safe: one writer, one thread.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "io/messages/Messages.hpp"

namespace traverse {

enum class BagCompression { None, Bz2, Lz4 };

struct BagWriterOptions {
  BagCompression compression = BagCompression::None;
  std::size_t chunkThreshold = 768 * 1024;  // [bytes] of uncompressed chunk data
  double chunkMaxSpan = 1.0;                // [s] of message time per chunk
};

class BagWriter {
 public:
  static Result<BagWriter> open(const std::string& path, const BagWriterOptions& options = {});

  BagWriter(BagWriter&&) noexcept;
  BagWriter& operator=(BagWriter&&) noexcept;
  ~BagWriter();  // closes the bag if close() was not called (errors are then lost)

  // Registers a connection; the returned id is passed to write().
  std::uint32_t addConnection(const std::string& topic, const std::string& type,
                              const std::string& md5sum, const std::string& definition,
                              const std::string& callerid = {}, bool latching = false);

  // `time` is the record (receive) time; `data` the ROS1-serialised message.
  Status write(std::uint32_t connection, msg::Time time, const std::uint8_t* data,
               std::size_t size);
  Status write(std::uint32_t connection, msg::Time time, const std::vector<std::uint8_t>& data) {
    return write(connection, time, data.data(), data.size());
  }

  // Closes the open chunk now (if it holds messages) and flushes the file: a recorder calls
  // it on a wall-clock timer so a quiet topic never keeps messages in memory for long.
  Status flush();

  Status close();

  std::uint64_t messagesWritten() const;

  struct Impl;

 private:
  explicit BagWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace traverse
