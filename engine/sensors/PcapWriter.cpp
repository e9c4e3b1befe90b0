#include "sensors/PcapWriter.hpp"

#include <cmath>
#include <vector>

namespace traverse::sensors {
namespace {

void le32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void le16(std::vector<std::uint8_t>& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v));
  b.push_back(static_cast<std::uint8_t>(v >> 8));
}
void be16(std::vector<std::uint8_t>& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v >> 8));
  b.push_back(static_cast<std::uint8_t>(v));
}
void be32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  be16(b, static_cast<std::uint16_t>(v >> 16));
  be16(b, static_cast<std::uint16_t>(v));
}

}  // namespace

Result<PcapWriter> PcapWriter::open(const std::string& path) {
  PcapWriter w;
  w.path_ = path;
  w.out_.open(path, std::ios::binary | std::ios::trunc);
  if (!w.out_) return Error::io(path + ": cannot be created");
  std::vector<std::uint8_t> h;
  le32(h, 0xA1B2C3D4u);
  le16(h, 2);
  le16(h, 4);
  le32(h, 0);      // thiszone
  le32(h, 0);      // sigfigs
  le32(h, 65535);  // snaplen
  le32(h, 1);      // LINKTYPE_ETHERNET
  w.out_.write(reinterpret_cast<const char*>(h.data()), static_cast<std::streamsize>(h.size()));
  if (!w.out_) return Error::io(path + ": write failed");
  return w;
}

Status PcapWriter::writeUdp(double timeSec, std::uint32_t srcIp, std::uint16_t srcPort,
                            std::uint32_t dstIp, std::uint16_t dstPort,
                            const std::uint8_t* payload, std::size_t size) {
  if (size > 65507) return Error::invalid("a UDP datagram holds at most 65507 bytes");
  std::vector<std::uint8_t> f;
  f.reserve(42 + size);
  for (int i = 0; i < 6; ++i) f.push_back(0xFF);  // destination MAC: broadcast
  for (std::uint8_t b : {0x60, 0x76, 0x88, 0x00, 0x00, 0x01}) f.push_back(b);  // Velodyne OUI
  be16(f, 0x0800);
  const std::size_t ip = f.size();
  f.push_back(0x45);
  f.push_back(0);
  be16(f, static_cast<std::uint16_t>(20 + 8 + size));
  be16(f, 0);
  be16(f, 0x4000);  // don't fragment
  f.push_back(64);  // TTL
  f.push_back(17);  // UDP
  be16(f, 0);       // checksum, set below
  be32(f, srcIp);
  be32(f, dstIp);
  std::uint32_t sum = 0;
  for (std::size_t i = ip; i < ip + 20; i += 2) sum += static_cast<std::uint32_t>(f[i] << 8 | f[i + 1]);
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  const auto check = static_cast<std::uint16_t>(~sum);
  f[ip + 10] = static_cast<std::uint8_t>(check >> 8);
  f[ip + 11] = static_cast<std::uint8_t>(check);
  be16(f, srcPort);
  be16(f, dstPort);
  be16(f, static_cast<std::uint16_t>(8 + size));
  be16(f, 0);
  f.insert(f.end(), payload, payload + size);
  std::vector<std::uint8_t> rec;
  const double whole = std::floor(timeSec);
  auto micros = static_cast<std::uint32_t>(std::llround((timeSec - whole) * 1e6));
  auto sec = static_cast<std::uint32_t>(whole);
  if (micros >= 1000000u) {
    micros -= 1000000u;
    ++sec;
  }
  le32(rec, sec);
  le32(rec, micros);
  le32(rec, static_cast<std::uint32_t>(f.size()));
  le32(rec, static_cast<std::uint32_t>(f.size()));
  out_.write(reinterpret_cast<const char*>(rec.data()), static_cast<std::streamsize>(rec.size()));
  out_.write(reinterpret_cast<const char*>(f.data()), static_cast<std::streamsize>(f.size()));
  if (!out_) return Error::io(path_ + ": write failed (disk full?)");
  return {};
}

Status PcapWriter::close() {
  out_.close();
  if (!out_) return Error::io(path_ + ": write failed (disk full?)");
  return {};
}

}  // namespace traverse::sensors
