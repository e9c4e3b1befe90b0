// Fuzz target: the bytes are a pcap file; every datagram goes through the packet decoder
// (sweep assembly included) and the position-packet parser. Also each 1206-byte window at
// the start is decoded as a raw data packet, so that mutations reach the block fields even
// when the pcap framing is destroyed.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sensors/VelodynePcap.hpp"
#include "sensors/Vlp16Decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace traverse::sensors;
  std::vector<std::uint8_t> bytes(data, data + size);
  auto cap = decodeVelodynePcap(bytes, "fuzz.pcap");
  if (cap.ok()) {
    std::size_t n = 0;
    for (const auto& s : cap->sweeps) n += s.cloud.size();
    (void)n;
  }
  Vlp16Decoder decoder;
  for (std::size_t off = 0; off + kVelodyneDataPacketSize <= size && off < 4 * 1248; off += 1248) {
    auto r = decoder.addPacket(data + off, kVelodyneDataPacketSize, 0.001 * static_cast<double>(off));
    (void)r;
  }
  if (size >= kVelodynePositionPacketSize) {
    auto p = decodePositionPacket(data, kVelodynePositionPacketSize);
    (void)p;
  }
  return 0;
}
