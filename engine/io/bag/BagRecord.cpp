#include "io/bag/BagRecord.hpp"

#include <cstring>

namespace traverse::bag {
namespace {

std::uint32_t loadU32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

bool hasSized(const Fields& f, const char* name, std::size_t size) {
  auto it = f.find(name);
  return it != f.end() && it->second.size() == size;
}

// The fields each op must carry (sizes for the binary ones), so that a random byte run is
// very unlikely to pass as a record during resynchronisation.
bool requiredFieldsPresent(std::uint8_t op, const Fields& f) {
  switch (op) {
    case kOpMessageData: return hasSized(f, "conn", 4) && hasSized(f, "time", 8);
    case kOpBagHeader:
      return hasSized(f, "index_pos", 8) && hasSized(f, "conn_count", 4) &&
             hasSized(f, "chunk_count", 4);
    case kOpIndexData:
      return hasSized(f, "ver", 4) && hasSized(f, "conn", 4) && hasSized(f, "count", 4);
    case kOpChunk: return f.count("compression") != 0 && hasSized(f, "size", 4);
    case kOpChunkInfo:
      return hasSized(f, "ver", 4) && hasSized(f, "chunk_pos", 8) &&
             hasSized(f, "start_time", 8) && hasSized(f, "end_time", 8) && hasSized(f, "count", 4);
    case kOpConnection: return hasSized(f, "conn", 4) && f.count("topic") != 0;
    default: return false;
  }
}

}  // namespace

std::optional<Fields> parseFields(const std::uint8_t* p, std::size_t n) {
  Fields fields;
  std::size_t i = 0;
  while (i < n) {
    if (n - i < 4) return std::nullopt;
    const std::uint32_t len = loadU32(p + i);
    i += 4;
    if (len > n - i) return std::nullopt;
    const char* s = reinterpret_cast<const char*>(p + i);
    const void* eq = std::memchr(s, '=', len);
    if (eq == nullptr) return std::nullopt;
    const std::size_t nameLen = static_cast<std::size_t>(static_cast<const char*>(eq) - s);
    fields[std::string(s, nameLen)] = std::string(s + nameLen + 1, len - nameLen - 1);
    i += len;
  }
  return fields;
}

std::optional<std::uint32_t> fieldU32(const Fields& f, const char* name) {
  auto it = f.find(name);
  if (it == f.end() || it->second.size() != 4) return std::nullopt;
  std::uint32_t v;
  std::memcpy(&v, it->second.data(), 4);
  return v;
}

std::optional<std::uint64_t> fieldU64(const Fields& f, const char* name) {
  auto it = f.find(name);
  if (it == f.end() || it->second.size() != 8) return std::nullopt;
  std::uint64_t v;
  std::memcpy(&v, it->second.data(), 8);
  return v;
}

std::optional<msg::Time> fieldTime(const Fields& f, const char* name) {
  auto it = f.find(name);
  if (it == f.end() || it->second.size() != 8) return std::nullopt;
  msg::Time t;
  std::memcpy(&t.sec, it->second.data(), 4);
  std::memcpy(&t.nsec, it->second.data() + 4, 4);
  return t;
}

std::optional<Record> parseRecord(const ByteSource& src, std::uint64_t pos,
                                  bool allowTruncatedData, std::uint32_t maxHeader) {
  const std::uint64_t size = src.size();
  std::uint8_t len4[4];
  if (!src.read(pos, len4, 4)) return std::nullopt;
  const std::uint32_t headerLen = loadU32(len4);
  if (headerLen < 8 || headerLen > maxHeader || headerLen > size - pos - 4) return std::nullopt;
  std::vector<std::uint8_t> header(headerLen);
  if (!src.read(pos + 4, header.data(), headerLen)) return std::nullopt;
  auto fields = parseFields(header.data(), headerLen);
  if (!fields) return std::nullopt;
  auto opIt = fields->find("op");
  if (opIt == fields->end() || opIt->second.size() != 1) return std::nullopt;
  Record r;
  r.pos = pos;
  r.op = static_cast<std::uint8_t>(opIt->second[0]);
  if (!requiredFieldsPresent(r.op, *fields)) return std::nullopt;
  r.fields = std::move(*fields);
  const std::uint64_t dataLenPos = pos + 4 + headerLen;
  if (!src.read(dataLenPos, len4, 4)) return std::nullopt;
  const std::uint32_t dataLen = loadU32(len4);
  r.dataPos = dataLenPos + 4;
  const std::uint64_t available = size - r.dataPos;
  r.dataLen = dataLen;
  if (dataLen > available) {
    if (!allowTruncatedData) return std::nullopt;
    r.dataLen = available;
    r.truncated = true;
  }
  return r;
}

void appendHeader(std::vector<std::uint8_t>& out,
                  const std::vector<std::pair<std::string, std::string>>& fields) {
  std::uint32_t total = 0;
  for (const auto& [k, v] : fields) total += static_cast<std::uint32_t>(4 + k.size() + 1 + v.size());
  auto put32 = [&out](std::uint32_t v) {
    const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
    out.insert(out.end(), b, b + 4);
  };
  put32(total);
  for (const auto& [k, v] : fields) {
    put32(static_cast<std::uint32_t>(k.size() + 1 + v.size()));
    out.insert(out.end(), k.begin(), k.end());
    out.push_back('=');
    out.insert(out.end(), v.begin(), v.end());
  }
}

std::string u32Field(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
std::string u64Field(std::uint64_t v) { return std::string(reinterpret_cast<const char*>(&v), 8); }
std::string timeField(const msg::Time& t) { return u32Field(t.sec) + u32Field(t.nsec); }

RecordScanner::RecordScanner(const ByteSource& src, std::uint64_t start, DamageFn onDamage,
                             bool allowTruncated)
    : src_(src), pos_(start), onDamage_(std::move(onDamage)), allowTruncated_(allowTruncated) {}

std::optional<Record> RecordScanner::next() {
  while (pos_ < src_.size()) {
    auto r = parseRecord(src_, pos_, allowTruncated_);
    if (r) {
      pos_ = r->end();
      return r;
    }
    const std::uint64_t bad = pos_;
    auto resumed = resync(pos_ + 1);
    if (onDamage_) onDamage_(bad, resumed ? *resumed : src_.size());
    if (!resumed) {
      pos_ = src_.size();
      return std::nullopt;
    }
    pos_ = *resumed;
  }
  return std::nullopt;
}

// Searches window by window for an offset where a complete record header parses. Headers
// of real records are small, so candidates are limited to 64 KiB headers, which lets the
// windows overlap by that much and never miss a header on a window boundary.
std::optional<std::uint64_t> RecordScanner::resync(std::uint64_t from) const {
  constexpr std::uint32_t kMaxResyncHeader = 64 * 1024;
  constexpr std::size_t kWindow = 1 << 20;
  std::vector<std::uint8_t> buf;
  const std::uint64_t size = src_.size();
  for (std::uint64_t base = from; base + 8 < size; base += kWindow - kMaxResyncHeader - 8) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kWindow, size - base));
    buf.resize(n);
    if (!src_.read(base, buf.data(), n)) return std::nullopt;
    const std::size_t last = n == kWindow ? kWindow - kMaxResyncHeader - 8 : n - 8;
    for (std::size_t i = 0; i < last; ++i) {
      const std::uint32_t headerLen = loadU32(&buf[i]);
      // Cheap filters first: a plausible length, then a first field that starts inside.
      if (headerLen < 8 || headerLen > kMaxResyncHeader) continue;
      if (loadU32(&buf[i + 4]) > headerLen - 4) continue;
      if (parseRecord(src_, base + i, true, kMaxResyncHeader)) return base + i;
    }
    if (n < kWindow) break;
  }
  return std::nullopt;
}

}  // namespace traverse::bag
