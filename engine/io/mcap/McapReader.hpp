#pragma once
// Reads MCAP files (https://mcap.dev/spec, version 0 magic "\x89MCAP0\r\n"), the default
// storage of rosbag2 since Iron: schema, channel and message records, chunks compressed with
// none, lz4 (frame format) or zstd, with their CRCs checked when written (0 = not written).
//
// open() uses the summary section (schemas, channels, statistics, chunk indexes) when the
// footer points at a readable one; then forEachMessage() decompresses only the chunks whose
// message indexes hold a wanted channel and delivers their messages through those indexes.
// When the file has no summary or was cut off (a recorder that died, a copy that stopped),
// the data section is SCANNED record by record from the start up to the first record that
// does not fit: everything before the cut is read and one warning sentence (summary().warnings
// and Progress::warn) says where the file was cut and what was lost.
//
// Messages are delivered chunk by chunk in file order, by log time inside each chunk (ties:
// file order), as rosbag2 writes them (its chunks do not overlap in time). Payloads are the
// raw bytes in the channel's message encoding ("cdr" for ROS 2; io/rosbag2/CdrMessages.hpp
// decodes them). Every length is bounded by the bytes that hold it, so a corrupt file never
// makes the reader allocate more than its chunks' declared (and checked) sizes.
//
// Threading: a McapReader is immutable after open(); forEachMessage() may run from several
// threads at once. open() maps the file read-only (only the chunks read are paged in), so a
// file must not be truncated while a reader has it open.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::mcap {

struct McapSchema {
  std::uint16_t id = 0;
  std::string name;      // "sensor_msgs/msg/PointCloud2"
  std::string encoding;  // "ros2msg", "ros2idl", ...
  std::string data;      // the definition text
};

struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schemaId = 0;  // 0: no schema
  std::string topic;
  std::string messageEncoding;  // "cdr"
  std::map<std::string, std::string> metadata;
  std::uint64_t messageCount = 0;
};

struct McapSummary {
  std::string path;
  std::string profile;  // header profile ("ros2")
  std::string library;  // header library (the writer)
  std::uint64_t sizeBytes = 0;
  std::uint64_t messageCount = 0;
  std::uint64_t startNs = 0, endNs = 0;  // first / last message log time [ns]
  std::size_t chunkCount = 0;
  std::set<std::string> compressions;  // of the chunks ("" is none)
  std::vector<McapSchema> schemas;     // by id
  std::vector<McapChannel> channels;   // by id
  bool indexed = false;  // true: the summary section was used; false: the file was scanned
  bool truncated = false;  // the file ends inside a record (read up to there)
  std::vector<std::string> warnings;
  const McapChannel* channel(std::uint16_t id) const;
  const McapSchema* schema(std::uint16_t id) const;
};

// One message; `data` is valid only during the callback.
struct McapMessageView {
  const McapChannel* channel = nullptr;
  std::uint32_t sequence = 0;
  std::uint64_t logTimeNs = 0, publishTimeNs = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

using McapMessageFn = std::function<Status(const McapMessageView&)>;

class McapReader {
 public:
  static Result<McapReader> open(const std::string& path,
                                 const Progress& progress = Progress::none());
  static Result<McapReader> openMemory(std::vector<std::uint8_t> bytes,
                                       const std::string& name = "<memory>",
                                       const Progress& progress = Progress::none());

  const McapSummary& summary() const;

  // The messages of the named topics (all when empty). A sink error stops the read and is
  // returned. A chunk that no longer decompresses or fails its CRC is skipped with a warning.
  Status forEachMessage(const std::set<std::string>& topics, const McapMessageFn& sink,
                        const Progress& progress = Progress::none()) const;

  struct Impl;
  McapReader(McapReader&&) noexcept;
  McapReader& operator=(McapReader&&) noexcept;
  ~McapReader();

 private:
  explicit McapReader(std::unique_ptr<Impl> impl);
  static Result<McapReader> finishOpen(std::unique_ptr<Impl> impl, const std::string& name,
                                       const Progress& progress);
  std::unique_ptr<Impl> impl_;
};

// True when the bytes start with the MCAP magic.
bool isMcapMagic(const std::uint8_t* data, std::size_t size);

}  // namespace traverse::mcap
