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
// stream. Express scans (EXPRESS_SCAN capsules) are not parsed yet.
// Deterministic; a parser is not thread-safe.
#include <cstddef>
#include <cstdint>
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
  std::size_t skippedBytes() const { return skipped_; }    // bytes outside any response
  std::size_t nodes() const { return nodeCount_; }

 private:
  enum class State { Descriptor, Single, Nodes };
  State state_ = State::Descriptor;
  std::vector<std::uint8_t> buffer_;
  std::uint32_t length_ = 0;
  RplidarType type_ = RplidarType::Info;
  std::vector<RplidarNode> scan_;
  bool scanStarted_ = false;
  std::size_t badNodes_ = 0, skipped_ = 0, nodeCount_ = 0;
};

Result<RplidarInfo> decodeRplidarInfo(const RplidarResponse& r);
Result<RplidarHealth> decodeRplidarHealth(const RplidarResponse& r);
Result<RplidarSampleRate> decodeRplidarSampleRate(const RplidarResponse& r);

}  // namespace traverse::sensors
