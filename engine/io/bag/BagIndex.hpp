#pragma once
// Private: what BagReader knows after open(): connections, chunk locations and one index
// entry per message, built either from the bag's own index or by scanning.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/bag/BagReader.hpp"
#include "io/bag/BagRecord.hpp"
#include "io/bag/ByteSource.hpp"

namespace traverse {

namespace bag {

struct ChunkRef {
  std::uint64_t recordPos = 0;
  std::uint64_t dataPos = 0;
  std::uint64_t dataLen = 0;  // stored bytes present in the file
  std::string compression = "none";
  std::uint32_t uncompressedSize = 0;
  bool isChunk = true;  // false: a lone message record outside any chunk
  msg::Time start, end;
  std::map<std::uint32_t, std::uint64_t> counts;  // connection id -> messages
};

struct IndexEntry {
  std::uint64_t timeNs = 0;
  std::uint32_t connRank = 0;  // position in Impl::connections (tie-break like rosbag)
  std::uint32_t chunk = 0;     // index into Impl::chunks
  std::uint32_t offset = 0;    // record offset inside the uncompressed chunk data
};

std::optional<BagConnection> parseConnection(const Record& r, const std::vector<std::uint8_t>& data);

}  // namespace bag

struct BagReader::Impl {
  std::shared_ptr<bag::ByteSource> src;
  std::string name;  // path or memory name, prefixes messages
  std::vector<BagConnection> connections;
  std::map<std::uint32_t, std::size_t> connIndex;  // id -> position in connections
  std::vector<bag::ChunkRef> chunks;
  std::vector<bag::IndexEntry> entries;  // sorted by (time, connRank, chunk, offset)
  BagInfo info;

  void warn(const Progress& progress, const std::string& sentence);
  void addConnection(BagConnection c);
};

namespace bag {

// Fills impl from the bag's index; an Error says why the index cannot be used.
Status loadIndexed(BagReader::Impl& impl, const Progress& progress);
// Fills impl by reading every record from the start (after loadIndexed failed).
Status scanBag(BagReader::Impl& impl, const Progress& progress);
// Sorts the entries and computes BagInfo (counts, stats, frequencies).
void finalizeIndex(BagReader::Impl& impl);

}  // namespace bag
}  // namespace traverse
