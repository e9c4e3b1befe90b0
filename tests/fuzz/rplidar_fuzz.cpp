// Fuzz target: the bytes are an RPLidar device-to-host stream (descriptors, single
// responses, scan nodes), fed in two cuts; every response goes through its decoder. The
// same bytes go to a second parser after an EXPRESS_SCAN descriptor (84-byte capsules), and
// the first 84 straight to the capsule decoder.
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
  RplidarParser express;
  const auto descriptor = rplidarDescriptor(kRplidarCapsuleSize, true, RplidarType::ExpressCapsule);
  (void)express.feed(descriptor.data(), descriptor.size());
  bool outside = false;
  auto c = express.feed(data, cut);
  auto d = express.feed(data + cut, size - cut);
  for (const auto* o : {&c, &d}) {
    for (const auto& scan : o->scans) {
      for (const auto& node : scan) outside = outside || !(node.angleDeg >= 0.0 && node.angleDeg < 360.0);
    }
  }
  if (size >= kRplidarCapsuleSize) {
    if (auto capsule = decodeRplidarCapsule(data)) {
      n += rplidarCapsuleSamples(*capsule, static_cast<std::uint16_t>(size % 23040)).size();
    }
  }
  if (outside) __builtin_trap();  // an express angle outside [0, 360)
  (void)n;
  return 0;
}
