// Fuzz target: the bytes are a SCIP 2.0 sensor-to-host stream. It is fed in two cuts (so a
// reply split across reads is exercised) and every reply goes through the scan, time and
// KEY:value decoders.
#include <cstddef>
#include <cstdint>

#include "sensors/Scip2.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace traverse::sensors;
  ScipParser parser(4096);
  const std::size_t cut = size > 0 ? data[0] % (size + 1) : 0;
  auto replies = parser.feed(data, cut);
  auto rest = parser.feed(data + cut, size - cut);
  replies.insert(replies.end(), rest.begin(), rest.end());
  std::size_t n = 0;
  for (const auto& r : replies) {
    if (auto s = decodeScan(r); s.ok()) n += s->ranges.size() + s->intensities.size();
    if (auto t = decodeTime(r); t.ok()) n += *t;
    if (auto kv = scipKeyValues(r); kv.ok()) n += kv->size();
  }
  (void)n;
  return 0;
}
