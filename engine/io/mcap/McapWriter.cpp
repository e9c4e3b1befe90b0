#include "io/mcap/McapWriter.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "io/mcap/McapCodec.hpp"
#include "io/mcap/McapFormat.hpp"

namespace traverse::mcap {

using namespace format;

namespace {

struct ChunkIndexEntry {
  std::uint64_t start = 0, end = 0, offset = 0, length = 0;
  std::map<std::uint16_t, std::uint64_t> messageIndexes;
  std::uint64_t messageIndexLength = 0;
  std::uint64_t compressedSize = 0, uncompressedSize = 0;
};

void record(Sink& out, std::uint8_t op, const Sink& body) {
  out.u8(op);
  out.u64(body.bytes.size());
  out.raw(body.bytes.data(), body.bytes.size());
}

}  // namespace

struct McapWriter::Impl {
  std::string path, tmp;
  McapWriterSettings settings;
  std::ofstream file;
  std::uint64_t written = 0;
  std::uint32_t dataCrc = 0;
  bool closed = false;

  struct SchemaRec {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct ChannelRec {
    std::uint16_t id, schema;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
  };
  std::vector<SchemaRec> schemas;
  std::vector<ChannelRec> channels;
  std::map<std::uint16_t, std::uint64_t> counts;
  std::uint64_t messages = 0, firstNs = 0, lastNs = 0;

  // The open chunk.
  Sink chunk;
  std::uint64_t chunkStart = 0, chunkEnd = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunkIndex;
  std::vector<ChunkIndexEntry> chunks;

  Status put(const Sink& s) {
    file.write(reinterpret_cast<const char*>(s.bytes.data()),
               static_cast<std::streamsize>(s.bytes.size()));
    if (!file) return Error::io(tmp + ": write failed (disk full?)");
    dataCrc = crc32(s.bytes.data(), s.bytes.size(), dataCrc);
    written += s.bytes.size();
    return {};
  }

  static Sink schemaBody(const SchemaRec& s) {
    Sink b;
    b.u16(s.id);
    b.string(s.name);
    b.string(s.encoding);
    b.string(s.data);  // u32 length + bytes, like a string
    return b;
  }
  static Sink channelBody(const ChannelRec& c) {
    Sink b, meta;
    b.u16(c.id);
    b.u16(c.schema);
    b.string(c.topic);
    b.string(c.encoding);
    for (const auto& [k, v] : c.metadata) {
      meta.string(k);
      meta.string(v);
    }
    b.u32(static_cast<std::uint32_t>(meta.bytes.size()));
    b.raw(meta.bytes.data(), meta.bytes.size());
    return b;
  }

  Status flushChunk() {
    if (chunkIndex.empty()) return {};
    auto packed = codec::compress(settings.compression, chunk.bytes.data(), chunk.bytes.size());
    if (!packed) return packed.error();
    ChunkIndexEntry e;
    e.start = chunkStart;
    e.end = chunkEnd;
    e.offset = written;
    e.uncompressedSize = chunk.bytes.size();
    e.compressedSize = packed->size();
    Sink body;
    body.u64(chunkStart);
    body.u64(chunkEnd);
    body.u64(chunk.bytes.size());
    body.u32(crc32(chunk.bytes.data(), chunk.bytes.size()));
    body.string(settings.compression == "none" ? std::string() : settings.compression);
    body.u64(packed->size());
    body.raw(packed->data(), packed->size());
    Sink rec;
    record(rec, kChunk, body);
    e.length = rec.bytes.size();
    TRAVERSE_TRY(put(rec));
    const std::uint64_t indexStart = written;
    Sink idx;
    for (const auto& [ch, entries] : chunkIndex) {
      Sink b;
      b.u16(ch);
      b.u32(static_cast<std::uint32_t>(entries.size() * 16));
      for (const auto& [t, off] : entries) {
        b.u64(t);
        b.u64(off);
      }
      e.messageIndexes[ch] = indexStart + idx.bytes.size();
      record(idx, kMessageIndex, b);
    }
    e.messageIndexLength = idx.bytes.size();
    TRAVERSE_TRY(put(idx));
    chunks.push_back(std::move(e));
    chunk.bytes.clear();
    chunkIndex.clear();
    return {};
  }

