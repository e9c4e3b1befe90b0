#include "sensors/Vlp16Encoder.hpp"

#include <cmath>
#include <string>

namespace traverse::sensors {
namespace {

constexpr std::size_t kBlocks = 12;
constexpr std::size_t kBlockSize = 100;
constexpr std::size_t kSequencesPerPacket = 2 * kBlocks;

void putLe16(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xff);
  p[1] = static_cast<std::uint8_t>((v >> 8) & 0xff);
}

std::uint16_t centiDegrees(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0) w += 360.0;
  const auto c = static_cast<long>(std::llround(w * 100.0));
  return static_cast<std::uint16_t>(c % 36000);
}

std::uint32_t microsecondsPastHour(double stamp) {
  double us = std::fmod(stamp, 3600.0) * 1e6;
  if (us < 0) us += 3600e6;
  const auto v = static_cast<std::uint64_t>(std::llround(us));
  return static_cast<std::uint32_t>(v % 3600000000ull);
}

}  // namespace

Status Vlp16EncoderSettings::validate() const {
  if (!(firingCycle > 0) || !(channelSpacing > 0) || channelSpacing * 16 > firingCycle) {
    return Error::invalid("VLP-16 packet timing needs 16 channel spacings inside one cycle");
  }
  if (!(distanceResolution > 0)) {
    return Error::invalid("VLP-16 packet distance resolution must be > 0");
  }
  return {};
}

int vlp16ChannelOfRing(std::uint16_t ring) {
  if (ring > 15) return -1;
  // Elevation 2 ring - 15: the negative ones fire on the even channels, the positive on odd.
  return ring < 8 ? 2 * ring : 2 * ring - 15;
}

std::vector<Vlp16Packet> encodeVlp16Packets(const std::vector<Vlp16FiringSequence>& sequences,
                                            double firstFiring,
                                            const Vlp16EncoderSettings& s) {
  std::vector<Vlp16Packet> packets;
  const std::size_t count = (sequences.size() + kSequencesPerPacket - 1) / kSequencesPerPacket;
  packets.resize(count);
  const double step = sequences.size() > 1 ? sequences[1].azimuthDeg - sequences[0].azimuthDeg
                                           : 0.0;
  for (std::size_t p = 0; p < count; ++p) {
    Vlp16Packet& packet = packets[p];
    const std::size_t first = p * kSequencesPerPacket;
    packet.stamp = firstFiring + static_cast<double>(first) * s.firingCycle;
    for (std::size_t b = 0; b < kBlocks; ++b) {
      std::uint8_t* block = packet.data.data() + b * kBlockSize;
      block[0] = 0xFF;
      block[1] = 0xEE;
      const std::size_t head = first + 2 * b;
      const double azimuth = head < sequences.size()
                                 ? sequences[head].azimuthDeg
                                 : sequences.back().azimuthDeg +
                                       step * static_cast<double>(head + 1 - sequences.size());
      putLe16(block + 2, centiDegrees(azimuth));
      for (std::size_t f = 0; f < 2; ++f) {
        if (head + f >= sequences.size()) continue;  // padding: no returns
        const auto& seq = sequences[head + f];
        for (std::size_t c = 0; c < 16; ++c) {
          std::uint8_t* slot = block + 4 + (f * 16 + c) * 3;
          putLe16(slot, seq.distance[c]);
          slot[2] = seq.reflectivity[c];
        }
      }
    }
    const std::uint32_t ts = microsecondsPastHour(packet.stamp);
    for (std::size_t k = 0; k < 4; ++k) {
      packet.data[1200 + k] = static_cast<std::uint8_t>((ts >> (8 * k)) & 0xff);
    }
    packet.data[1204] = s.returnMode;
    packet.data[1205] = s.productId;
  }
  return packets;
}

Result<std::vector<Vlp16FiringSequence>> vlp16SequencesFromCloud(
    const PointCloud& cloud, std::size_t count, double startAzimuthDeg, double degPerSequence,
    const Vlp16EncoderSettings& s) {
  TRAVERSE_TRY(s.validate());
  if (!cloud.empty() && (!cloud.has(kRing) || !cloud.has(kTime))) {
    return Error::invalid("a VLP-16 sweep needs ring and time fields to be packed into packets");
  }
  std::vector<Vlp16FiringSequence> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    out[i].azimuthDeg = startAzimuthDeg + static_cast<double>(i) * degPerSequence;
  }
  const bool hasIntensity = cloud.has(kIntensity);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto where = [&](const std::string& what) {
      return Error::invalid("sweep point " + std::to_string(i) + " " + what);
    };
    const int channel = vlp16ChannelOfRing(cloud.ring[i]);
    if (channel < 0) return where("has ring " + std::to_string(cloud.ring[i]) + " (VLP-16: 0-15)");
    const double t = cloud.time[i] - channel * s.channelSpacing;
    const double k = std::round(t / s.firingCycle);
    if (std::abs(t - k * s.firingCycle) > 0.25 * s.channelSpacing) {
      return where("is not at a firing time of its channel");
    }
    if (k < 0 || k >= static_cast<double>(count)) return where("fires outside the sweep");
    const double units = std::round(cloud.positions[i].cast<double>().norm() /
                                    s.distanceResolution);
    if (units < 1 || units > 65535) return where("has a range the packets cannot hold");
    auto& seq = out[static_cast<std::size_t>(k)];
    const auto c = static_cast<std::size_t>(channel);
    if (seq.distance[c] != 0) return where("shares its firing with another point");
    seq.distance[c] = static_cast<std::uint16_t>(units);
    const float intensity = hasIntensity ? cloud.intensity[i] : 0.0f;
    seq.reflectivity[c] = static_cast<std::uint8_t>(std::lround(
        std::fmin(255.0, std::fmax(0.0, static_cast<double>(intensity)))));
  }
  return out;
}

}  // namespace traverse::sensors
