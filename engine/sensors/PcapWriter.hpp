#pragma once
// Writes libpcap 2.4 capture files (microsecond magic 0xA1B2C3D4, little endian, Ethernet
// link type) of UDP/IPv4 datagrams, as VeloView/Wireshark record a Velodyne: each datagram in
// an Ethernet II + IPv4 (20-byte header, checksum set) + UDP (checksum 0 = none) frame.
// sensors/PcapReader reads what this writes. Not thread-safe.
#include <cstdint>
#include <fstream>
#include <string>

#include "core/Result.hpp"

namespace traverse::sensors {

class PcapWriter {
 public:
  static Result<PcapWriter> open(const std::string& path);
  // timeSec: capture time [s since 1970], kept to the microsecond.
  Status writeUdp(double timeSec, std::uint32_t srcIp, std::uint16_t srcPort, std::uint32_t dstIp,
                  std::uint16_t dstPort, const std::uint8_t* payload, std::size_t size);
  Status close();

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace traverse::sensors
