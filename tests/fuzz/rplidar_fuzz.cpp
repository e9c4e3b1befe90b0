// Fuzz target: the bytes are an RPLidar device-to-host stream (descriptors, single
// responses, scan nodes), fed in two cuts; every response goes through its decoder.
#include <cstddef>
#include <cstdint>

#include "sensors/Rplidar.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace traverse::sensors;
  RplidarParser parser;
  const std::size_t cut = size > 0 ? data[0] % (size + 1) : 0;
  auto a = parser.feed(data, cut);
  auto b = parser.feed(data + cut, size - cut);
  std::size_t n = a.scans.size() + b.scans.size();
  for (const auto* o : {&a, &b}) {
    for (const auto& r : o->responses) {
      if (auto i = decodeRplidarInfo(r); i.ok()) n += i->model;
      if (auto h = decodeRplidarHealth(r); h.ok()) n += h->status;
      if (auto s = decodeRplidarSampleRate(r); s.ok()) n += s->standardUs;
    }
  }
  (void)n;
  return 0;
}
