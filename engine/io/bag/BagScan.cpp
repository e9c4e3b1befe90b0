// Recovery path: reading a bag whose index is unusable by walking every record, and the
// summary (BagInfo) computed from whatever index we ended up with.
#include <algorithm>
#include <cmath>

#include "io/bag/BagIndex.hpp"
#include "io/bag/ChunkCodec.hpp"

namespace traverse::bag {
namespace {

std::string at(std::uint64_t pos) { return "at byte " + std::to_string(pos); }

// Collects connections and messages from the records inside one (decompressed) chunk.
void scanChunkRecords(BagReader::Impl& impl, const std::vector<std::uint8_t>& bytes,
                      ChunkRef& chunk, std::uint32_t chunkNo, const Progress& progress) {
  auto src = memoryView(bytes.data(), bytes.size());
  bool damaged = false;
  RecordScanner scanner(*src, 0, [&](std::uint64_t, std::uint64_t) { damaged = true; }, false);
  std::size_t unknownConn = 0;
  while (auto r = scanner.next()) {
    if (r->op == kOpConnection) {
      std::vector<std::uint8_t> data(bytes.begin() + static_cast<std::ptrdiff_t>(r->dataPos),
                                     bytes.begin() + static_cast<std::ptrdiff_t>(r->end()));
      if (auto c = parseConnection(*r, data)) impl.addConnection(std::move(*c));
    } else if (r->op == kOpMessageData) {
      const std::uint32_t conn = *fieldU32(r->fields, "conn");
      auto idx = impl.connIndex.find(conn);
      if (idx == impl.connIndex.end()) {
        ++unknownConn;
        continue;
      }
      const msg::Time t = *fieldTime(r->fields, "time");
      impl.entries.push_back({t.toNsec(), static_cast<std::uint32_t>(idx->second), chunkNo,
                              static_cast<std::uint32_t>(r->pos)});
      if (chunk.counts.empty() || t < chunk.start) chunk.start = t;
      if (chunk.counts.empty() || chunk.end < t) chunk.end = t;
      ++chunk.counts[conn];
    }
  }
  if (damaged) {
    impl.warn(progress, impl.name + ": chunk " + at(chunk.recordPos) +
                            " contains damaged records; the readable ones were kept.");
  }
  if (unknownConn != 0) {
    impl.warn(progress, impl.name + ": " + std::to_string(unknownConn) + " messages in chunk " +
                            at(chunk.recordPos) + " have no connection record and were dropped.");
  }
}

void scanChunk(BagReader::Impl& impl, const Record& r, const Progress& progress) {
  ChunkRef c;
  c.recordPos = r.pos;
  c.dataPos = r.dataPos;
  c.dataLen = r.dataLen;
  c.compression = r.fields.at("compression");
  c.uncompressedSize = *fieldU32(r.fields, "size");
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(r.dataLen));
  if (!impl.src->read(r.dataPos, raw.data(), raw.size())) return;
  auto d = decompressChunk(c.compression, raw.data(), raw.size(), c.uncompressedSize);
  if (!d.ok()) {
    impl.warn(progress, impl.name + ": chunk " + at(r.pos) + ": " + d.error().message + ".");
    return;
  }
  if (r.truncated) {
    impl.warn(progress, impl.name + ": chunk " + at(r.pos) +
                            " is truncated; the messages before the cut were kept.");
  } else if (!d->complete) {
    impl.warn(progress, impl.name + ": chunk " + at(r.pos) + ": " + d->problem +
                            "; the messages before the damage were kept.");
  }
  if (c.compression == "none" || !d->complete) {
    // Offsets then refer to the bytes we really have; keep the declared size consistent.
    c.uncompressedSize = static_cast<std::uint32_t>(d->bytes.size());
  }
  const auto chunkNo = static_cast<std::uint32_t>(impl.chunks.size());
  scanChunkRecords(impl, d->bytes, c, chunkNo, progress);
  if (!c.counts.empty() || c.isChunk) impl.chunks.push_back(std::move(c));
}

// A message record outside any chunk becomes a one-record pseudo chunk.
void scanLoneMessage(BagReader::Impl& impl, const Record& r) {
  const std::uint32_t conn = *fieldU32(r.fields, "conn");
  auto idx = impl.connIndex.find(conn);
  if (idx == impl.connIndex.end() || r.truncated) return;
  ChunkRef c;
  c.isChunk = false;
  c.recordPos = r.pos;
  c.dataPos = r.pos;
  c.dataLen = r.end() - r.pos;
  c.uncompressedSize = static_cast<std::uint32_t>(c.dataLen);
  c.start = c.end = *fieldTime(r.fields, "time");
  c.counts[conn] = 1;
  impl.entries.push_back({c.start.toNsec(), static_cast<std::uint32_t>(idx->second),
                          static_cast<std::uint32_t>(impl.chunks.size()), 0});
  impl.chunks.push_back(std::move(c));
}

}  // namespace

