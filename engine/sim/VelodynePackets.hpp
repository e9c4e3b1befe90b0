#pragma once
// A simulated VLP-16 sweep as the raw data the sensor sends: one velodyne_msgs/VelodyneScan
// holding the sweep's data packets (sensors/Vlp16Encoder.hpp; 1800 firing sequences make
// 75 packets of 24). Decoding it with sensors::Vlp16Decoder gives back the sweep's points
// (ranges are already in 2 mm units), with the same ring, intensity and per-point time.
#include "io/messages/Messages.hpp"
#include "sim/Vlp16Model.hpp"

namespace traverse::sim {

// Packet k is stamped with its first firing, sweep.startTime + 24 k firing cycles; the
// scan's header stamp is its last packet's (as the ROS velodyne driver stamps it), seq =
// sweep.index. Azimuth 0 at the sweep's first firing, stepping settings.azimuthStepDeg.
// An Invalid error when the sweep's points do not fit the firing table of `settings`.
Result<msg::VelodyneScan> sweepPackets(const Sweep& sweep, const Vlp16Settings& settings,
                                       const std::string& frameId);

}  // namespace traverse::sim
