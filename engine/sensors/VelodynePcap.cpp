#include "sensors/VelodynePcap.hpp"

#include <utility>

#include "sensors/PcapReader.hpp"

namespace traverse::sensors {
namespace {

std::uint16_t firstAzimuth(const std::uint8_t* packet) {
  return static_cast<std::uint16_t>(packet[2] | packet[3] << 8);
}

Result<VelodyneCapture> decodeAll(PcapReader& reader, const std::string& name,
                                  const VelodynePcapOptions& options, const Progress& progress) {
  VelodyneCapture cap;
  Vlp16Decoder decoder(options.decoder);
  int previousAzimuth = -1;
  std::string firstError;
  std::size_t n = 0;
  while (auto d = reader.next()) {
    if (++n % 256 == 0) {
      if (progress.cancelled()) return Error::cancelled();
      progress.report(reader.progress(), "decoding packets");
    }
    if (d->dstPort == kVelodyneDataPort && d->size == kVelodyneDataPacketSize) {
      Result<std::vector<VelodyneSweep>> sweeps = std::vector<VelodyneSweep>{};
      if (options.keepSweeps) {
        sweeps = decoder.addPacket(d->data, d->size, d->timeSec);
      } else if (auto r = decoder.decodePacket(d->data, d->size); !r) {
        sweeps = r.error();
      }
      if (!sweeps) {
        if (firstError.empty()) firstError = sweeps.error().message;
        ++cap.badPackets;
        continue;
      }
      for (auto& s : *sweeps) cap.sweeps.push_back(std::move(s));
      if (cap.dataPackets == 0) cap.firstTime = d->timeSec;
      cap.lastTime = d->timeSec;
      ++cap.dataPackets;
      cap.model = decoder.model();
      cap.returnMode = decoder.returnMode();
      cap.productId = d->data[1205];
      const int az = firstAzimuth(d->data);
      if (previousAzimuth >= 0) cap.revolutions += ((az - previousAzimuth + 36000) % 36000) / 36000.0;
      previousAzimuth = az;
    } else if (d->dstPort == kVelodynePositionPort && d->size == kVelodynePositionPacketSize) {
      auto pos = decodePositionPacket(d->data, d->size);
      if (pos) {
        cap.positions.push_back(std::move(*pos));
        ++cap.positionPackets;
      }
    } else {
      ++cap.otherDatagrams;
    }
  }
  if (options.keepSweeps) {
    if (auto last = decoder.finish()) cap.sweeps.push_back(std::move(*last));
  }
  cap.warnings = reader.warnings();
  if (cap.badPackets > 0) {
    cap.warnings.push_back(name + ": " + std::to_string(cap.badPackets) +
                           " data packets skipped (first: " + firstError + ")");
  }
  for (const auto& w : cap.warnings) progress.warn(w);
  progress.report(1.0, "decoding packets");
  return cap;
}

}  // namespace

Result<VelodyneCapture> decodeVelodynePcap(const std::string& path,
                                           const VelodynePcapOptions& options,
                                           const Progress& progress) {
  auto reader = PcapReader::open(path);
  if (!reader) return reader.error();
  return decodeAll(*reader, path, options, progress);
}

Result<VelodyneCapture> decodeVelodynePcap(std::vector<std::uint8_t> bytes,
                                           const std::string& name,
                                           const VelodynePcapOptions& options,
                                           const Progress& progress) {
  auto reader = PcapReader::fromMemory(std::move(bytes), name);
  if (!reader) return reader.error();
  return decodeAll(*reader, name, options, progress);
}

}  // namespace traverse::sensors
