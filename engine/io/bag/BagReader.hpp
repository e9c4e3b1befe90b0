#pragma once
// Reading ROS bag v2.0 files (the format of `rosbag record`), with our own parser.
//
// open() uses the bag's index (connection records + chunk infos at index_pos, index records
// after each chunk) when it is intact. When the index is missing (a recorder killed before
// close(): index_pos 0), points past the end (a cut file), or is inconsistent, the file is
// SCANNED record by record from the start instead; after a damaged region the scanner
// resynchronises on the next plausible record. Everything readable is kept, and one warning
// sentence per problem goes to BagInfo::warnings and Progress::warn. Lengths are bounded by
// the file size, so corrupt bytes never make us allocate more than the file holds.
//
// read() delivers messages in time order (ties: connection order, then file order), like
// rosbag's read_messages(); only chunks holding selected messages are read and decompressed,
// one at a time, so memory stays at a few chunks whatever the bag size.
//
// Threading: a BagReader is immutable after open(); read() may run concurrently from several
// threads (each call keeps its own chunk cache).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "io/messages/Messages.hpp"

namespace traverse {

struct BagConnection {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;               // "sensor_msgs/PointCloud2"
  std::string md5sum;
  std::string messageDefinition;
  std::string callerid;           // empty when the bag does not say
  bool latching = false;
};

struct BagCompressionStats {
  std::string compression;  // "none", "bz2", "lz4"
  std::size_t chunks = 0;
  std::uint64_t compressedBytes = 0;    // chunk data as stored
  std::uint64_t uncompressedBytes = 0;  // chunk data after decompression (header `size`)
};

struct BagTopicInfo {
  std::string topic;
  std::string type;
  std::uint64_t messages = 0;
  std::size_t connections = 0;
  double frequency = 0.0;  // [Hz] 1 / median period, 0 when unknown (as rosbag info)
};

struct BagTypeInfo {
  std::string type;
  std::string md5sum;
};

struct BagInfo {
  std::string path;
  std::string version = "2.0";
  msg::Time start, end;  // first / last message time (chunk start/end, as rosbag)
  double duration() const { return end.toSec() - start.toSec(); }  // [s]
  std::uint64_t sizeBytes = 0;
  std::uint64_t messages = 0;
  std::vector<BagCompressionStats> compression;  // one per compression type seen
  std::vector<BagTypeInfo> types;                // sorted by type
  std::vector<BagTopicInfo> topics;              // sorted by topic
  std::size_t chunks = 0;
  bool indexed = true;  // false: the index was unusable and the file was scanned
  std::vector<std::string> warnings;
};

// One message as stored; `data` points into the reader's chunk buffer and is valid only
// during the callback.
struct BagMessageView {
  const BagConnection* connection = nullptr;
  msg::Time time;  // record time (receive time), not the header stamp
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

// Which messages to read. Empty `topics`: all. Times are inclusive bounds.
struct BagQuery {
  std::set<std::string> topics;
  std::optional<msg::Time> start;
  std::optional<msg::Time> end;
};

// Return an error to stop reading (that error is then returned by read()).
using BagMessageFn = std::function<Status(const BagMessageView&)>;

class BagReader {
 public:
  static Result<BagReader> open(const std::string& path,
                                const Progress& progress = Progress::none());
  // Parses a bag held in memory (fuzzing, network buffers); `name` is used in messages.
  static Result<BagReader> openMemory(std::vector<std::uint8_t> bytes,
                                      const std::string& name = "<memory>",
                                      const Progress& progress = Progress::none());

  BagReader(BagReader&&) noexcept;
  BagReader& operator=(BagReader&&) noexcept;
  ~BagReader();

  const BagInfo& info() const;
  const std::vector<BagConnection>& connections() const;
  const BagConnection* connection(std::uint32_t id) const;

  std::uint64_t count(const BagQuery& query = {}) const;  // messages read() would deliver

  // Damaged messages found while reading (a record that does not match the index, a chunk
  // that no longer decompresses) are skipped with a Progress warning.
  Status read(const BagQuery& query, const BagMessageFn& onMessage,
              const Progress& progress = Progress::none()) const;

  struct Impl;

 private:
  explicit BagReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace traverse
