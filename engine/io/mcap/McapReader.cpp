#include "io/mcap/McapReader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "io/mcap/McapCodec.hpp"
#include "io/mcap/McapFormat.hpp"

namespace traverse::mcap {

using namespace format;

namespace {

// A top-level record of the data section that holds messages.
struct Item {
  bool chunk = false;
  std::uint64_t offset = 0;  // of the record's opcode
  std::uint64_t length = 0;  // record content length
  // From the chunk index (indexed files): channel -> offset of its MessageIndex record.
  std::map<std::uint16_t, std::uint64_t> messageIndexes;
  bool indexKnown = false;
};

struct ChunkHead {
  std::uint64_t start = 0, end = 0, uncompressedSize = 0;
  std::uint32_t crc = 0;
  std::string compression;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

bool parseChunkHead(const std::uint8_t* p, std::size_t n, ChunkHead& h) {
  Cursor c(p, n);
  h.start = c.u64();
  h.end = c.u64();
  h.uncompressedSize = c.u64();
  h.crc = c.u32();
  h.compression = c.string();
  std::tie(h.data, h.size) = c.bytes64();
  return c.ok();
}

struct MessageRef {
  std::uint64_t logTime = 0;
  std::size_t offset = 0;  // of the record inside the chunk's records
};

}  // namespace

const McapChannel* McapSummary::channel(std::uint16_t id) const {
  for (const auto& c : channels) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

const McapSchema* McapSummary::schema(std::uint16_t id) const {
  for (const auto& s : schemas) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

bool isMcapMagic(const std::uint8_t* data, std::size_t size) {
  return size >= 8 && std::equal(kMagic, kMagic + 8, data);
}

// The file's bytes: mapped read-only (a recording may be far larger than memory; only the
// chunks read are paged in) or owned (openMemory).
class FileBytes {
 public:
  FileBytes() = default;
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  ~FileBytes() {
    if (map_ != nullptr) ::munmap(map_, size_);
  }
  void own(std::vector<std::uint8_t> bytes) {
    owned_ = std::move(bytes);
    data_ = owned_.data();
    size_ = owned_.size();
  }
  void map(void* at, std::size_t size) {
    map_ = at;
    data_ = static_cast<const std::uint8_t*>(at);
    size_ = size;
  }
  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }
  const std::uint8_t* end() const { return data_ + size_; }

 private:
  std::vector<std::uint8_t> owned_;
  void* map_ = nullptr;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

struct McapReader::Impl {
  FileBytes bytes;
  std::string name;
  McapSummary summary;
  std::vector<Item> items;
  std::map<std::uint16_t, std::size_t> channelSlot;  // id -> index in summary.channels

  void warn(const std::string& w, const Progress& progress) {
    summary.warnings.push_back(w);
    progress.warn(w);
  }

  std::string at(std::uint64_t offset) const {
    return name + ": the record at byte " + std::to_string(offset);
  }

  void addSchema(Cursor& c) {
    McapSchema s;
    s.id = c.u16();
    s.name = c.string();
    s.encoding = c.string();
    auto [p, n] = c.bytes32();
    if (!c.ok() || s.id == 0) return;
    s.data.assign(reinterpret_cast<const char*>(p), n);
    for (const auto& e : summary.schemas) {
      if (e.id == s.id) return;
    }
    summary.schemas.push_back(std::move(s));
  }

  void addChannel(Cursor& c) {
    McapChannel ch;
    ch.id = c.u16();
    ch.schemaId = c.u16();
    ch.topic = c.string();
    ch.messageEncoding = c.string();
    auto [p, n] = c.bytes32();
    if (!c.ok()) return;
    Cursor m(p, n);
    while (m.ok() && m.remaining() > 0) {
      std::string k = m.string();
      std::string v = m.string();
      if (m.ok()) ch.metadata[k] = v;
    }
    if (channelSlot.count(ch.id)) return;
    channelSlot[ch.id] = summary.channels.size();
    summary.channels.push_back(std::move(ch));
  }

  // Records of a chunk (or of the data section): schemas and channels registered, messages
  // counted (counting = true) and their refs returned.
  void innerRecords(const std::uint8_t* p, std::size_t n, bool counting,
                    std::vector<std::pair<std::uint16_t, MessageRef>>* refs) {
    Cursor c(p, n);
    while (c.remaining() >= kRecordHead) {
      const std::size_t start = c.position();
      const std::uint8_t op = c.u8();
      const std::uint64_t len = c.u64();
      auto [body, size] = c.take(len);
      if (!c.ok()) break;
      Cursor r(body, size);
      if (op == kSchema) addSchema(r);
      if (op == kChannel) addChannel(r);
      if (op == kMessage) {
        const std::uint16_t ch = r.u16();
        r.u32();
        const std::uint64_t t = r.u64();
        if (!r.ok()) continue;
        if (counting) countMessage(ch, t);
        if (refs) refs->push_back({ch, {t, start}});
      }
    }
  }

  void countMessage(std::uint16_t channel, std::uint64_t t) {
    auto it = channelSlot.find(channel);
    if (it != channelSlot.end()) ++summary.channels[it->second].messageCount;
    summary.startNs = summary.messageCount == 0 ? t : std::min(summary.startNs, t);
    summary.endNs = summary.messageCount == 0 ? t : std::max(summary.endNs, t);
    ++summary.messageCount;
  }

  Result<std::vector<std::uint8_t>> chunkRecords(const Item& item, ChunkHead& head) const {
    if (!parseChunkHead(bytes.data() + item.offset + kRecordHead,
                        static_cast<std::size_t>(item.length), head)) {
      return Error::format(at(item.offset) + " is not a valid chunk");
    }
    auto out = codec::decompress(head.compression, head.data, head.size, head.uncompressedSize);
    if (!out) return Error::format(at(item.offset) + ": " + out.error().message);
    if (head.crc != 0 && crc32(out->data(), out->size()) != head.crc) {
      return Error::format(at(item.offset) + ": the chunk fails its CRC");
    }
    return out;
  }

  // The data section, record by record from the magic: items, header, schemas and channels
  // (also inside chunks when `deep`), counts when `deep`. Stops at DataEnd, at the summary,
  // or at the first record that does not fit (a cut file: warned).
  void scanData(std::uint64_t limit, bool deep, const Progress& progress) {
    std::uint64_t pos = 8;
    while (pos < limit) {
      if (progress.cancelled()) return;
      if (limit - pos < kRecordHead) {
        truncatedAt(pos, progress);
        return;
      }
      Cursor h(bytes.data() + pos, kRecordHead);
      const std::uint8_t op = h.u8();
      const std::uint64_t len = h.u64();
      if (len > limit - pos - kRecordHead) {
        truncatedAt(pos, progress);
        return;
      }
      const std::uint8_t* body = bytes.data() + pos + kRecordHead;
      Cursor r(body, static_cast<std::size_t>(len));
      if (op == kHeader) {
        summary.profile = r.string();
        summary.library = r.string();
      } else if (op == kSchema) {
        addSchema(r);
      } else if (op == kChannel) {
        addChannel(r);
      } else if (op == kMessage) {
        items.push_back({false, pos, len, {}, false});
        if (deep) {
          const std::uint16_t ch = r.u16();
          r.u32();
          const std::uint64_t t = r.u64();
          if (r.ok()) countMessage(ch, t);
        }
      } else if (op == kChunk) {
        items.push_back({true, pos, len, {}, false});
        if (deep) deepChunk(items.back(), progress);
      } else if (op == kDataEnd || op == kFooter) {
        return;
      }
      pos += kRecordHead + len;
      progress.report(static_cast<double>(pos) / static_cast<double>(bytes.size()),
                      "reading the MCAP file");
    }
  }

  void deepChunk(const Item& item, const Progress& progress) {
    ChunkHead head;
    auto records = chunkRecords(item, head);
    if (!records) {
      warn(records.error().message + "; its messages are skipped", progress);
      return;
    }
    ++summary.chunkCount;
    summary.compressions.insert(head.compression);
    innerRecords(records->data(), records->size(), true, nullptr);
  }

  void truncatedAt(std::uint64_t pos, const Progress& progress) {
    summary.truncated = true;
    warn(name + " is cut off at byte " + std::to_string(pos) + " of " +
             std::to_string(bytes.size()) + " (no summary): read " +
             std::to_string(summary.messageCount) +
             " message(s) up to the cut; the record there is incomplete and was dropped",
         progress);
  }

  // The summary section through the footer; false when there is none or it is unusable.
  bool readSummary(std::uint64_t& dataLimit, const Progress& progress) {
    const std::size_t n = bytes.size();
    constexpr std::size_t kFooterRecord = kRecordHead + 20;
    if (n < 8 + 8 + kFooterRecord || !std::equal(kMagic, kMagic + 8, bytes.end() - 8)) return false;
    const std::size_t footerAt = n - 8 - kFooterRecord;
    Cursor f(bytes.data() + footerAt, kFooterRecord);
    if (f.u8() != kFooter || f.u64() != 20) return false;
    const std::uint64_t summaryStart = f.u64();
    f.u64();  // summary offset section start
    const std::uint32_t summaryCrc = f.u32();
    if (summaryStart == 0) {
      dataLimit = footerAt;
      return false;  // a valid footer without a summary: scan
    }
    if (summaryStart < 8 || summaryStart > footerAt) {
      warn(name + ": the footer points outside the file; the file was scanned", progress);
      return false;
    }
    if (summaryCrc != 0 &&
        crc32(bytes.data() + summaryStart, footerAt + kRecordHead + 16 - summaryStart) !=
            summaryCrc) {
      warn(name + ": the summary fails its CRC; the file was scanned", progress);
      return false;
    }
    dataLimit = summaryStart;
    bool haveStats = false;
    std::vector<Item> indexed;
    Cursor c(bytes.data() + summaryStart, footerAt - summaryStart);
    while (c.remaining() >= kRecordHead) {
      const std::uint8_t op = c.u8();
      auto [body, size] = c.bytes64();
      if (!c.ok()) break;
      Cursor r(body, size);
      if (op == kSchema) addSchema(r);
      if (op == kChannel) addChannel(r);
      if (op == kStatistics) haveStats = readStatistics(r);
      if (op == kChunkIndex) {
        Item item;
        item.chunk = true;
        r.u64();
        r.u64();
        item.offset = r.u64();
        item.length = r.u64();
        auto [mp, mn] = r.bytes32();
        Cursor m(mp, mn);
        while (m.ok() && m.remaining() > 0) {
          const std::uint16_t ch = m.u16();
          const std::uint64_t off = m.u64();
          if (m.ok()) item.messageIndexes[ch] = off;
        }
        r.u64();
        const std::string compression = r.string();
        if (!r.ok() || item.offset < 8 || item.offset >= summaryStart ||
            item.length > summaryStart - item.offset) {
          warn(name + ": a chunk index is damaged; the file was scanned", progress);
          return false;
        }
        item.length -= kRecordHead;  // chunk_length counts the whole record
        item.indexKnown = true;
        summary.compressions.insert(compression);
        indexed.push_back(std::move(item));
      }
    }
    // Top-level records (chunks and loose messages) in file order; the indexed chunks keep
    // their message index offsets. Without statistics, chunks are opened to count.
    scanData(summaryStart, !haveStats, progress);
    std::map<std::uint64_t, const Item*> byOffset;
    for (const auto& i : indexed) byOffset[i.offset] = &i;
    for (auto& item : items) {
      auto it = byOffset.find(item.offset);
      if (it == byOffset.end()) continue;
      item.messageIndexes = it->second->messageIndexes;
      item.indexKnown = true;
    }
    if (haveStats) summary.chunkCount = indexed.size();
    return true;
  }

  bool readStatistics(Cursor& r) {
    const std::uint64_t messages = r.u64();
    r.u16();
    r.u32();
    r.u32();
    r.u32();
    r.u32();
    const std::uint64_t start = r.u64(), end = r.u64();
    auto [p, n] = r.bytes32();
    if (!r.ok()) return false;
    summary.messageCount = messages;
    summary.startNs = start;
    summary.endNs = end;
    Cursor m(p, n);
    while (m.ok() && m.remaining() > 0) {
      const std::uint16_t ch = m.u16();
      const std::uint64_t count = m.u64();
      if (!m.ok()) break;
      auto it = channelSlot.find(ch);
      if (it != channelSlot.end()) summary.channels[it->second].messageCount = count;
    }
    return true;
  }

  // Messages of one chunk for the wanted channels, by log time, through the chunk's message
  // indexes when they are readable, else by parsing the records.
  std::vector<MessageRef> chunkMessages(const Item& item, const std::vector<std::uint8_t>& recs,
                                        const std::set<std::uint16_t>& wanted, bool all) const {
    std::vector<std::pair<std::uint16_t, MessageRef>> found;
    bool fromIndex = item.indexKnown;
    if (fromIndex) {
      for (const auto& [ch, off] : item.messageIndexes) {
        if (!all && !wanted.count(ch)) continue;
        if (off + kRecordHead > bytes.size()) {
          fromIndex = false;
          break;
        }
        Cursor h(bytes.data() + off, bytes.size() - off);
        if (h.u8() != kMessageIndex) {
          fromIndex = false;
          break;
        }
        auto [body, size] = h.bytes64();
        Cursor r(body, size);
        r.u16();
        auto [ep, en] = r.bytes32();
        if (!h.ok() || !r.ok() || en % 16 != 0) {
          fromIndex = false;
          break;
        }
        Cursor e(ep, en);
        while (e.remaining() >= 16) {
          MessageRef m;
          m.logTime = e.u64();
          const std::uint64_t at = e.u64();
          if (at >= recs.size()) {
            fromIndex = false;
            break;
          }
          m.offset = static_cast<std::size_t>(at);
          found.push_back({ch, m});
        }
        if (!fromIndex) break;
      }
    }
    if (!fromIndex) {
      found.clear();
      const_cast<Impl*>(this)->parseRefs(recs, found);
      found.erase(std::remove_if(found.begin(), found.end(),
                                 [&](const auto& f) { return !all && !wanted.count(f.first); }),
                  found.end());
    }
    std::vector<MessageRef> out;
    out.reserve(found.size());
    for (const auto& f : found) out.push_back(f.second);
    std::stable_sort(out.begin(), out.end(), [](const MessageRef& a, const MessageRef& b) {
      return a.logTime < b.logTime || (a.logTime == b.logTime && a.offset < b.offset);
    });
    return out;
  }

  void parseRefs(const std::vector<std::uint8_t>& recs,
                 std::vector<std::pair<std::uint16_t, MessageRef>>& refs) const {
    Cursor c(recs.data(), recs.size());
    while (c.remaining() >= kRecordHead) {
      const std::size_t start = c.position();
      const std::uint8_t op = c.u8();
      auto [body, size] = c.bytes64();
      if (!c.ok()) break;
      if (op != kMessage) continue;
      Cursor r(body, size);
      const std::uint16_t ch = r.u16();
      r.u32();
      const std::uint64_t t = r.u64();
      if (r.ok()) refs.push_back({ch, {t, start}});
    }
  }

  // Delivers the message record at `p` (opcode first); false when it is not a valid one.
  Status deliver(const std::uint8_t* p, std::size_t n, const std::set<std::uint16_t>& wanted,
                 bool all, const McapMessageFn& sink) const {
    Cursor c(p, n);
    if (c.u8() != kMessage) return {};
    auto [body, size] = c.bytes64();
    Cursor r(body, size);
    McapMessageView v;
    const std::uint16_t ch = r.u16();
    v.sequence = r.u32();
    v.logTimeNs = r.u64();
    v.publishTimeNs = r.u64();
    if (!c.ok() || !r.ok()) return {};
    if (!all && !wanted.count(ch)) return {};
    v.channel = summary.channel(ch);
    if (!v.channel) return {};  // a message of an undeclared channel
    v.data = r.here();
    v.size = r.remaining();
    return sink(v);
  }
};

McapReader::McapReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
McapReader::McapReader(McapReader&&) noexcept = default;
McapReader& McapReader::operator=(McapReader&&) noexcept = default;
McapReader::~McapReader() = default;

const McapSummary& McapReader::summary() const { return impl_->summary; }

Result<McapReader> McapReader::finishOpen(std::unique_ptr<Impl> impl, const std::string& name,
                                          const Progress& progress) {
  impl->name = name;
  impl->summary.path = name;
  impl->summary.sizeBytes = impl->bytes.size();
  if (!isMcapMagic(impl->bytes.data(), impl->bytes.size())) {
    return Error::format(name + ": is not an MCAP file (no MCAP magic)");
  }
  std::uint64_t limit = impl->bytes.size();
  impl->summary.indexed = impl->readSummary(limit, progress);
  if (!impl->summary.indexed) {
    impl->items.clear();
    impl->summary.messageCount = 0;
    impl->summary.chunkCount = 0;
    impl->summary.compressions.clear();
    for (auto& c : impl->summary.channels) c.messageCount = 0;
    impl->scanData(limit, true, progress);
  }
  if (progress.cancelled()) return Error::cancelled();
  if (impl->summary.profile.empty() && impl->summary.library.empty() &&
      impl->items.empty() && impl->summary.channels.empty()) {
    return Error::format(name + ": holds no MCAP header, channel or message");
  }
  std::sort(impl->summary.channels.begin(), impl->summary.channels.end(),
            [](const McapChannel& a, const McapChannel& b) { return a.id < b.id; });
  impl->channelSlot.clear();
  for (std::size_t i = 0; i < impl->summary.channels.size(); ++i) {
    impl->channelSlot[impl->summary.channels[i].id] = i;
  }
  std::sort(impl->summary.schemas.begin(), impl->summary.schemas.end(),
            [](const McapSchema& a, const McapSchema& b) { return a.id < b.id; });
  return McapReader(std::move(impl));
}

Result<McapReader> McapReader::openMemory(std::vector<std::uint8_t> bytes,
                                          const std::string& name, const Progress& progress) {
  auto impl = std::make_unique<Impl>();
  impl->bytes.own(std::move(bytes));
  return finishOpen(std::move(impl), name, progress);
}

Result<McapReader> McapReader::open(const std::string& path, const Progress& progress) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Error::io(path + ": is not a regular file");
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Error::io(path + ": cannot be opened");
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    return Error::io(path + ": cannot be read");
  }
  auto impl = std::make_unique<Impl>();
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size > 0) {
    void* at = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (at == MAP_FAILED) {
      ::close(fd);
      return Error::io(path + ": cannot be mapped into memory");
    }
    impl->bytes.map(at, size);
  }
  ::close(fd);
  return finishOpen(std::move(impl), path, progress);
}

Status McapReader::forEachMessage(const std::set<std::string>& topics, const McapMessageFn& sink,
                                  const Progress& progress) const {
  const Impl& m = *impl_;
  std::set<std::uint16_t> wanted;
  for (const auto& c : m.summary.channels) {
    if (topics.count(c.topic)) wanted.insert(c.id);
  }
  const bool all = topics.empty();
  if (!all && wanted.empty()) return {};
  for (std::size_t i = 0; i < m.items.size(); ++i) {
    if (progress.cancelled()) return Error::cancelled();
    progress.report(static_cast<double>(i) / static_cast<double>(m.items.size()),
                    "reading messages");
    const Item& item = m.items[i];
    const std::uint8_t* rec = m.bytes.data() + item.offset;
    const std::size_t recSize = static_cast<std::size_t>(kRecordHead + item.length);
    if (!item.chunk) {
      TRAVERSE_TRY(m.deliver(rec, recSize, wanted, all, sink));
      continue;
    }
    if (item.indexKnown && !all) {
      bool holds = false;
      for (const auto& kv : item.messageIndexes) holds = holds || wanted.count(kv.first);
      if (!holds && !item.messageIndexes.empty()) continue;
    }
    ChunkHead head;
    auto recs = m.chunkRecords(item, head);
    if (!recs) {
      progress.warn(recs.error().message + "; its messages are skipped");
      continue;
    }
    for (const auto& ref : m.chunkMessages(item, *recs, wanted, all)) {
      TRAVERSE_TRY(m.deliver(recs->data() + ref.offset, recs->size() - ref.offset, wanted, all,
                             sink));
    }
  }
  progress.report(1.0, "reading messages");
  return {};
}

}  // namespace traverse::mcap
