// BagReader: opening (index first, scan as fallback) and time-ordered reading.
#include "io/bag/BagReader.hpp"

#include <algorithm>
#include <cstring>

#include "io/bag/BagIndex.hpp"
#include "io/bag/ChunkCodec.hpp"

namespace traverse {

using bag::ChunkRef;
using bag::IndexEntry;

void BagReader::Impl::warn(const Progress& progress, const std::string& sentence) {
  info.warnings.push_back(sentence);
  progress.warn(sentence);
}

void BagReader::Impl::addConnection(BagConnection c) {
  if (connIndex.count(c.id) != 0) return;
  connIndex[c.id] = connections.size();
  connections.push_back(std::move(c));
}

namespace bag {

std::optional<BagConnection> parseConnection(const Record& r,
                                             const std::vector<std::uint8_t>& data) {
  auto header = parseFields(data.data(), data.size());
  auto id = fieldU32(r.fields, "conn");
  if (!header || !id) return std::nullopt;
  auto get = [&](const char* k) {
    auto it = header->find(k);
    return it == header->end() ? std::string() : it->second;
  };
  BagConnection c;
  c.id = *id;
  c.topic = r.fields.at("topic");
  c.type = get("type");
  c.md5sum = get("md5sum");
  c.messageDefinition = get("message_definition");
  c.callerid = get("callerid");
  c.latching = get("latching") == "1";
  if (c.type.empty()) return std::nullopt;
  return c;
}

namespace {

Result<std::vector<std::uint8_t>> readData(const ByteSource& src, const Record& r) {
  std::vector<std::uint8_t> data(static_cast<std::size_t>(r.dataLen));
  if (!src.read(r.dataPos, data.data(), data.size())) return Error::io("read failed");
  return data;
}

// Index records (op 0x04) follow each chunk; they give every message's time and offset.
Status readChunkIndex(BagReader::Impl& impl, ChunkRef& chunk, std::uint32_t chunkNo,
                      std::uint64_t pos, std::uint64_t expected) {
  std::uint64_t found = 0;
  while (found < expected) {
    auto r = parseRecord(*impl.src, pos, false);
    if (!r || r->op != kOpIndexData) break;
    const std::uint32_t conn = *fieldU32(r->fields, "conn");
    const std::uint32_t count = *fieldU32(r->fields, "count");
    if (*fieldU32(r->fields, "ver") != 1 || r->dataLen != std::uint64_t{count} * 12 ||
        impl.connIndex.count(conn) == 0) {
      return Error::format("index record at byte " + std::to_string(pos) + " is inconsistent");
    }
    auto data = readData(*impl.src, *r);
    if (!data.ok()) return data.error();
    const std::uint32_t rank = static_cast<std::uint32_t>(impl.connIndex[conn]);
    for (std::uint32_t i = 0; i < count; ++i) {
      const std::uint8_t* e = data->data() + i * 12;
      msg::Time t;
      std::uint32_t offset;
      std::memcpy(&t.sec, e, 4);
      std::memcpy(&t.nsec, e + 4, 4);
      std::memcpy(&offset, e + 8, 4);
      if (offset >= chunk.uncompressedSize) {
        return Error::format("index record at byte " + std::to_string(pos) +
                             " points outside its chunk");
      }
      impl.entries.push_back({t.toNsec(), rank, chunkNo, offset});
    }
    found += count;
    pos = r->end();
  }
  if (found != expected) {
    return Error::format("chunk at byte " + std::to_string(chunk.recordPos) + " has " +
                         std::to_string(found) + " indexed messages, its chunk info says " +
                         std::to_string(expected));
  }
  return {};
}

Status readChunkInfo(BagReader::Impl& impl, const Record& info, std::uint32_t chunkNo) {
  if (*fieldU32(info.fields, "ver") != 1) return Error::format("chunk info version is not 1");
  const std::uint32_t count = *fieldU32(info.fields, "count");
  if (info.dataLen != std::uint64_t{count} * 8) return Error::format("chunk info is inconsistent");
  auto data = readData(*impl.src, info);
  if (!data.ok()) return data.error();
  const std::uint64_t chunkPos = *fieldU64(info.fields, "chunk_pos");
  auto rec = parseRecord(*impl.src, chunkPos, false);
  if (!rec || rec->op != kOpChunk) {
    return Error::format("chunk at byte " + std::to_string(chunkPos) + " is missing or truncated");
  }
  ChunkRef c;
  c.recordPos = chunkPos;
  c.dataPos = rec->dataPos;
  c.dataLen = rec->dataLen;
  c.compression = rec->fields.at("compression");
  c.uncompressedSize = *fieldU32(rec->fields, "size");
  c.start = *fieldTime(info.fields, "start_time");
  c.end = *fieldTime(info.fields, "end_time");
  std::uint64_t total = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    std::uint32_t conn, n;
    std::memcpy(&conn, data->data() + i * 8, 4);
    std::memcpy(&n, data->data() + i * 8 + 4, 4);
    c.counts[conn] += n;
    total += n;
  }
  TRAVERSE_TRY(readChunkIndex(impl, c, chunkNo, rec->end(), total));
  impl.chunks.push_back(std::move(c));
  return {};
}

}  // namespace

Status loadIndexed(BagReader::Impl& impl, const Progress& progress) {
  auto header = parseRecord(*impl.src, kMagicSize, false);
  if (!header || header->op != kOpBagHeader) return Error::format("the bag header record is damaged");
  const std::uint64_t indexPos = *fieldU64(header->fields, "index_pos");
  const std::uint32_t connCount = *fieldU32(header->fields, "conn_count");
  const std::uint32_t chunkCount = *fieldU32(header->fields, "chunk_count");
  if (indexPos == 0) return Error::format("the bag has no index (it was not closed)");
  if (indexPos >= impl.src->size()) return Error::format("the index lies past the end of the file");
  std::uint64_t pos = indexPos;
  for (std::uint32_t i = 0; i < connCount; ++i) {
    auto r = parseRecord(*impl.src, pos, false);
    if (!r || r->op != kOpConnection) return Error::format("a connection record of the index is damaged");
    auto data = readData(*impl.src, *r);
    if (!data.ok()) return data.error();
    auto c = parseConnection(*r, *data);
    if (!c) return Error::format("a connection record of the index is damaged");
    impl.addConnection(std::move(*c));
    pos = r->end();
  }
  for (std::uint32_t i = 0; i < chunkCount; ++i) {
    if (progress.cancelled()) return Error::cancelled();
    auto r = parseRecord(*impl.src, pos, false);
    if (!r || r->op != kOpChunkInfo) return Error::format("a chunk info record of the index is damaged");
    TRAVERSE_TRY(readChunkInfo(impl, *r, i));
    pos = r->end();
    progress.report(0.9 * (i + 1) / chunkCount, "reading the bag index");
  }
  return {};
}

}  // namespace bag

