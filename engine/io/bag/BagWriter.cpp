// Bag layout written: magic, 4096-byte bag header record, then per chunk: chunk record
// (connection + message records inside) followed by one index record per connection used;
// finally the index section (all connection records, then one chunk info per chunk).
#include "io/bag/BagWriter.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

#include "io/bag/BagRecord.hpp"
#include "io/bag/ChunkCodec.hpp"

namespace traverse {

using bag::appendHeader;
using bag::timeField;
using bag::u32Field;
using bag::u64Field;

namespace {

struct ConnectionEntry {
  std::string topic;
  std::vector<std::pair<std::string, std::string>> header;  // the connection header fields
};

struct IndexPoint {
  msg::Time time;
  std::uint32_t offset;
};

struct ChunkInfo {
  std::uint64_t pos = 0;
  msg::Time start, end;
  std::map<std::uint32_t, std::uint32_t> counts;
};

void appendU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
  out.insert(out.end(), b, b + 4);
}

std::string op(bag::Op o) { return std::string(1, static_cast<char>(o)); }

std::vector<std::uint8_t> connectionRecord(std::uint32_t id, const ConnectionEntry& c) {
  std::vector<std::uint8_t> out;
  appendHeader(out, {{"op", op(bag::kOpConnection)}, {"conn", u32Field(id)}, {"topic", c.topic}});
  std::vector<std::uint8_t> data;
  appendHeader(data, c.header);
  // appendHeader prefixed the total length: that is exactly data_len + data.
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

}  // namespace

struct BagWriter::Impl {
  std::string path;
  BagWriterOptions options;
  std::FILE* file = nullptr;
  std::vector<ConnectionEntry> connections;
  std::set<std::uint32_t> connectionsWritten;  // connection record already in some chunk
  std::vector<std::uint8_t> chunk;             // uncompressed data of the open chunk
  std::map<std::uint32_t, std::vector<IndexPoint>> chunkIndex;
  ChunkInfo open;
  std::vector<ChunkInfo> chunks;
  std::uint64_t messages = 0;

  Status fail(const std::string& what) {
    return Error::io(path + ": " + what + " (" + std::strerror(errno) + ")");
  }
  Status put(const void* p, std::size_t n) {
    if (std::fwrite(p, 1, n, file) != n) return fail("write failed");
    return {};
  }
  Status put(const std::vector<std::uint8_t>& v) { return put(v.data(), v.size()); }
  std::uint64_t tell() const { return static_cast<std::uint64_t>(ftello(file)); }

  Status writeBagHeader(std::uint64_t indexPos) {
    std::vector<std::uint8_t> rec;
    appendHeader(rec, {{"op", op(bag::kOpBagHeader)}, {"index_pos", u64Field(indexPos)},
                       {"conn_count", u32Field(static_cast<std::uint32_t>(connections.size()))},
                       {"chunk_count", u32Field(static_cast<std::uint32_t>(chunks.size()))}});
    const std::size_t padding = bag::kBagHeaderRecordSize - rec.size() - 4;
    appendU32(rec, static_cast<std::uint32_t>(padding));
    rec.insert(rec.end(), padding, ' ');
    return put(rec);
  }

  Status flushChunk() {
    if (chunk.empty()) return {};
    const char* name = options.compression == BagCompression::Bz2   ? "bz2"
                       : options.compression == BagCompression::Lz4 ? "lz4"
                                                                    : "none";
    std::vector<std::uint8_t> compressed;
    if (options.compression != BagCompression::None) {
      auto c = bag::compressChunk(name, chunk.data(), chunk.size());
      if (!c.ok()) return c.error();
      compressed = std::move(*c);
    }
    const std::vector<std::uint8_t>& data = compressed.empty() ? chunk : compressed;
    open.pos = tell();
    std::vector<std::uint8_t> rec;
    appendHeader(rec, {{"op", op(bag::kOpChunk)}, {"compression", name},
                       {"size", u32Field(static_cast<std::uint32_t>(chunk.size()))}});
    appendU32(rec, static_cast<std::uint32_t>(data.size()));
    TRAVERSE_TRY(put(rec));
    TRAVERSE_TRY(put(data));
    TRAVERSE_TRY(writeChunkIndex());
    if (std::fflush(file) != 0) return fail("flush failed");
    chunks.push_back(open);
    open = ChunkInfo{};
    chunk.clear();
    chunkIndex.clear();
    return {};
  }

  Status writeChunkIndex() {
    for (auto& [conn, points] : chunkIndex) {
      std::stable_sort(points.begin(), points.end(), [](const IndexPoint& a, const IndexPoint& b) {
        return a.time < b.time;
      });
      std::vector<std::uint8_t> rec;
      appendHeader(rec, {{"op", op(bag::kOpIndexData)}, {"ver", u32Field(1)}, {"conn", u32Field(conn)},
                         {"count", u32Field(static_cast<std::uint32_t>(points.size()))}});
      appendU32(rec, static_cast<std::uint32_t>(points.size() * 12));
      for (const auto& p : points) {
        appendU32(rec, p.time.sec);
        appendU32(rec, p.time.nsec);
        appendU32(rec, p.offset);
      }
      TRAVERSE_TRY(put(rec));
    }
    return {};
  }

