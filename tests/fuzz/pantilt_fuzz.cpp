// Fuzz target: the bytes are a pan-tilt scanner's line stream (sensors/PanTilt.hpp), fed
// in two cuts; every decoded message is re-encoded and must decode to itself, and no more
// good lines can come out than there are line ends.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sensors/PanTilt.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace traverse::sensors;
  PanTiltParser parser;
  const std::size_t cut = size > 0 ? data[0] % (size + 1) : 0;
  auto a = parser.feed(data, cut);
  auto b = parser.feed(data + cut, size - cut);
  std::size_t ends = 0;
  for (std::size_t i = 0; i < size; ++i) ends += data[i] == '\n';
  bool wrong = a.size() + b.size() > ends;
  for (const auto* out : {&a, &b}) {
    for (const auto& m : *out) {
      if (m.kind == PanTiltKind::Point) {
        const auto line = encodePanTilt(m.point);
        PanTiltParser again;
        const auto r = again.feed(reinterpret_cast<const std::uint8_t*>(line.data()), line.size());
        wrong = wrong || r.size() != 1 || r[0].point.rangeCm != m.point.rangeCm ||
                r[0].point.panCdeg != m.point.panCdeg || r[0].point.tiltCdeg != m.point.tiltCdeg;
      } else if (m.kind == PanTiltKind::Odometry) {
        const auto text = m.odometry.text();
        const auto r = decodePanTiltBody(text);
        wrong = wrong || !r || r->odometry.distanceDcm != m.odometry.distanceDcm ||
                r->odometry.angleDdeg != m.odometry.angleDdeg;
      }
    }
  }
  if (wrong) __builtin_trap();
  return 0;
}
