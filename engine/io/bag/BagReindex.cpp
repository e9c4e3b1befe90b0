// reindexBag: read everything the reader can recover and write it out as a fresh bag.
// Rewriting (rather than appending an index in place like `rosbag reindex`) also drops the
// damaged bytes, so the output is valid for every reader, not only for tolerant ones.
#include <cstdio>
#include <map>

#include "io/bag/BagInfoFormat.hpp"
#include "io/bag/BagWriter.hpp"

namespace traverse {
namespace {

BagCompression dominantCompression(const BagInfo& info) {
  const BagCompressionStats* best = nullptr;
  for (const auto& s : info.compression) {
    if (best == nullptr || s.chunks > best->chunks) best = &s;
  }
  if (best == nullptr) return BagCompression::None;
  if (best->compression == "bz2") return BagCompression::Bz2;
  if (best->compression == "lz4") return BagCompression::Lz4;
  return BagCompression::None;
}

}  // namespace

Status reindexBag(const std::string& in, const std::string& out, const Progress& progress) {
  auto reader = BagReader::open(in, progress.child(0.0, 0.1));
  if (!reader.ok()) return reader.error();
  const std::string part = out + ".part";
  BagWriterOptions options;
  options.compression = dominantCompression(reader->info());
  auto writer = BagWriter::open(part, options);
  if (!writer.ok()) return writer.error();
  std::map<std::uint32_t, std::uint32_t> ids;
  for (const auto& c : reader->connections()) {
    ids[c.id] = writer->addConnection(c.topic, c.type, c.md5sum, c.messageDefinition, c.callerid,
                                      c.latching);
  }
  Status s = reader->read({}, [&](const BagMessageView& m) {
    return writer->write(ids.at(m.connection->id), m.time, m.data, m.size);
  }, progress.child(0.1, 0.95));
  if (s.ok()) s = writer->close();
  if (!s.ok()) {
    std::remove(part.c_str());
    return s;
  }
  if (std::rename(part.c_str(), out.c_str()) != 0) {
    std::remove(part.c_str());
    return Error::io(out + ": cannot replace the bag with its reindexed copy");
  }
  progress.report(1.0, "bag reindexed");
  return {};
}

}  // namespace traverse
