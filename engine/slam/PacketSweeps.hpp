#pragma once
// Sweeps from a bag's sweep messages: sensor_msgs/PointCloud2 (the velodyne driver's x y z
// intensity ring time clouds) or velodyne_msgs/VelodyneScan (one revolution of raw VLP-16
// data packets, decoded with sensors::Vlp16Decoder and the manual's VLP-16 table). Both give
// the same cloud: sensor frame [m], intensity, ring (0 = lowest beam) and time [s after the
// sweep's stamp].
//
// A VelodyneScan's sweep stamp is the time of its first firing, i.e. its first packet's stamp
// (the stamp a PointCloud2 of the same sweep carries; the scan's own header stamp is the last
// packet's, as the ROS driver writes it). Packet times come from the packets' 4-byte device
// timestamps [µs past the hour] relative to the first packet, which receive-time stamps only
// blur; when those are not consistent (not increasing, or more than a second apart) the
// packets' ROS stamps are used. Thread-safe, no state.
#include <cstdint>
#include <string>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"
#include "io/bag/BagReader.hpp"
#include "io/recording/Recording.hpp"

namespace traverse::slam {

inline constexpr const char* kPointCloud2Type = "sensor_msgs/PointCloud2";
inline constexpr const char* kVelodyneScanType = "velodyne_msgs/VelodyneScan";

struct SweepMessage {
  double stamp = 0.0;  // [s] of the sweep's first firing (PointCloud2: its header stamp)
  PointCloud cloud;
};

// True for the two message types above.
bool isSweepType(const std::string& type);

// Decodes a bag message of either type (chosen by its connection's type). Format errors
// name the message; Unsupported for another type or packets that are no VLP-16's.
Result<SweepMessage> decodeSweepMessage(const BagMessageView& message);

// The same for a message of any recording (ROS 1, CDR or a pcap's sweep).
Result<SweepMessage> decodeSweepMessage(const RecordingMessage& message);

// One VelodyneScan as one sweep.
Result<SweepMessage> packetSweep(const msg::VelodyneScan& scan);

// One VelodyneScan's packets (their 1206-byte payloads and ROS stamps) as one sweep.
Result<SweepMessage> packetSweep(const std::uint8_t* data, std::size_t size);

}  // namespace traverse::slam
