#pragma once
// Slamtec RPLidar A1 serial protocol (115200 8N1; "RPLIDAR Interface Protocol and
// Application Notes"): requests, response descriptors and the responses of GET_INFO,
// GET_HEALTH, GET_SAMPLERATE and SCAN / FORCE_SCAN. Pure code: bytes in, messages out.
//
// A request is 0xA5 CMD, or 0xA5 CMD SIZE PAYLOAD CHECKSUM (XOR of every byte before it).
// A response starts with a 7-byte descriptor 0xA5 0x5A, a 30-bit length and 2-bit send mode
// (little endian u32), and a data type. SCAN answers with 5-byte nodes, endlessly:
//   byte 0  quality << 2 | !S << 1 | S     (S: the first node of a new 360° scan)
//   byte 1  angle_q6[6:0] << 1 | C         (C: check bit, always 1)
//   byte 2  angle_q6[14:7]                 (angle = angle_q6 / 64 degrees, clockwise)
//   byte 3-4 distance_q2, little endian    (distance = distance_q2 / 4 mm; 0: no return)
// A node whose S and !S agree or whose C is 0 is damaged: it is counted and the parser moves
// on by one byte until nodes line up again, so a glitch on the line never ends the scan
// stream.
// EXPRESS_SCAN (legacy capsules; request 0xA5 0x82 0x05 + 5 payload bytes, descriptor
// length 84, multiple, type 0x82) answers with 84-byte capsules of 32 samples:
//   byte 0  0xA << 4 | checksum[3:0]       byte 1  0x5 << 4 | checksum[7:4]
//   byte 2-3 S << 15 | start_angle_q6      (u16 little endian; S: the first capsule after
//                                           the request, or a restart after a glitch)
//   16 cabins of 5 bytes: distance1 (u16 LE, [15:1] mm, [0] dθ1 bit 4), distance2 likewise,
//                         byte 4 = dθ2[3:0] << 4 | dθ1[3:0]
// The checksum is the XOR of bytes 2..83. dθ is a 5-bit two's complement q3 angle
// compensation (the top bit the sign: -2 .. +1.875 degrees). Sample k (0..31) of capsule i
// lies at θ_k = ω_i + AngleDiff(ω_i, ω_i+1) / 32 · k − dθ_k, AngleDiff the clockwise step to
// the next capsule's start angle (+360 when it wraps), so a capsule is decoded when the next
// one arrives. A new 360° scan starts at a sample whose angle is smaller than the previous
// one's (or at the first sample of an S capsule). A capsule with a bad checksum is counted
// and skipped (the one before it, which needs its start angle, is dropped with it); bytes
// whose sync nibbles do not match are skipped one by one. Express distances are whole mm
// and have no quality (samples are reported with quality 0).
// Deterministic; a parser is not thread-safe.
#include <cstddef>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::sensors {

enum class RplidarCommand : std::uint8_t {
  Stop = 0x25, Reset = 0x40, Scan = 0x20, ExpressScan = 0x82, ForceScan = 0x21,
  GetInfo = 0x50, GetHealth = 0x52, GetSampleRate = 0x59,
};

enum class RplidarType : std::uint8_t {  // the descriptor's data type
  Info = 0x04, Health = 0x06, SampleRate = 0x15, ScanNode = 0x81, ExpressCapsule = 0x82,
};

std::vector<std::uint8_t> rplidarRequest(RplidarCommand command,
                                         const std::vector<std::uint8_t>& payload = {});
// A descriptor as the device sends it.
std::vector<std::uint8_t> rplidarDescriptor(std::uint32_t length, bool multiple, RplidarType type);

struct RplidarNode {
  bool start = false;       // the first node of a 360° scan
  std::uint8_t quality = 0; // 0..63
  double angleDeg = 0.0;    // clockwise, [0, 360)
  double distanceMm = 0.0;  // 0: no return
};
// Encodes a node (angle rounded to 1/64°, distance to 1/4 mm).
void encodeRplidarNode(const RplidarNode& node, std::uint8_t out[5]);

