#pragma once
// Private: bag v2.0 records (ROS wiki "Bags/Format/2.0"): header_len, header fields
// `name=value` each prefixed by its uint32 length, data_len, data. Parsing is bounded by the
// source size; a RecordScanner walks records and, after a damaged one, resynchronises on the
// next plausible record header.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/bag/ByteSource.hpp"
#include "io/messages/Messages.hpp"

namespace traverse::bag {

enum Op : std::uint8_t {
  kOpMessageData = 0x02,
  kOpBagHeader = 0x03,
  kOpIndexData = 0x04,
  kOpChunk = 0x05,
  kOpChunkInfo = 0x06,
  kOpConnection = 0x07,
};

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicSize = 13;
constexpr std::size_t kBagHeaderRecordSize = 4096;  // the bag header record is padded to this
constexpr std::uint32_t kMaxHeaderLength = 1u << 20;  // no real record header is near 1 MiB

using Fields = std::map<std::string, std::string>;

std::optional<Fields> parseFields(const std::uint8_t* p, std::size_t n);
std::optional<std::uint32_t> fieldU32(const Fields& f, const char* name);
std::optional<std::uint64_t> fieldU64(const Fields& f, const char* name);
std::optional<msg::Time> fieldTime(const Fields& f, const char* name);

struct Record {
  std::uint64_t pos = 0;      // offset of header_len
  std::uint8_t op = 0;
  Fields fields;
  std::uint64_t dataPos = 0;  // offset of the data bytes
  std::uint64_t dataLen = 0;  // bytes present (less than declared when truncated)
  bool truncated = false;     // data_len ran past the end of the source
  std::uint64_t end() const { return dataPos + dataLen; }
};

// Parses the record at pos. Fails (nullopt) unless the header is complete and well formed
// and carries the fields its op requires. Data running past the end is accepted only when
// allowTruncatedData (then `truncated` is set).
std::optional<Record> parseRecord(const ByteSource& src, std::uint64_t pos,
                                  bool allowTruncatedData, std::uint32_t maxHeader = kMaxHeaderLength);

// Serialises a header (fields in the given order) into out.
void appendHeader(std::vector<std::uint8_t>& out,
                  const std::vector<std::pair<std::string, std::string>>& fields);
std::string u32Field(std::uint32_t v);
std::string u64Field(std::uint64_t v);
std::string timeField(const msg::Time& t);

// Walks the records of a source from `start`. After a record that does not parse, it warns
// once per damaged region (through onDamage, with the byte offset) and searches forward for
// the next plausible record.
class RecordScanner {
 public:
  using DamageFn = std::function<void(std::uint64_t pos, std::uint64_t resumedAt)>;
  // allowTruncated: a record whose data runs past the end is returned (flagged) instead
  // of being treated as damage (right for a cut file, wrong inside a chunk).
  RecordScanner(const ByteSource& src, std::uint64_t start, DamageFn onDamage,
                bool allowTruncated = true);

  // Next record, or nullopt at the end of the source.
  std::optional<Record> next();
  std::uint64_t position() const { return pos_; }
  void seek(std::uint64_t pos) { pos_ = pos; }

 private:
  std::optional<std::uint64_t> resync(std::uint64_t from) const;
  const ByteSource& src_;
  std::uint64_t pos_;
  DamageFn onDamage_;
  bool allowTruncated_;
};

}  // namespace traverse::bag