namespace {

Result<BagReader::Impl*> openImpl(BagReader::Impl& impl, const Progress& progress) {
  std::uint8_t magic[bag::kMagicSize] = {};
  if (!impl.src->read(0, magic, bag::kMagicSize) ||
      std::memcmp(magic, bag::kMagic, bag::kMagicSize) != 0) {
    if (std::memcmp(magic, "#ROSBAG V", 9) == 0) {
      return Error::unsupported(impl.name + ": only ROS bag version 2.0 is supported");
    }
    return Error::format(impl.name + ": is not a ROS bag (no '#ROSBAG V2.0' line)");
  }
  impl.info.path = impl.name;
  impl.info.sizeBytes = impl.src->size();
  Status indexed = bag::loadIndexed(impl, progress);
  if (!indexed.ok() && indexed.error().kind == ErrorKind::Cancelled) return indexed.error();
  if (!indexed.ok()) {
    impl.connections.clear();
    impl.connIndex.clear();
    impl.chunks.clear();
    impl.entries.clear();
    impl.info.indexed = false;
    impl.warn(progress, impl.name + ": " + indexed.error().message +
                            ", so the bag was scanned record by record.");
    TRAVERSE_TRY(bag::scanBag(impl, progress));
    if (impl.entries.empty() && impl.connections.empty()) {
      return Error::format(impl.name + ": no readable record found in the bag");
    }
  }
  bag::finalizeIndex(impl);
  progress.report(1.0, "bag opened");
  return &impl;
}

}  // namespace

BagReader::BagReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BagReader::BagReader(BagReader&&) noexcept = default;
BagReader& BagReader::operator=(BagReader&&) noexcept = default;
BagReader::~BagReader() = default;

Result<BagReader> BagReader::open(const std::string& path, const Progress& progress) {
  auto src = bag::openFileSource(path);
  if (!src.ok()) return src.error();
  auto impl = std::make_unique<Impl>();
  impl->src = *src;
  impl->name = path;
  auto r = openImpl(*impl, progress);
  if (!r.ok()) return r.error();
  return BagReader(std::move(impl));
}

Result<BagReader> BagReader::openMemory(std::vector<std::uint8_t> bytes, const std::string& name,
                                        const Progress& progress) {
  auto impl = std::make_unique<Impl>();
  impl->src = bag::memorySource(std::move(bytes));
  impl->name = name;
  auto r = openImpl(*impl, progress);
  if (!r.ok()) return r.error();
  return BagReader(std::move(impl));
}

const BagInfo& BagReader::info() const { return impl_->info; }
const std::vector<BagConnection>& BagReader::connections() const { return impl_->connections; }
const BagConnection* BagReader::connection(std::uint32_t id) const {
  auto it = impl_->connIndex.find(id);
  return it == impl_->connIndex.end() ? nullptr : &impl_->connections[it->second];
}

