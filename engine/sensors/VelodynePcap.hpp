#pragma once
// Decodes every Velodyne packet of a pcap capture: data packets (UDP destination port 2368,
// 1206 bytes) into sweeps, position packets (port 8308, 512 bytes) into PositionPacket.
// Damaged packets are counted and skipped; a damaged file yields what was readable plus
// warnings (also sent to Progress::warn).
#include <cstdint>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "sensors/VelodynePosition.hpp"
#include "sensors/Vlp16Decoder.hpp"

namespace traverse::sensors {

constexpr std::uint16_t kVelodyneDataPort = 2368;
constexpr std::uint16_t kVelodynePositionPort = 8308;

struct VelodyneCapture {
  std::vector<VelodyneSweep> sweeps;       // in time order; the first and last may be partial
  std::vector<PositionPacket> positions;   // in time order
  std::size_t dataPackets = 0;             // well-formed data packets decoded
  std::size_t positionPackets = 0;
  std::size_t otherDatagrams = 0;          // UDP to other ports or of other sizes
  std::size_t badPackets = 0;              // data packets the decoder rejected
  VelodyneModel model = VelodyneModel::Unknown;       // of the last data packet
  ReturnMode returnMode = ReturnMode::Unknown;
  std::uint8_t productId = 0;
  double firstTime = 0.0, lastTime = 0.0;  // capture times of the first/last data packet [s]
  double revolutions = 0.0;                // azimuth travelled / 360°
  std::vector<std::string> warnings;
};

struct VelodynePcapOptions {
  Vlp16DecoderConfig decoder;
  bool keepSweeps = true;  // false: count only (for `traverse info`)
};

Result<VelodyneCapture> decodeVelodynePcap(const std::string& path,
                                           const VelodynePcapOptions& options = {},
                                           const Progress& progress = Progress::none());
Result<VelodyneCapture> decodeVelodynePcap(std::vector<std::uint8_t> bytes,
                                           const std::string& name,
                                           const VelodynePcapOptions& options = {},
                                           const Progress& progress = Progress::none());

}  // namespace traverse::sensors
