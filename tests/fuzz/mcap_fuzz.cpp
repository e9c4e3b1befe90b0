// Fuzz target: the bytes are one MCAP file. It is opened (summary or scan), every message is
// read (chunks decompressed, CRCs and message indexes checked) and decoded as the CDR message
// types the SLAM reads, so damaged records, chunks, indexes and payloads all get exercised.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/mcap/McapReader.hpp"
#include "io/rosbag2/CdrMessages.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace traverse;
  std::vector<std::uint8_t> bytes(data, data + size);
  auto reader = mcap::McapReader::openMemory(std::move(bytes), "fuzz.mcap");
  if (!reader.ok()) return 0;
  for (const auto& c : reader->summary().channels) (void)reader->summary().schema(c.schemaId);
  (void)reader->forEachMessage({}, [](const mcap::McapMessageView& m) {
    (void)rosbag2::decodeVelodyneScan(m.data, m.size);
    (void)rosbag2::decodeImu(m.data, m.size);
    (void)rosbag2::decodePointCloud2(m.data, m.size);
    return Status();
  });
  // One topic only: the path through the message indexes.
  if (!reader->summary().channels.empty()) {
    (void)reader->forEachMessage({reader->summary().channels.front().topic},
                                 [](const mcap::McapMessageView&) { return Status(); });
  }
  return 0;
}