  Status writeSummary() {
    Sink end;
    Sink de;
    de.u32(dataCrc);
    record(end, kDataEnd, de);
    TRAVERSE_TRY(put(end));
    const std::uint64_t summaryStart = written;
    Sink s;
    struct Group {
      std::uint8_t op;
      std::uint64_t start, length;
    };
    std::vector<Group> groups;
    auto group = [&](std::uint8_t op, auto&& fill) {
      const std::uint64_t at = s.bytes.size();
      fill();
      if (s.bytes.size() > at) groups.push_back({op, summaryStart + at, s.bytes.size() - at});
    };
    group(kSchema, [&] {
      for (const auto& sc : schemas) record(s, kSchema, schemaBody(sc));
    });
    group(kChannel, [&] {
      for (const auto& c : channels) record(s, kChannel, channelBody(c));
    });
    group(kStatistics, [&] {
      Sink b, counts2;
      b.u64(messages);
      b.u16(static_cast<std::uint16_t>(schemas.size()));
      b.u32(static_cast<std::uint32_t>(channels.size()));
      b.u32(0);
      b.u32(0);
      b.u32(static_cast<std::uint32_t>(chunks.size()));
      b.u64(firstNs);
      b.u64(lastNs);
      for (const auto& [ch, n] : counts) {
        counts2.u16(ch);
        counts2.u64(n);
      }
      b.u32(static_cast<std::uint32_t>(counts2.bytes.size()));
      b.raw(counts2.bytes.data(), counts2.bytes.size());
      record(s, kStatistics, b);
    });
    group(kChunkIndex, [&] {
      for (const auto& c : chunks) {
        Sink b, offs;
        b.u64(c.start);
        b.u64(c.end);
        b.u64(c.offset);
        b.u64(c.length);
        for (const auto& [ch, off] : c.messageIndexes) {
          offs.u16(ch);
          offs.u64(off);
        }
        b.u32(static_cast<std::uint32_t>(offs.bytes.size()));
        b.raw(offs.bytes.data(), offs.bytes.size());
        b.u64(c.messageIndexLength);
        b.string(settings.compression == "none" ? std::string() : settings.compression);
        b.u64(c.compressedSize);
        b.u64(c.uncompressedSize);
        record(s, kChunkIndex, b);
      }
    });
    const std::uint64_t offsetsStart = summaryStart + s.bytes.size();
    for (const auto& g : groups) {
      Sink b;
      b.u8(g.op);
      b.u64(g.start);
      b.u64(g.length);
      record(s, kSummaryOffset, b);
    }
    // Footer: the CRC covers the summary through the footer's summary_offset_start.
    s.u8(kFooter);
    s.u64(20);
    s.u64(summaryStart);
    s.u64(offsetsStart);
    s.u32(crc32(s.bytes.data(), s.bytes.size()));
    s.raw(kMagic, 8);
    return put(s);
  }
};

McapWriter::McapWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
McapWriter::McapWriter(McapWriter&&) noexcept = default;
McapWriter& McapWriter::operator=(McapWriter&&) noexcept = default;
McapWriter::~McapWriter() = default;

Result<McapWriter> McapWriter::open(const std::string& path, const McapWriterSettings& settings) {
  if (settings.compression != "zstd" && settings.compression != "lz4" &&
      settings.compression != "none") {
    return Error::invalid("unknown MCAP chunk compression '" + settings.compression +
                          "' (zstd, lz4 or none)");
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->tmp = path + ".tmp";
  impl->settings = settings;
  impl->file.open(impl->tmp, std::ios::binary | std::ios::trunc);
  if (!impl->file) return Error::io(path + ": cannot be created");
  Sink head;
  head.raw(kMagic, 8);
  Sink h;
  h.string(settings.profile);
  h.string(settings.library);
  record(head, kHeader, h);
  TRAVERSE_TRY(impl->put(head));
  return McapWriter(std::move(impl));
}

Result<std::uint16_t> McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                            const std::string& definition) {
  auto& m = *impl_;
  for (const auto& s : m.schemas) {
    if (s.name == name) return s.id;
  }
  if (m.schemas.size() >= 65534) return Error::invalid("an MCAP file holds at most 65534 schemas");
  Impl::SchemaRec s{static_cast<std::uint16_t>(m.schemas.size() + 1), name, encoding, definition};
  Sink rec;
  record(rec, kSchema, Impl::schemaBody(s));
  TRAVERSE_TRY(m.put(rec));
  m.schemas.push_back(std::move(s));
  return m.schemas.back().id;
}

Result<std::uint16_t> McapWriter::addChannel(const std::string& topic, std::uint16_t schemaId,
                                             const std::string& messageEncoding,
                                             const std::map<std::string, std::string>& metadata) {
  auto& m = *impl_;
  if (schemaId > m.schemas.size()) return Error::invalid("MCAP schema " + std::to_string(schemaId) + " was not added");
  if (m.channels.size() >= 65535) return Error::invalid("an MCAP file holds at most 65535 channels");
  Impl::ChannelRec c{static_cast<std::uint16_t>(m.channels.size()), schemaId, topic,
                     messageEncoding, metadata};
  Sink rec;
  record(rec, kChannel, Impl::channelBody(c));
  TRAVERSE_TRY(m.put(rec));
  m.channels.push_back(std::move(c));
  return m.channels.back().id;
}

Status McapWriter::write(std::uint16_t channel, std::uint64_t logTimeNs,
                         std::uint64_t publishTimeNs, const std::uint8_t* data,
                         std::size_t size) {
  auto& m = *impl_;
  if (m.closed) throw PreconditionError("McapWriter::write after close");
  if (channel >= m.channels.size()) {
    return Error::invalid("MCAP channel " + std::to_string(channel) + " was not added");
  }
  const std::uint64_t seq = m.counts[channel]++;
  if (m.chunkIndex.empty()) m.chunkStart = m.chunkEnd = logTimeNs;
  m.chunkStart = std::min(m.chunkStart, logTimeNs);
  m.chunkEnd = std::max(m.chunkEnd, logTimeNs);
  m.chunkIndex[channel].push_back({logTimeNs, m.chunk.bytes.size()});
  m.chunk.u8(kMessage);
  m.chunk.u64(2 + 4 + 8 + 8 + size);
  m.chunk.u16(channel);
  m.chunk.u32(static_cast<std::uint32_t>(seq));
  m.chunk.u64(logTimeNs);
  m.chunk.u64(publishTimeNs);
  m.chunk.raw(data, size);
  m.firstNs = m.messages == 0 ? logTimeNs : std::min(m.firstNs, logTimeNs);
  m.lastNs = m.messages == 0 ? logTimeNs : std::max(m.lastNs, logTimeNs);
  ++m.messages;
  if (m.chunk.bytes.size() >= m.settings.chunkBytes) return m.flushChunk();
  return {};
}

Status McapWriter::close() {
  auto& m = *impl_;
  if (m.closed) return {};
  TRAVERSE_TRY(m.flushChunk());
  TRAVERSE_TRY(m.writeSummary());
  m.file.close();
  if (!m.file) return Error::io(m.tmp + ": write failed (disk full?)");
  std::error_code ec;
  std::filesystem::rename(m.tmp, m.path, ec);
  if (ec) return Error::io(m.path + ": cannot be written (" + ec.message() + ")");
  m.closed = true;
  return {};
}

}  // namespace traverse::mcap
