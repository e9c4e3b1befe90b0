// Fuzz target for the EPT reader's parsers: one input holds an ept.json, a hierarchy file and
// a binary tile, separated by the line "\n--\n" (seeds/ept/README). They go through the same
// parsers as an EPT folder (parseEptJson, parseHierarchyJson, decodeBinaryTile) via
// readEptBuffers. Any outcome is fine except a crash, a hang, an empty error message or a
// cloud that fails its own consistency check.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "octree/EptReader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  const std::string sep = "\n--\n";
  const std::size_t a = all.find(sep);
  const std::size_t b = a == std::string::npos ? a : all.find(sep, a + sep.size());
  const std::string json = all.substr(0, a);
  const std::string hierarchy = a == std::string::npos ? std::string() : all.substr(a + sep.size(), b - a - sep.size());
  const std::size_t tileStart = b == std::string::npos ? size : b + sep.size();
  auto r = traverse::octree::readEptBuffers(json, hierarchy, data + tileStart, size - tileStart);
  if (r.ok() && !r->validate().ok()) std::abort();
  if (!r.ok() && r.error().message.empty()) std::abort();
  return 0;
}