  Status writeIndexSection() {
    const std::uint64_t indexPos = tell();
    for (std::uint32_t id = 0; id < connections.size(); ++id) {
      TRAVERSE_TRY(put(connectionRecord(id, connections[id])));
    }
    for (const auto& c : chunks) {
      std::vector<std::uint8_t> rec;
      appendHeader(rec, {{"op", op(bag::kOpChunkInfo)}, {"ver", u32Field(1)},
                         {"chunk_pos", u64Field(c.pos)}, {"start_time", timeField(c.start)},
                         {"end_time", timeField(c.end)},
                         {"count", u32Field(static_cast<std::uint32_t>(c.counts.size()))}});
      appendU32(rec, static_cast<std::uint32_t>(c.counts.size() * 8));
      for (const auto& [conn, n] : c.counts) {
        appendU32(rec, conn);
        appendU32(rec, n);
      }
      TRAVERSE_TRY(put(rec));
    }
    if (fseeko(file, static_cast<off_t>(bag::kMagicSize), SEEK_SET) != 0) return fail("seek failed");
    TRAVERSE_TRY(writeBagHeader(indexPos));
    return {};
  }
};

BagWriter::BagWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BagWriter::BagWriter(BagWriter&&) noexcept = default;
BagWriter& BagWriter::operator=(BagWriter&&) noexcept = default;
BagWriter::~BagWriter() {
  if (impl_ && impl_->file != nullptr) (void)close();
}

Result<BagWriter> BagWriter::open(const std::string& path, const BagWriterOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->options = options;
  impl->file = std::fopen(path.c_str(), "wb");
  if (impl->file == nullptr) return impl->fail("cannot create the bag").error();
  Status s = impl->put(bag::kMagic, bag::kMagicSize);
  if (s.ok()) s = impl->writeBagHeader(0);
  if (s.ok() && std::fflush(impl->file) != 0) s = impl->fail("flush failed");
  if (!s.ok()) {
    std::fclose(impl->file);
    impl->file = nullptr;
    return s.error();
  }
  return BagWriter(std::move(impl));
}

std::uint32_t BagWriter::addConnection(const std::string& topic, const std::string& type,
                                       const std::string& md5sum, const std::string& definition,
                                       const std::string& callerid, bool latching) {
  ConnectionEntry c;
  c.topic = topic;
  c.header = {{"topic", topic}, {"type", type}, {"md5sum", md5sum},
              {"message_definition", definition}};
  if (!callerid.empty()) c.header.emplace_back("callerid", callerid);
  if (latching) c.header.emplace_back("latching", "1");
  impl_->connections.push_back(std::move(c));
  return static_cast<std::uint32_t>(impl_->connections.size() - 1);
}

Status BagWriter::write(std::uint32_t connection, msg::Time time, const std::uint8_t* data,
                        std::size_t size) {
  Impl& w = *impl_;
  if (w.file == nullptr) throw PreconditionError("BagWriter::write after close()");
  if (connection >= w.connections.size()) throw PreconditionError("unknown bag connection id");
  if (size > 0xFFFFFFF0u) return Error::invalid(w.path + ": message larger than 4 GiB");
  if (w.connectionsWritten.insert(connection).second) {
    const auto rec = connectionRecord(connection, w.connections[connection]);
    w.chunk.insert(w.chunk.end(), rec.begin(), rec.end());
  }
  if (w.open.counts.empty()) {
    w.open.start = w.open.end = time;
  } else {
    if (time < w.open.start) w.open.start = time;
    if (w.open.end < time) w.open.end = time;
  }
  w.chunkIndex[connection].push_back({time, static_cast<std::uint32_t>(w.chunk.size())});
  ++w.open.counts[connection];
  appendHeader(w.chunk, {{"op", op(bag::kOpMessageData)}, {"conn", u32Field(connection)},
                         {"time", timeField(time)}});
  appendU32(w.chunk, static_cast<std::uint32_t>(size));
  w.chunk.insert(w.chunk.end(), data, data + size);
  ++w.messages;
  const double span = w.open.end.toSec() - w.open.start.toSec();
  if (w.chunk.size() >= w.options.chunkThreshold || span >= w.options.chunkMaxSpan) {
    return w.flushChunk();
  }
  return {};
}

Status BagWriter::flush() {
  if (impl_->file == nullptr) throw PreconditionError("BagWriter::flush after close()");
  return impl_->flushChunk();
}

Status BagWriter::close() {
  Impl& w = *impl_;
  if (w.file == nullptr) return {};
  Status s = w.flushChunk();
  if (s.ok()) s = w.writeIndexSection();
  if (std::fclose(w.file) != 0 && s.ok()) s = w.fail("close failed");
  w.file = nullptr;
  return s;
}

std::uint64_t BagWriter::messagesWritten() const { return impl_->messages; }

}  // namespace traverse
