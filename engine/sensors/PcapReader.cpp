#include "sensors/PcapReader.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>

namespace traverse::sensors {
namespace {

constexpr std::uint32_t kLinkEthernet = 1;
constexpr std::uint32_t kLinkRaw = 101;
constexpr std::uint32_t kLinkLinuxSll = 113;
constexpr std::size_t kGlobalHeader = 24;
constexpr std::size_t kRecordHeader = 16;
constexpr std::uint32_t kMaxRecord = 256 * 1024;  // larger than any sane snaplen

std::uint16_t be16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] << 8 | p[1]); }
std::uint32_t be32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) << 24 | p[1] << 16 | p[2] << 8 | p[3];
}

}  // namespace

Result<PcapReader> PcapReader::open(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Error::io(path + ": cannot open the file");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)),
                                  std::istreambuf_iterator<char>());
  return fromMemory(std::move(bytes), path);
}

Result<PcapReader> PcapReader::fromMemory(std::vector<std::uint8_t> bytes, std::string name) {
  PcapReader r;
  r.bytes_ = std::make_shared<const std::vector<std::uint8_t>>(std::move(bytes));
  r.name_ = std::move(name);
  TRAVERSE_TRY(r.readHeader());
  return r;
}

std::uint32_t PcapReader::u32(std::size_t at) const {
  const std::uint8_t* p = bytes_->data() + at;
  const std::uint32_t le = p[0] | p[1] << 8 | p[2] << 16 | static_cast<std::uint32_t>(p[3]) << 24;
  return swapped_ ? be32(p) : le;
}

Status PcapReader::readHeader() {
  const auto& b = *bytes_;
  if (b.size() < kGlobalHeader) return Error::format(name_ + ": too short for a pcap header");
  const std::uint32_t magicLe = b[0] | b[1] << 8 | b[2] << 16 | static_cast<std::uint32_t>(b[3]) << 24;
  const std::uint32_t magicBe = be32(b.data());
  if (magicLe == 0xA1B2C3D4 || magicLe == 0xA1B23C4D) {
    swapped_ = false;
    nano_ = magicLe == 0xA1B23C4D;
  } else if (magicBe == 0xA1B2C3D4 || magicBe == 0xA1B23C4D) {
    swapped_ = true;
    nano_ = magicBe == 0xA1B23C4D;
  } else if (magicLe == 0x0A0D0D0A) {
    return Error::unsupported(name_ + ": is a pcapng file; only libpcap 2.4 files are read");
  } else {
    return Error::format(name_ + ": is not a pcap file (bad magic number)");
  }
  const std::uint32_t versions = u32(4);
  const unsigned major = swapped_ ? versions >> 16 : versions & 0xFFFF;
  if (major != 2) return Error::unsupported(name_ + ": pcap major version is not 2");
  snaplen_ = u32(16);
  linkType_ = u32(20) & 0x0FFFFFFF;  // upper bits may carry FCS flags
  if (linkType_ != kLinkEthernet && linkType_ != kLinkRaw && linkType_ != kLinkLinuxSll) {
    return Error::unsupported(name_ + ": link type " + std::to_string(linkType_) +
                              " is not Ethernet, Linux cooked or raw IP");
  }
  pos_ = kGlobalHeader;
  return {};
}

std::optional<UdpDatagram> PcapReader::next() {
  const auto& b = *bytes_;
  while (pos_ < b.size()) {
    if (b.size() - pos_ < kRecordHeader) {
      stats_.truncatedFile = true;
      stats_.stopReason = "the file ends inside a record header";
      pos_ = b.size();
      return std::nullopt;
    }
    const std::uint32_t sec = u32(pos_), frac = u32(pos_ + 4);
    const std::uint32_t incl = u32(pos_ + 8), orig = u32(pos_ + 12);
    if (incl > kMaxRecord || (orig != 0 && incl > orig)) {
      stats_.stopReason = "record at byte " + std::to_string(pos_) + " claims " +
                          std::to_string(incl) + " bytes";
      pos_ = b.size();
      return std::nullopt;
    }
    const std::size_t body = pos_ + kRecordHeader;
    if (b.size() - body < incl) {
      stats_.truncatedFile = true;
      stats_.stopReason = "the file ends inside the record at byte " + std::to_string(pos_);
      pos_ = b.size();
      return std::nullopt;
    }
    pos_ = body + incl;
    ++stats_.records;
    const double t = sec + frac * (nano_ ? 1e-9 : 1e-6);
    if (auto d = parseFrame(b.data() + body, incl, orig, t)) {
      ++stats_.udp;
      return d;
    }
  }
  return std::nullopt;
}

std::optional<UdpDatagram> PcapReader::parseFrame(const std::uint8_t* p, std::size_t n,
                                                  std::size_t origLen, double t) {
  std::size_t off = 0;
  std::uint16_t etherType = 0x0800;
  if (linkType_ == kLinkEthernet) {
    if (n < 14) return ++stats_.notUdp, std::nullopt;
    etherType = be16(p + 12);
    off = 14;
    while ((etherType == 0x8100 || etherType == 0x88A8 || etherType == 0x9100) && n >= off + 4) {
      etherType = be16(p + off + 2);
      off += 4;
    }
  } else if (linkType_ == kLinkLinuxSll) {
    if (n < 16) return ++stats_.notUdp, std::nullopt;
    etherType = be16(p + 14);
    off = 16;
  }
  if (etherType != 0x0800 || n < off + 20 || (p[off] >> 4) != 4) {
    return ++stats_.notUdp, std::nullopt;
  }
  const std::uint8_t* ip = p + off;
  const std::size_t ihl = static_cast<std::size_t>(ip[0] & 0x0F) * 4;
  const std::uint16_t flagsFrag = be16(ip + 6);
  if ((flagsFrag & 0x2000) != 0 || (flagsFrag & 0x1FFF) != 0) {
    return ++stats_.fragments, std::nullopt;
  }
  if (ihl < 20 || ip[9] != 17 || n < off + ihl + 8) return ++stats_.notUdp, std::nullopt;
  const std::uint8_t* udp = ip + ihl;
  UdpDatagram d;
  d.timeSec = t;
  d.srcIp = be32(ip + 12);
  d.dstIp = be32(ip + 16);
  d.srcPort = be16(udp);
  d.dstPort = be16(udp + 2);
  const std::size_t udpLen = be16(udp + 4);
  const std::size_t declared = udpLen >= 8 ? udpLen - 8 : 0;
  const std::size_t available = n - (off + ihl + 8);
  d.data = udp + 8;
  d.size = std::min(declared, available);
  d.truncated = available < declared || n < origLen;
  if (d.truncated) ++stats_.truncatedPayloads;
  return d;
}

std::vector<std::string> PcapReader::warnings() const {
  std::vector<std::string> w;
  if (stats_.fragments > 0) {
    w.push_back(name_ + ": " + std::to_string(stats_.fragments) + " IPv4 fragments skipped");
  }
  if (stats_.truncatedPayloads > 0) {
    w.push_back(name_ + ": " + std::to_string(stats_.truncatedPayloads) +
                " UDP payloads were cut short by the capture");
  }
  if (!stats_.stopReason.empty()) {
    w.push_back(name_ + ": reading stopped early: " + stats_.stopReason);
  }
  return w;
}

double PcapReader::progress() const {
  return bytes_->empty() ? 1.0 : static_cast<double>(pos_) / static_cast<double>(bytes_->size());
}

}  // namespace traverse::sensors