Status scanBag(BagReader::Impl& impl, const Progress& progress) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> damage;
  RecordScanner scanner(*impl.src, kMagicSize, [&](std::uint64_t bad, std::uint64_t resumed) {
    damage.emplace_back(bad, resumed);
  });
  const double size = static_cast<double>(std::max<std::uint64_t>(1, impl.src->size()));
  while (auto r = scanner.next()) {
    if (progress.cancelled()) return Error::cancelled();
    progress.report(static_cast<double>(r->pos) / size, "scanning the bag");
    if (r->op == kOpChunk) {
      scanChunk(impl, *r, progress);
      // A compressed chunk cut short by a corrupt length would hide the chunks after it:
      // look for records again right after its header. (Uncompressed chunks need not: their
      // inner scan already walks on into whatever follows.)
      if (r->truncated && r->fields.at("compression") != "none") scanner.seek(r->dataPos);
    } else if (r->op == kOpConnection && !r->truncated) {
      std::vector<std::uint8_t> data(static_cast<std::size_t>(r->dataLen));
      if (impl.src->read(r->dataPos, data.data(), data.size())) {
        if (auto c = parseConnection(*r, data)) impl.addConnection(std::move(*c));
      }
    } else if (r->op == kOpMessageData) {
      scanLoneMessage(impl, *r);
    }
  }
  for (const auto& [bad, resumed] : damage) {
    const std::string tail = resumed >= impl.src->size()
                                 ? "; nothing readable follows."
                                 : "; reading resumed at byte " + std::to_string(resumed) + ".";
    impl.warn(progress, impl.name + ": unreadable bytes " + at(bad) + tail);
  }
  return {};
}

namespace {

double toSec(std::uint64_t ns) {
  // As genpy's Time.to_sec(): float(secs) + float(nsecs) / 1e9.
  return static_cast<double>(ns / 1000000000ull) + static_cast<double>(ns % 1000000000ull) / 1e9;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

void computeTopics(BagReader::Impl& impl) {
  BagInfo& info = impl.info;
  std::map<std::string, BagTopicInfo> topics;
  std::map<std::string, std::vector<std::uint64_t>> stamps;
  for (const auto& c : impl.connections) {
    auto& t = topics[c.topic];
    if (t.connections++ == 0) {
      t.topic = c.topic;
      t.type = c.type;
    }
  }
  for (const auto& e : impl.entries) {
    const std::string& topic = impl.connections[e.connRank].topic;
    ++topics[topic].messages;
    stamps[topic].push_back(e.timeNs);
  }
  for (auto& [name, t] : topics) {
    const auto& s = stamps[name];
    if (s.size() > 1) {
      std::vector<double> periods;
      periods.reserve(s.size() - 1);
      for (std::size_t i = 1; i < s.size(); ++i) periods.push_back(toSec(s[i]) - toSec(s[i - 1]));
      const double m = median(std::move(periods));
      if (m > 0.0) t.frequency = 1.0 / m;
    }
    info.topics.push_back(t);
  }
  std::map<std::string, std::string> types;
  for (const auto& c : impl.connections) types.emplace(c.type, c.md5sum);
  for (const auto& [type, md5] : types) info.types.push_back({type, md5});
}

}  // namespace

void finalizeIndex(BagReader::Impl& impl) {
  std::sort(impl.entries.begin(), impl.entries.end(), [](const IndexEntry& a, const IndexEntry& b) {
    if (a.timeNs != b.timeNs) return a.timeNs < b.timeNs;
    if (a.connRank != b.connRank) return a.connRank < b.connRank;
    if (a.chunk != b.chunk) return a.chunk < b.chunk;
    return a.offset < b.offset;
  });
  BagInfo& info = impl.info;
  info.messages = impl.entries.size();
  info.chunks = 0;
  std::map<std::string, BagCompressionStats> stats;
  bool first = true;
  for (const auto& c : impl.chunks) {
    if (c.isChunk) {
      ++info.chunks;
      auto& s = stats[c.compression];
      s.compression = c.compression;
      ++s.chunks;
      s.compressedBytes += c.dataLen;
      s.uncompressedBytes += c.uncompressedSize;
    }
    if (c.counts.empty()) continue;
    if (first || c.start < info.start) info.start = c.start;
    if (first || info.end < c.end) info.end = c.end;
    first = false;
  }
  // rosbag info takes the first chunk's start and the last chunk's end.
  if (!impl.chunks.empty() && impl.info.indexed) {
    info.start = impl.chunks.front().start;
    info.end = impl.chunks.back().end;
  }
  for (auto& [name, s] : stats) info.compression.push_back(s);
  computeTopics(impl);
}

}  // namespace traverse::bag
