#include "sim/VelodynePackets.hpp"

#include <cmath>

#include "sensors/Vlp16Encoder.hpp"

namespace traverse::sim {

Result<msg::VelodyneScan> sweepPackets(const Sweep& sweep, const Vlp16Settings& settings,
                                       const std::string& frameId) {
  sensors::Vlp16EncoderSettings es;
  es.firingCycle = settings.firingCycle;
  es.channelSpacing = settings.channelSpacing;
  es.distanceResolution = settings.rangeResolution > 0 ? settings.rangeResolution : 0.002;
  auto sequences = sensors::vlp16SequencesFromCloud(
      sweep.cloud, static_cast<std::size_t>(settings.firingsPerSweep), 0.0,
      settings.azimuthStepDeg, es);
  if (!sequences) {
    return Error::invalid("sweep " + std::to_string(sweep.index) +
                          " does not fit the VLP-16 packets: " + sequences.error().message);
  }
  const auto packets = sensors::encodeVlp16Packets(*sequences, sweep.startTime, es);
  msg::VelodyneScan scan;
  scan.header.seq = static_cast<std::uint32_t>(sweep.index);
  scan.header.frameId = frameId;
  scan.packets.resize(packets.size());
  for (std::size_t i = 0; i < packets.size(); ++i) {
    scan.packets[i].stamp = msg::Time::fromSec(packets[i].stamp);
    scan.packets[i].data = packets[i].data;
  }
  if (!scan.packets.empty()) scan.header.stamp = scan.packets.back().stamp;
  return scan;
}

}  // namespace traverse::sim
