#pragma once
// Writes MCAP files as rosbag2's MCAP storage plugin does: profile "ros2", schemas with
// encoding "ros2msg", channels with message encoding "cdr", messages in chunks (zstd by
// default, lz4 or none), a MessageIndex per channel after each chunk, and a summary
// (schemas, channels, statistics, chunk indexes, summary offsets) with the footer's CRC.
// Every CRC is written. The file goes to PATH.tmp and is renamed onto PATH by close(), so a
// reader never sees half a file under PATH; without close() (a crash) PATH.tmp holds every
// chunk finished so far (readable by McapReader's scan).
// Not thread-safe. Memory: one chunk of message bytes.
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "core/Result.hpp"

namespace traverse::mcap {

struct McapWriterSettings {
  std::string compression = "zstd";    // "zstd", "lz4" or "none"
  std::size_t chunkBytes = 4u << 20;   // [bytes] uncompressed; a chunk is closed past this
  std::string profile = "ros2";
  std::string library = "traverse";
};

class McapWriter {
 public:
  static Result<McapWriter> open(const std::string& path, const McapWriterSettings& settings = {});
  McapWriter(McapWriter&&) noexcept;
  McapWriter& operator=(McapWriter&&) noexcept;
  ~McapWriter();  // without close(): PATH.tmp is left as it is

  // Ids start at 1; a schema of the same name is returned again.
  Result<std::uint16_t> addSchema(const std::string& name, const std::string& encoding,
                                  const std::string& definition);
  Result<std::uint16_t> addChannel(const std::string& topic, std::uint16_t schemaId,
                                   const std::string& messageEncoding = "cdr",
                                   const std::map<std::string, std::string>& metadata = {});
  Status write(std::uint16_t channel, std::uint64_t logTimeNs, std::uint64_t publishTimeNs,
               const std::uint8_t* data, std::size_t size);
  Status close();

  struct Impl;

 private:
  explicit McapWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace traverse::mcap