// One EXPRESS_SCAN capsule (84 bytes on the wire).
constexpr std::size_t kRplidarCapsuleSize = 84;
struct RplidarCapsule {
  bool start = false;                          // S
  std::uint16_t startAngleQ6 = 0;              // ω [1/64 degree], 0 .. 23039
  std::array<std::uint16_t, 32> distanceMm{};  // 0: no return; at most 32767
  std::array<std::int8_t, 32> compensationQ3{}; // dθ [1/8 degree], -16 .. 15
};
void encodeRplidarCapsule(const RplidarCapsule& capsule, std::uint8_t out[kRplidarCapsuleSize]);
// Nullopt when the sync nibbles or the checksum do not match.
std::optional<RplidarCapsule> decodeRplidarCapsule(const std::uint8_t* bytes);
// The 32 samples of `capsule`, placed between its start angle and `nextStartQ6` (the next
// capsule's): clockwise degrees in [0, 360), quality 0, start flags false.
std::array<RplidarNode, 32> rplidarCapsuleSamples(const RplidarCapsule& capsule,
                                                  std::uint16_t nextStartQ6);
// The capsule a device would send for 32 consecutive samples (clockwise angles, in order)
// whose next capsule starts at `nextStartDeg`: ω = the first sample's angle in q6, each dθ
// the rounded difference to the interpolated angle (clamped to -2 .. +1.875 degrees), each
// distance rounded to the mm. Decoded back, an angle is within 1/16 degree (plus the 1/128
// of ω) when the samples are evenly spread, a distance within 0.5 mm.
RplidarCapsule rplidarCapsuleFor(const RplidarNode* samples, double nextStartDeg, bool start);
std::uint16_t rplidarAngleQ6(double angleDeg);  // rounded, wrapped into [0, 360)

struct RplidarInfo {
  std::uint8_t model = 0, firmwareMinor = 0, firmwareMajor = 0, hardware = 0;
  std::string serial;  // 16 bytes as 32 hex digits
};
struct RplidarHealth {
  std::uint8_t status = 0;     // 0 good, 1 warning, 2 error (the motor must be reset)
  std::uint16_t errorCode = 0;
};
struct RplidarSampleRate {
  std::uint16_t standardUs = 0, expressUs = 0;  // [µs] per sample
};

struct RplidarResponse {
  RplidarType type = RplidarType::Info;
  std::vector<std::uint8_t> payload;  // a single response's bytes
};

class RplidarParser {
 public:
  struct Output {
    std::vector<RplidarResponse> responses;        // GET_INFO, GET_HEALTH, GET_SAMPLERATE ...
    std::vector<std::vector<RplidarNode>> scans;   // completed 360° scans, in order
  };
  Output feed(const std::uint8_t* data, std::size_t size);

  std::size_t badNodes() const { return badNodes_; }       // nodes failing their check bits
  std::size_t badCapsules() const { return badCapsules_; } // express capsules, bad checksum
  std::size_t capsules() const { return capsuleCount_; }  // good express capsules
  std::size_t skippedBytes() const { return skipped_; }    // bytes outside any response
  std::size_t nodes() const { return nodeCount_; }         // nodes and express samples decoded
  std::size_t pendingNodes() const { return scan_.size(); } // of the scan not yet complete

 private:
  enum class State { Descriptor, Single, Nodes, Capsules };
  void descriptorByte();
  void nodeBytes(Output& out);
  void capsuleBytes(Output& out);
  void addSample(const RplidarNode& n, Output& out);
  State state_ = State::Descriptor;
  std::vector<std::uint8_t> buffer_;
  std::uint32_t length_ = 0;
  RplidarType type_ = RplidarType::Info;
  std::vector<RplidarNode> scan_;
  bool scanStarted_ = false;
  std::optional<RplidarCapsule> pending_;  // the capsule waiting for the next start angle
  bool expressRestart_ = false;            // the next decoded sample starts a scan
  double lastAngle_ = -1.0;                // [deg] of the last express sample
  std::size_t badNodes_ = 0, skipped_ = 0, nodeCount_ = 0, badCapsules_ = 0, capsuleCount_ = 0;
};

Result<RplidarInfo> decodeRplidarInfo(const RplidarResponse& r);
Result<RplidarHealth> decodeRplidarHealth(const RplidarResponse& r);
Result<RplidarSampleRate> decodeRplidarSampleRate(const RplidarResponse& r);

}  // namespace traverse::sensors
