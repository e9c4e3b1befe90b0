// Fuzz target for the point-cloud readers: the bytes go through the same format sniffing and
// parsers as a file (PLY, PCD incl. LZF, LAS, XYZ) via readCloudBuffer. Any outcome is fine
// except a crash, a hang or a cloud that fails its own consistency check.
#include <cstdint>
#include <cstdlib>

#include "io/cloud/CloudFile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto r = traverse::readCloudBuffer(data, size, "fuzz-input");
  if (r.ok() && !r->validate().ok()) std::abort();
  if (!r.ok() && r.error().message.empty()) std::abort();
  return 0;
}
