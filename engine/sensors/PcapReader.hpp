#pragma once
// libpcap capture files (format 2.4: both byte orders, microsecond magic 0xA1B2C3D4 and
// nanosecond magic 0xA1B23C4D) holding UDP over IPv4 on Ethernet (VLAN tags skipped),
// Linux cooked capture (SLL) or raw IP. Records shorter than the packet (snaplen) are read
// as far as they go and flagged. IPv4 fragments are skipped and counted.
//
// A truncated or corrupt file reads what is readable: next() stops at the first record
// whose header makes no sense and stats() says why. Never throws on bad data.
// Not thread-safe; copies share the (immutable) file bytes.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::sensors {

struct UdpDatagram {
  double timeSec = 0.0;  // capture time [s since 1970]
  std::uint32_t srcIp = 0, dstIp = 0;  // host order
  std::uint16_t srcPort = 0, dstPort = 0;
  const std::uint8_t* data = nullptr;  // the UDP payload; valid while the reader lives
  std::size_t size = 0;                // bytes available (may be < declared if truncated)
  bool truncated = false;              // the capture cut the payload short (snaplen)
};

struct PcapStats {
  std::size_t records = 0;          // pcap records read
  std::size_t udp = 0;              // UDP datagrams returned
  std::size_t notUdp = 0;           // records that are not UDP/IPv4 (ARP, TCP, IPv6, ...)
  std::size_t fragments = 0;        // IPv4 fragments skipped
  std::size_t truncatedPayloads = 0;
  bool truncatedFile = false;       // the file ends inside a record
  std::string stopReason;           // why reading stopped early, empty at a clean end
};

class PcapReader {
 public:
  static Result<PcapReader> open(const std::string& path);
  static Result<PcapReader> fromMemory(std::vector<std::uint8_t> bytes,
                                       std::string name = "<memory>");

  // The next UDP datagram, or nullopt at the end of the readable data.
  std::optional<UdpDatagram> next();

  const PcapStats& stats() const { return stats_; }
  std::vector<std::string> warnings() const;  // one sentence each, naming the file
  std::uint32_t linkType() const { return linkType_; }
  std::uint32_t snapLength() const { return snaplen_; }
  bool nanosecond() const { return nano_; }
  bool byteSwapped() const { return swapped_; }
  double progress() const;  // fraction of the file consumed

 private:
  PcapReader() = default;
  Status readHeader();
  std::optional<UdpDatagram> parseFrame(const std::uint8_t* p, std::size_t n,
                                        std::size_t origLen, double t);
  std::uint32_t u32(std::size_t at) const;

  std::shared_ptr<const std::vector<std::uint8_t>> bytes_;
  std::string name_;
  std::size_t pos_ = 0;
  bool swapped_ = false, nano_ = false;
  std::uint32_t linkType_ = 0, snaplen_ = 0;
  PcapStats stats_;
};

}  // namespace traverse::sensors
