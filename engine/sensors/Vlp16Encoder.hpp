#pragma once
// Velodyne VLP-16 data-packet encoding: the inverse of Vlp16Decoder for single-return
// packets, as the VLP-16 user manual ch. 9 lays them out (1206-byte payload: 12 blocks of
// {0xFFEE, azimuth [0.01°], 2 firing sequences × 16 channels of (distance [2 mm],
// reflectivity)}, a 4-byte timestamp [µs past the hour] of the packet's first firing, the
// return-mode byte 0x37 "strongest" and the product id 0x22 "VLP-16"). Multi-byte fields
// are little endian. Used by the simulator to write velodyne_msgs/VelodyneScan.
//
// Channels are in firing order (laser ids of VelodyneCalibration::vlp16(): -15°, 1°, -13°,
// 3°, ... 15°); a block's azimuth is that of its first firing, and the decoder interpolates
// the others from the step to the next block, so sequences must be evenly spaced in
// azimuth for an exact round trip. Pure code, thread-safe, deterministic.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"

namespace traverse::sensors {

// One firing sequence: the 16 lasers fired once, at one azimuth.
struct Vlp16FiringSequence {
  double azimuthDeg = 0.0;                    // [°] of its first firing; wrapped to [0, 360)
  std::array<std::uint16_t, 16> distance{};   // per channel [resolution units], 0 = no return
  std::array<std::uint8_t, 16> reflectivity{};
};

struct Vlp16Packet {
  double stamp = 0.0;  // [s] time of the packet's first firing (the packet's ROS stamp)
  std::array<std::uint8_t, 1206> data{};
};

struct Vlp16EncoderSettings {
  double firingCycle = 55.296e-6;   // [s] between firing sequences
  double channelSpacing = 2.304e-6; // [s] between the lasers of a sequence
  double distanceResolution = 0.002;  // [m] per distance unit
  std::uint8_t returnMode = 0x37;   // strongest
  std::uint8_t productId = 0x22;    // VLP-16
  Status validate() const;
};

// The firing channel (0..15, firing order) of the VLP-16 laser on `ring` (0 = -15°, 15 =
// +15°); -1 for a ring above 15.
int vlp16ChannelOfRing(std::uint16_t ring);

// Packs `sequences` (sequence i fires at firstFiring + i × firingCycle) into packets of 24
// sequences; a last partial packet is padded with empty sequences that continue the
// azimuth step. Each packet's 4-byte timestamp is its stamp's microseconds past the hour.
std::vector<Vlp16Packet> encodeVlp16Packets(const std::vector<Vlp16FiringSequence>& sequences,
                                            double firstFiring,
                                            const Vlp16EncoderSettings& settings = {});

// The firing sequences of one sweep given as a cloud in the sensor frame with ring, time
// [s after the sweep's first firing] and intensity (0..255, the reflectivity byte; 0 when
// absent): a point's channel comes from its ring, its sequence from its time, its distance
// from its range. Sequence i has azimuth startAzimuthDeg + i × degPerSequence. An Invalid
// error names the first point that fits no slot (outside the `count` sequences, off the
// firing times by more than a quarter channel spacing, a ring above 15, a range beyond the
// 16-bit field) or shares a slot with another.
Result<std::vector<Vlp16FiringSequence>> vlp16SequencesFromCloud(
    const PointCloud& cloud, std::size_t count, double startAzimuthDeg, double degPerSequence,
    const Vlp16EncoderSettings& settings = {});

}  // namespace traverse::sensors