namespace {

struct Selection {
  std::vector<bool> rank;  // connection rank selected
  std::uint64_t startNs = 0, endNs = ~0ull;
};

Selection select(const BagReader::Impl& impl, const BagQuery& q) {
  Selection s;
  s.rank.resize(impl.connections.size(), q.topics.empty());
  for (std::size_t i = 0; i < impl.connections.size(); ++i) {
    if (q.topics.count(impl.connections[i].topic) != 0) s.rank[i] = true;
  }
  if (q.start) s.startNs = q.start->toNsec();
  if (q.end) s.endNs = q.end->toNsec();
  return s;
}

// The decompressed data of the last few chunks used by one read() call.
class ChunkCache {
 public:
  explicit ChunkCache(const BagReader::Impl& impl) : impl_(impl) {}

  // nullptr when the chunk cannot be read at all (already warned).
  const std::vector<std::uint8_t>* get(std::uint32_t chunk, const Progress& progress) {
    for (auto& [idx, bytes] : slots_) {
      if (idx == chunk) return &bytes;
    }
    if (failed_.count(chunk) != 0) return nullptr;
    const ChunkRef& c = impl_.chunks[chunk];
    // The evicted chunk's buffer is refilled (no zeroing, no fresh pages for every chunk).
    std::vector<std::uint8_t> raw = std::move(spare_);
    raw.resize(static_cast<std::size_t>(c.dataLen));
    std::vector<std::uint8_t> bytes;
    std::string problem;
    if (!impl_.src->read(c.dataPos, raw.data(), raw.size())) {
      problem = "cannot be read";
    } else if (c.compression == "none") {
      bytes = std::move(raw);
    } else {
      auto d = bag::decompressChunk(c.compression, raw.data(), raw.size(), c.uncompressedSize);
      if (!d.ok()) {
        problem = d.error().message;
      } else {
        if (!d->complete) problem = d->problem;
        bytes = std::move(d->bytes);
      }
    }
    if (!problem.empty()) {
      progress.warn(impl_.name + ": chunk at byte " + std::to_string(c.recordPos) + ": " + problem +
                    "; its readable messages are kept.");
      if (bytes.empty()) {
        failed_.insert(chunk);
        return nullptr;
      }
    }
    if (slots_.size() >= 3) {
      spare_ = std::move(slots_.front().second);
      slots_.erase(slots_.begin());
    }
    slots_.emplace_back(chunk, std::move(bytes));
    return &slots_.back().second;
  }

 private:
  const BagReader::Impl& impl_;
  std::vector<std::pair<std::uint32_t, std::vector<std::uint8_t>>> slots_;
  std::vector<std::uint8_t> spare_;  // an evicted chunk's bytes, reused for the next one
  std::set<std::uint32_t> failed_;
};

// Checks that the record at the entry's offset is the message the index promises.
bool locate(const std::vector<std::uint8_t>& chunk, const IndexEntry& e, std::uint32_t connId,
            BagMessageView& view) {
  auto src = bag::memoryView(chunk.data(), chunk.size());
  auto r = bag::parseRecord(*src, e.offset, false, 64 * 1024);
  if (!r || r->op != bag::kOpMessageData) return false;
  auto t = bag::fieldTime(r->fields, "time");
  if (*bag::fieldU32(r->fields, "conn") != connId || t->toNsec() != e.timeNs) return false;
  view.time = *t;
  view.data = chunk.data() + r->dataPos;
  view.size = static_cast<std::size_t>(r->dataLen);
  return true;
}

}  // namespace

std::uint64_t BagReader::count(const BagQuery& query) const {
  const Selection s = select(*impl_, query);
  std::uint64_t n = 0;
  for (const IndexEntry& e : impl_->entries) {
    n += s.rank[e.connRank] && e.timeNs >= s.startNs && e.timeNs <= s.endNs;
  }
  return n;
}

Status BagReader::read(const BagQuery& query, const BagMessageFn& onMessage,
                       const Progress& progress) const {
  const Selection s = select(*impl_, query);
  const auto& entries = impl_->entries;
  auto it = std::lower_bound(entries.begin(), entries.end(), s.startNs,
                             [](const IndexEntry& e, std::uint64_t t) { return e.timeNs < t; });
  ChunkCache cache(*impl_);
  std::size_t damaged = 0;
  const std::size_t total = entries.size();
  for (; it != entries.end() && it->timeNs <= s.endNs; ++it) {
    if (!s.rank[it->connRank]) continue;
    const std::size_t done = static_cast<std::size_t>(it - entries.begin());
    if ((done & 255) == 0) {
      if (progress.cancelled()) return Error::cancelled();
      progress.report(static_cast<double>(done) / static_cast<double>(total), "reading messages");
    }
    const std::vector<std::uint8_t>* chunk = cache.get(it->chunk, progress);
    BagMessageView view;
    view.connection = &impl_->connections[it->connRank];
    if (chunk == nullptr || !locate(*chunk, *it, view.connection->id, view)) {
      ++damaged;
      continue;
    }
    TRAVERSE_TRY(onMessage(view));
  }
  if (damaged != 0) {
    progress.warn(impl_->name + ": " + std::to_string(damaged) +
                  " damaged messages were skipped while reading.");
  }
  progress.report(1.0, "messages read");
  return {};
}

}  // namespace traverse
