#pragma once
// Velodyne data-packet decoding (VLP-16 first; HDL-32E and VLP-32C share the layout) and
// sweep assembly. Pure code: bytes in, points out, no I/O.
//
// Packet (1206-byte UDP payload, VLP-16 user manual ch. 9): 12 blocks of 100 bytes
// {0xFFEE, azimuth uint16 [0.01°], 32 × (distance uint16 [2 mm], reflectivity uint8)},
// a 4-byte timestamp [µs past the hour], return-mode byte (0x37 strongest, 0x38 last,
// 0x39 dual) and product-id byte (0x22 VLP-16, 0x21 HDL-32E, 0x28 VLP-32C). Multi-byte
// fields are little endian.
//
// Frame: sensor frame of the ROS velodyne driver, x forward, y left, z up [m]; the azimuth
// turns clockwise seen from above, 0° = +x. Calibration is applied as the ROS driver does
// (rot/vert corrections, dist_correction with the two-point x/y correction, vertical and
// horizontal beam offsets, focal intensity correction).
//
// Threading: a decoder is not thread-safe; use one per stream. Deterministic.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"
#include "sensors/VelodyneCalibration.hpp"

namespace traverse::sensors {

constexpr std::size_t kVelodyneDataPacketSize = 1206;

enum class VelodyneModel : std::uint8_t { Unknown, Vlp16, Hdl32e, Vlp32c };
enum class ReturnMode : std::uint8_t { Unknown, Strongest, Last, Dual };

// Which return a point is. In dual mode the sensor reports per firing the last return and
// the strongest one (the second strongest when the last one is also the strongest).
enum class ReturnType : std::uint8_t {
  Strongest,           // single-return strongest mode
  Last,                // single-return last mode
  DualIdentical,       // dual mode, a single echo: both reports equal (emitted once, see
                       // Vlp16DecoderConfig) or the second report empty
  DualLastStrongest,   // dual mode, the last return, which is also the stronger one
  DualLastWeak,        // dual mode, the last return, weaker than the other one
  DualFirstStrongest,  // dual mode, the earlier return, the stronger one
  DualFirstWeak,       // dual mode, the earlier return, the weaker one
};

const char* velodyneModelName(VelodyneModel m);
const char* returnModeName(ReturnMode m);

// The fixed fields of a data packet (no decoding of the returns).
struct DataPacketHeader {
  std::uint32_t timestampUs = 0;   // [µs] past the top of the hour, first firing of block 0
  std::uint8_t returnModeByte = 0;
  std::uint8_t productId = 0;
  ReturnMode returnMode = ReturnMode::Unknown;
  VelodyneModel declaredModel = VelodyneModel::Unknown;  // from the product id alone
  double meanBlockStepDeg = 0.0;  // mean azimuth step between successive firing blocks [°]
};

// Fails (Format) when the size is not 1206 or a block flag is not 0xFFEE.
Result<DataPacketHeader> readDataPacketHeader(const std::uint8_t* data, std::size_t size);

// Model from the header. The product id is not trusted alone: early VLP-16 firmware writes
// 0x21 (HDL-32E). A VLP-16 block holds two firings, so its blocks last 110.6 µs and step
// ~0.4° at 600 rpm, against 46.1 µs and ~0.16° for an HDL-32E. `previousTimestampUs`
// (the previous packet of the stream, if any) lets the block duration decide; otherwise a
// mean block step above 0.25° means VLP-16.
VelodyneModel detectModel(const DataPacketHeader& header,
                          std::optional<std::uint32_t> previousTimestampUs = std::nullopt);

// The returns of one packet, structure of arrays, in firing order.
struct VelodyneReturns {
  std::vector<Eigen::Vector3f> xyz;  // sensor frame [m]
  std::vector<float> intensity;      // calibrated reflectivity 0..255
  std::vector<float> azimuthDeg;     // interpolated firing azimuth [°] in [0, 360)
  std::vector<float> distance;       // corrected range [m]
  std::vector<float> timeOffset;     // [s] after the packet's first firing
  std::vector<std::uint16_t> laserId;
  std::vector<std::uint16_t> ring;   // rank by elevation, 0 = lowest
  std::vector<ReturnType> returnType;
  std::size_t size() const { return xyz.size(); }
  void reserve(std::size_t n);
  void clear();
};

// One revolution (or what the stream held of it).
struct VelodyneSweep {
  PointCloud cloud;  // positions, intensity, ring, time [s from startTime]
  std::vector<float> azimuthDeg;
  std::vector<float> distance;
  std::vector<ReturnType> returnType;
  std::vector<std::uint16_t> laserId;
  double startTime = 0.0;  // [s], time of the first point (same clock as the packet stamps)
  double endTime = 0.0;    // [s], time of the last point
  std::size_t packets = 0; // packets that contributed points
};

struct Vlp16DecoderConfig {
  // Empty: the built-in table of the detected model (VLP-16, HDL-32E, VLP-32C).
  std::optional<VelodyneCalibration> calibration;
  VelodyneModel model = VelodyneModel::Unknown;  // Unknown: detect per packet
  double cutAngleDeg = 0.0;  // a sweep ends when the firing azimuth crosses this [°]
  double minRange = 0.0;     // [m] returns closer are dropped (raw 0 is always "no return")
  double maxRange = 1000.0;  // [m] returns farther are dropped
  // Dual mode: when both reports of a firing are identical (same distance and reflectivity)
  // emit one point typed DualIdentical, as nebula does, instead of two coincident points.
  bool mergeIdenticalDual = true;
  Status validate() const;
};

// The façade: packets in (with their receive stamps), sweeps out.
class Vlp16Decoder {
 public:
  explicit Vlp16Decoder(Vlp16DecoderConfig config = {});

  // Decodes one packet on its own (no sweep state). Format error for a malformed packet,
  // Unsupported for an unknown product or a calibration that does not fit the model.
  Result<VelodyneReturns> decodePacket(const std::uint8_t* data, std::size_t size);

  // Decodes one packet stamped `stampSec` (time of its first firing) and returns the sweeps
  // it completed (usually none, sometimes one).
  Result<std::vector<VelodyneSweep>> addPacket(const std::uint8_t* data, std::size_t size,
                                               double stampSec);
  // The sweep in progress, if it holds points; resets the sweep state.
  std::optional<VelodyneSweep> finish();

  VelodyneModel model() const { return model_; }      // of the last packet decoded
  ReturnMode returnMode() const { return mode_; }

 private:
  Status prepare(const std::uint8_t* data, std::size_t size);
  void appendToSweep(const VelodyneReturns& r, double stampSec,
                     std::vector<VelodyneSweep>& done);

  Vlp16DecoderConfig config_;
  VelodyneCalibration calibration_;
  VelodyneModel model_ = VelodyneModel::Unknown;
  VelodyneModel calibratedFor_ = VelodyneModel::Unknown;
  ReturnMode mode_ = ReturnMode::Unknown;
  DataPacketHeader header_;
  std::optional<std::uint32_t> previousTimestampUs_;
  VelodyneSweep sweep_;
  bool sweepHasPacket_ = false;
  double previousAzimuth_ = -1.0;
  std::size_t expectedSweepPoints_ = 4096;  // [°] relative to the cut angle, -1 = none yet
};

}  // namespace traverse::sensors
