#include "devices/Vlp16Scans.hpp"

#include <algorithm>
#include <cmath>

namespace traverse::devices {

std::vector<CompletedScan> Vlp16ScanAssembler::add(const std::uint8_t* data, double arrival) {
  const int azimuth = data[2] | data[3] << 8;
  const std::uint32_t micros = data[1200] | data[1201] << 8 | data[1202] << 16 |
                               static_cast<std::uint32_t>(data[1203]) << 24;
  if (!open_.packets.empty() &&
      (azimuth < previousAzimuth_ || open_.packets.size() >= maxPackets_)) {
    close();
  }
  previousAzimuth_ = azimuth;
  msg::VelodynePacket p;
  std::copy(data, data + p.data.size(), p.data.begin());
  open_.packets.push_back(p);
  openTimes_.push_back(clock_.add(micros, arrival));
  lastArrival_ = arrival;
  return release(false);
}

void Vlp16ScanAssembler::close() {
  if (open_.packets.empty()) return;
  Held h;
  h.scan.scan.header.seq = seq_++;
  h.scan.scan.header.frameId = frameId_;
  h.scan.scan.packets = std::move(open_.packets);
  h.scan.arrival = lastArrival_;
  h.times = std::move(openTimes_);
  held_.push_back(std::move(h));
  open_.packets.clear();
  openTimes_.clear();
  previousAzimuth_ = -1;
}

std::vector<CompletedScan> Vlp16ScanAssembler::release(bool all) {
  std::vector<CompletedScan> out;
  if (held_.empty() || (!all && !clock_.settled())) return out;
  for (auto& h : held_) {
    auto& packets = h.scan.scan.packets;
    for (std::size_t i = 0; i < packets.size(); ++i) {
      packets[i].stamp = msg::Time::fromSec(h.times[i] + clock_.offset());
    }
    h.scan.scan.header.stamp = packets.back().stamp;
    out.push_back(std::move(h.scan));
  }
  held_.clear();
  return out;
}

std::vector<CompletedScan> Vlp16ScanAssembler::finish() {
  close();
  return release(true);
}

}  // namespace traverse::devices
