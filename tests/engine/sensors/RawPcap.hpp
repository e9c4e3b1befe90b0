#pragma once
// Test-only independent access to the UDP payloads of the real pcaps (plain Ethernet +
// IPv4 + UDP with 20-byte IP headers, little-endian µs pcap), so that expected values are
// computed from the raw bytes without going through the reader under test.
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace traverse::test {

struct RawDatagram {
  double time = 0;
  std::uint16_t port = 0;
  std::vector<std::uint8_t> payload;
};

inline std::vector<std::uint8_t> fileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

inline std::uint32_t rawLe32(const std::uint8_t* p) {
  return p[0] | p[1] << 8 | p[2] << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

inline std::vector<RawDatagram> rawDatagrams(const std::string& path) {
  const auto b = fileBytes(path);
  std::vector<RawDatagram> out;
  std::size_t off = 24;
  while (off + 16 <= b.size()) {
    const std::uint32_t incl = rawLe32(&b[off + 8]);
    const double t = rawLe32(&b[off]) + rawLe32(&b[off + 4]) * 1e-6;
    const std::uint8_t* f = &b[off + 16];
    off += 16 + incl;
    if (off > b.size() || incl < 42) break;
    RawDatagram d;
    d.time = t;
    d.port = static_cast<std::uint16_t>(f[36] << 8 | f[37]);
    d.payload.assign(f + 42, f + incl);
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace traverse::test
