#pragma once
// Private: the MCAP record layout shared by the reader and the writer (opcodes, magic,
// CRC-32) and a bounds-checked little-endian cursor over record bytes.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace traverse::mcap::format {

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

inline constexpr std::size_t kRecordHead = 9;  // opcode u8 + length u64

// CRC-32 (IEEE 802.3, as zlib's crc32), continued from `crc` (0 to start).
std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

// Reads fields in order; after the first read past the end every read returns 0/empty and
// ok() is false, so a parser reads a whole record and checks once.
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  bool ok() const { return ok_; }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return ok_ ? n_ - pos_ : 0; }
  const std::uint8_t* here() const { return p_ + pos_; }

  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string string() {
    const std::uint32_t len = u32();
    if (!need(len)) return {};
    std::string s(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return s;
  }
  // A length-prefixed byte range (u32 or u64 prefix) inside the record; {nullptr, 0} on error.
  std::pair<const std::uint8_t*, std::size_t> bytes32() { return take(u32()); }
  std::pair<const std::uint8_t*, std::size_t> bytes64() { return take(u64()); }
  std::pair<const std::uint8_t*, std::size_t> take(std::uint64_t len) {
    if (!need(len)) return {nullptr, 0};
    const auto* at = p_ + pos_;
    pos_ += static_cast<std::size_t>(len);
    return {at, static_cast<std::size_t>(len)};
  }
  void skip(std::uint64_t len) { (void)take(len); }

 private:
  bool need(std::uint64_t len) {
    if (!ok_ || len > n_ - pos_) {
      ok_ = false;
      return false;
    }
    return true;
  }
  std::uint64_t le(int bytes) {
    if (!need(static_cast<std::uint64_t>(bytes))) return 0;
    std::uint64_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = v << 8 | p_[pos_ + static_cast<std::size_t>(i)];
    pos_ += static_cast<std::size_t>(bytes);
    return v;
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

// Appends little-endian fields (the writer).
struct Sink {
  std::vector<std::uint8_t> bytes;
  void u8(std::uint8_t v) { bytes.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void string(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    raw(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  }
  void raw(const std::uint8_t* p, std::size_t n) { bytes.insert(bytes.end(), p, p + n); }
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
};

}  // namespace traverse::mcap::format
