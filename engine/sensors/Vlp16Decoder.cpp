#include "sensors/Vlp16Decoder.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace traverse::sensors {
namespace {

constexpr std::size_t kBlocks = 12;
constexpr std::size_t kBlockSize = 100;
constexpr std::size_t kSlots = 32;  // returns per block
constexpr std::size_t kTimestampOffset = 1200;
constexpr double kDegToRad = M_PI / 180.0;

std::uint16_t le16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | p[1] << 8); }
std::uint32_t le32(const std::uint8_t* p) {
  return p[0] | p[1] << 8 | p[2] << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

// Firing timing of a model (user manuals): a block holds `firings` firings of `lasers`
// lasers; laser k of a firing fires `laserOffsetUs(k)` after the firing starts.
struct Timing {
  int lasers = 16;
  int firings = 2;
  double firingCycleUs = 55.296;
  double laserStepUs = 2.304;
  bool pairs = false;  // VLP-32C fires its lasers two at a time
  double laserOffsetUs(int k) const { return (pairs ? k / 2 : k) * laserStepUs; }
  double blockUs() const { return firings * firingCycleUs; }
};

Timing timingOf(VelodyneModel m) {
  switch (m) {
    case VelodyneModel::Hdl32e: return {32, 1, 46.080, 1.152, false};
    case VelodyneModel::Vlp32c: return {32, 1, 55.296, 2.304, true};
    default: return {16, 2, 55.296, 2.304, false};
  }
}

// Per-laser constants derived once from the calibration.
struct LaserTrig {
  float cosVert, sinVert, cosRot, sinRot;
};

// Unwrapped azimuth gap [0.01°] from block a to block b.
int azimuthGap(int a, int b) { return ((b - a) % 36000 + 36000) % 36000; }

struct RawReturn {
  std::uint16_t distance;
  std::uint8_t reflectivity;
};

RawReturn rawAt(const std::uint8_t* packet, std::size_t block, std::size_t slot) {
  const std::uint8_t* p = packet + block * kBlockSize + 4 + slot * 3;
  return {le16(p), p[2]};
}

}  // namespace

const char* velodyneModelName(VelodyneModel m) {
  switch (m) {
    case VelodyneModel::Vlp16: return "VLP-16";
    case VelodyneModel::Hdl32e: return "HDL-32E";
    case VelodyneModel::Vlp32c: return "VLP-32C";
    default: return "unknown";
  }
}

const char* returnModeName(ReturnMode m) {
  switch (m) {
    case ReturnMode::Strongest: return "strongest";
    case ReturnMode::Last: return "last";
    case ReturnMode::Dual: return "dual";
    default: return "unknown";
  }
}

void VelodyneReturns::reserve(std::size_t n) {
  xyz.reserve(n);
  intensity.reserve(n);
  azimuthDeg.reserve(n);
  distance.reserve(n);
  timeOffset.reserve(n);
  laserId.reserve(n);
  ring.reserve(n);
  returnType.reserve(n);
}

void VelodyneReturns::clear() {
  xyz.clear();
  intensity.clear();
  azimuthDeg.clear();
  distance.clear();
  timeOffset.clear();
  laserId.clear();
  ring.clear();
  returnType.clear();
}

Result<DataPacketHeader> readDataPacketHeader(const std::uint8_t* data, std::size_t size) {
  if (data == nullptr || size != kVelodyneDataPacketSize) {
    return Error::format("Velodyne data packet has " + std::to_string(size) +
                         " bytes instead of 1206");
  }
  DataPacketHeader h;
  int stepSum = 0;
  for (std::size_t b = 0; b < kBlocks; ++b) {
    const std::uint8_t* blk = data + b * kBlockSize;
    if (blk[0] != 0xFF || blk[1] != 0xEE) {
      return Error::format("Velodyne data packet block " + std::to_string(b) +
                           " does not start with the flag 0xFFEE");
    }
    if (le16(blk + 2) >= 36000) {
      return Error::format("Velodyne data packet block " + std::to_string(b) +
                           " has an azimuth above 359.99°");
    }
  }
  h.timestampUs = le32(data + kTimestampOffset);
  h.returnModeByte = data[1204];
  h.productId = data[1205];
  switch (h.returnModeByte) {
    case 0x37: h.returnMode = ReturnMode::Strongest; break;
    case 0x38: h.returnMode = ReturnMode::Last; break;
    case 0x39: h.returnMode = ReturnMode::Dual; break;
    default: h.returnMode = ReturnMode::Unknown; break;
  }
  switch (h.productId) {
    case 0x22: h.declaredModel = VelodyneModel::Vlp16; break;
    case 0x21: h.declaredModel = VelodyneModel::Hdl32e; break;
    case 0x28: h.declaredModel = VelodyneModel::Vlp32c; break;
    default: h.declaredModel = VelodyneModel::Unknown; break;
  }
  // Dual mode repeats each azimuth in a block pair; step over pairs then.
  const std::size_t stride = h.returnMode == ReturnMode::Dual ? 2 : 1;
  int steps = 0;
  for (std::size_t b = 0; b + stride < kBlocks; b += stride) {
    stepSum += azimuthGap(le16(data + b * kBlockSize + 2), le16(data + (b + stride) * kBlockSize + 2));
    ++steps;
  }
  h.meanBlockStepDeg = steps > 0 ? stepSum * 0.01 / steps : 0.0;
  return h;
}

VelodyneModel detectModel(const DataPacketHeader& h, std::optional<std::uint32_t> previousUs) {
  if (h.declaredModel != VelodyneModel::Hdl32e) return h.declaredModel;
  // 0x21: HDL-32E or an early VLP-16. Decide from the duration of a firing block.
  const double sequences = h.returnMode == ReturnMode::Dual ? 6.0 : 12.0;
  if (previousUs && h.timestampUs > *previousUs && h.timestampUs - *previousUs < 10000) {
    const double blockUs = (h.timestampUs - *previousUs) / sequences;
    return blockUs > 78.0 ? VelodyneModel::Vlp16 : VelodyneModel::Hdl32e;
  }
  return h.meanBlockStepDeg > 0.25 ? VelodyneModel::Vlp16 : VelodyneModel::Hdl32e;
}

Status Vlp16DecoderConfig::validate() const {
  if (!(cutAngleDeg >= 0.0 && cutAngleDeg < 360.0)) {
    return Error::invalid("the sweep cut angle must be in [0, 360) degrees");
  }
  if (!(minRange >= 0.0 && maxRange > minRange)) {
    return Error::invalid("the range limits must satisfy 0 <= min < max");
  }
  if (calibration) TRAVERSE_TRY(calibration->validate());
  return {};
}

Vlp16Decoder::Vlp16Decoder(Vlp16DecoderConfig config) : config_(std::move(config)) {
  if (Status s = config_.validate(); !s) throw PreconditionError(s.error().message);
}

Status Vlp16Decoder::prepare(const std::uint8_t* data, std::size_t size) {
  auto header = readDataPacketHeader(data, size);
  if (!header) return header.error();
  header_ = *header;
  if (header_.returnMode == ReturnMode::Unknown) {
    return Error::unsupported("Velodyne return mode byte 0x" +
                              std::to_string(header_.returnModeByte) + " is unknown");
  }
  const VelodyneModel m = config_.model != VelodyneModel::Unknown
                              ? config_.model
                              : detectModel(header_, previousTimestampUs_);
  previousTimestampUs_ = header_.timestampUs;
  if (m == VelodyneModel::Unknown) {
    return Error::unsupported("Velodyne product id " + std::to_string(header_.productId) +
                              " is not a VLP-16, HDL-32E or VLP-32C");
  }
  model_ = m;
  mode_ = header_.returnMode;
  if (calibratedFor_ != m) {
    if (config_.calibration) {
      calibration_ = *config_.calibration;
    } else {
      calibration_ = m == VelodyneModel::Vlp16    ? VelodyneCalibration::vlp16()
                     : m == VelodyneModel::Hdl32e ? VelodyneCalibration::hdl32e()
                                                  : VelodyneCalibration::vlp32c();
    }
    calibratedFor_ = m;
  }
  const auto needed = static_cast<std::size_t>(timingOf(m).lasers);
  if (calibration_.laserCount() != needed) {
    return Error::unsupported(std::string("the calibration has ") +
                              std::to_string(calibration_.laserCount()) + " lasers but a " +
                              velodyneModelName(m) + " has " + std::to_string(needed));
  }
  return {};
}

namespace {

// Appends one return, converted as the ROS velodyne driver documents (rawdata.cc).
void pushReturn(VelodyneReturns& out, const LaserCorrection& c, const LaserTrig& t,
                double resolution, RawReturn raw, double azimuthCentiDeg, double timeUs,
                ReturnType type) {
  const float distance = static_cast<float>(raw.distance * resolution + c.distCorrection);
  const float az = static_cast<float>(azimuthCentiDeg * 0.01 * kDegToRad);
  const float sinAz = std::sin(az), cosAz = std::cos(az);
  // rot angle = azimuth - rot_correction
  const float cosRot = cosAz * t.cosRot + sinAz * t.sinRot;
  const float sinRot = sinAz * t.cosRot - cosAz * t.sinRot;
  const auto h = static_cast<float>(c.horizOffsetCorrection);
  const auto v = static_cast<float>(c.vertOffsetCorrection);
  float distX = distance, distY = distance;
  if (c.twoPointCorrection) {
    const float xy = distance * t.cosVert - v * t.sinVert;
    const float xx = std::abs(xy * sinRot - h * cosRot);
    const float yy = std::abs(xy * cosRot + h * sinRot);
    const auto dc = static_cast<float>(c.distCorrection);
    const auto dcx = static_cast<float>(c.distCorrectionX);
    const auto dcy = static_cast<float>(c.distCorrectionY);
    distX += (dc - dcx) * (xx - 2.4f) / (25.04f - 2.4f) + dcx - dc;
    distY += (dc - dcy) * (yy - 1.93f) / (25.04f - 1.93f) + dcy - dc;
  }
  const float xyX = distX * t.cosVert - v * t.sinVert;
  const float xyY = distY * t.cosVert - v * t.sinVert;
  // Driver frame (x right, y forward) turned into x forward, y left.
  const float right = xyX * sinRot - h * cosRot;
  const float forward = xyY * cosRot + h * sinRot;
  const float up = distY * t.sinVert + v * t.cosVert;
  float intensity = raw.reflectivity;
  if (c.focalSlope != 0.0) {
    const double focal = 1.0 - c.focalDistance / 13100.0;
    const double rel = 1.0 - raw.distance / 65535.0;
    intensity += static_cast<float>(c.focalSlope * std::abs(256.0 * focal * focal -
                                                            256.0 * rel * rel));
  }
  intensity = std::min(std::max(intensity, static_cast<float>(c.minIntensity)),
                       static_cast<float>(c.maxIntensity));
  out.xyz.emplace_back(forward, -right, up);
  out.intensity.push_back(intensity);
  double azDeg = std::fmod(azimuthCentiDeg * 0.01, 360.0);
  out.azimuthDeg.push_back(static_cast<float>(azDeg < 0 ? azDeg + 360.0 : azDeg));
  out.distance.push_back(distance);
  out.timeOffset.push_back(static_cast<float>(timeUs * 1e-6));
  out.laserId.push_back(static_cast<std::uint16_t>(c.laserId));
  out.ring.push_back(static_cast<std::uint16_t>(c.ring));
  out.returnType.push_back(type);
}

// The two reports of a dual-mode firing: `last` (even block) and `other` (odd block).
std::pair<ReturnType, ReturnType> dualTypes(RawReturn last, RawReturn other) {
  if (last.reflectivity > other.reflectivity) {
    return {ReturnType::DualLastStrongest, ReturnType::DualFirstWeak};
  }
  return {ReturnType::DualLastWeak, ReturnType::DualFirstStrongest};
}

}  // namespace

Result<VelodyneReturns> Vlp16Decoder::decodePacket(const std::uint8_t* data, std::size_t size) {
  TRAVERSE_TRY(prepare(data, size));
  const Timing tm = timingOf(model_);
  const bool dual = mode_ == ReturnMode::Dual;
  const std::size_t stride = dual ? 2 : 1;
  std::vector<LaserTrig> trig(calibration_.laserCount());
  for (std::size_t i = 0; i < trig.size(); ++i) {
    const auto& c = calibration_.lasers[i];
    trig[i] = {static_cast<float>(std::cos(c.vertCorrection)),
               static_cast<float>(std::sin(c.vertCorrection)),
               static_cast<float>(std::cos(c.rotCorrection)),
               static_cast<float>(std::sin(c.rotCorrection))};
  }
  const double minR = config_.minRange, maxR = config_.maxRange;
  const double res = calibration_.distanceResolution;
  VelodyneReturns out;
  out.reserve(kBlocks * kSlots);
  int lastGap = 0;
  for (std::size_t b = 0; b < kBlocks; b += stride) {
    const int az = le16(data + b * kBlockSize + 2);
    // Gap to the next firing sequence; the last one reuses the previous gap. A gap above
    // 5° means lost data or a stopped rotor: no interpolation rather than a wild one.
    int gap = b + stride < kBlocks ? azimuthGap(az, le16(data + (b + stride) * kBlockSize + 2))
                                   : lastGap;
    if (gap > 500) gap = 0;
    lastGap = gap;
    const double seqUs = static_cast<double>(b / stride) * tm.blockUs();
    for (std::size_t s = 0; s < kSlots; ++s) {
      const int firing = static_cast<int>(s) / tm.lasers;
      const int laser = static_cast<int>(s) % tm.lasers;
      const double inBlockUs = firing * tm.firingCycleUs + tm.laserOffsetUs(laser);
      const double azimuth = az + gap * inBlockUs / tm.blockUs();
      const auto& corr = calibration_.lasers[static_cast<std::size_t>(laser)];
      const auto& tr = trig[static_cast<std::size_t>(laser)];
      auto keep = [&](RawReturn r) {
        if (r.distance == 0) return false;
        const double d = r.distance * res + corr.distCorrection;
        return d >= minR && d <= maxR;
      };
      const RawReturn first = rawAt(data, b, s);
      if (!dual) {
        const ReturnType t =
            mode_ == ReturnMode::Last ? ReturnType::Last : ReturnType::Strongest;
        if (keep(first)) pushReturn(out, corr, tr, res, first, azimuth, seqUs + inBlockUs, t);
        continue;
      }
      const RawReturn second = rawAt(data, b + 1, s);
      const bool same = first.distance == second.distance &&
                        first.reflectivity == second.reflectivity;
      if (same && config_.mergeIdenticalDual) {
        if (keep(first)) {
          pushReturn(out, corr, tr, res, first, azimuth, seqUs + inBlockUs,
                     ReturnType::DualIdentical);
        }
        continue;
      }
      // One report empty: the firing saw a single echo, which is both last and strongest.
      const bool single = first.distance == 0 || second.distance == 0;
      const auto types = same || single
                             ? std::make_pair(ReturnType::DualIdentical, ReturnType::DualIdentical)
                             : dualTypes(first, second);
      if (keep(first)) pushReturn(out, corr, tr, res, first, azimuth, seqUs + inBlockUs, types.first);
      if (keep(second)) {
        pushReturn(out, corr, tr, res, second, azimuth, seqUs + inBlockUs, types.second);
      }
    }
  }
  return out;
}

Result<std::vector<VelodyneSweep>> Vlp16Decoder::addPacket(const std::uint8_t* data,
                                                           std::size_t size, double stampSec) {
  auto returns = decodePacket(data, size);
  if (!returns) return returns.error();
  std::vector<VelodyneSweep> done;
  appendToSweep(*returns, stampSec, done);
  return done;
}

void Vlp16Decoder::appendToSweep(const VelodyneReturns& r, double stampSec,
                                 std::vector<VelodyneSweep>& done) {
  sweepHasPacket_ = false;
  for (std::size_t i = 0; i < r.size(); ++i) {
    double rel = r.azimuthDeg[i] - config_.cutAngleDeg;
    if (rel < 0) rel += 360.0;
    // Azimuth grows along the stream; a drop of more than half a turn is the wrap.
    if (previousAzimuth_ >= 0 && previousAzimuth_ - rel > 180.0 && !sweep_.cloud.empty()) {
      if (auto s = finish()) done.push_back(std::move(*s));
    }
    previousAzimuth_ = rel;
    const double t = stampSec + r.timeOffset[i];
    if (sweep_.cloud.empty()) {
      sweep_.startTime = t;
      sweep_.cloud.setFields(kIntensity | kRing | kTime);
      // Sweeps of a stream have similar sizes: one allocation instead of ~15 regrowths.
      const std::size_t expect = expectedSweepPoints_ + expectedSweepPoints_ / 8;
      sweep_.cloud.reserve(expect);
      sweep_.azimuthDeg.reserve(expect);
      sweep_.distance.reserve(expect);
      sweep_.returnType.reserve(expect);
      sweep_.laserId.reserve(expect);
    }
    if (!sweepHasPacket_) {
      ++sweep_.packets;
      sweepHasPacket_ = true;
    }
    sweep_.endTime = t;
    sweep_.cloud.positions.push_back(r.xyz[i]);
    sweep_.cloud.intensity.push_back(r.intensity[i]);
    sweep_.cloud.ring.push_back(r.ring[i]);
    sweep_.cloud.time.push_back(static_cast<float>(t - sweep_.startTime));
    sweep_.azimuthDeg.push_back(r.azimuthDeg[i]);
    sweep_.distance.push_back(r.distance[i]);
    sweep_.returnType.push_back(r.returnType[i]);
    sweep_.laserId.push_back(r.laserId[i]);
  }
}

std::optional<VelodyneSweep> Vlp16Decoder::finish() {
  sweepHasPacket_ = false;
  if (sweep_.cloud.empty()) return std::nullopt;
  expectedSweepPoints_ = std::max(expectedSweepPoints_, sweep_.cloud.size());
  VelodyneSweep s = std::move(sweep_);
  sweep_ = VelodyneSweep{};
  return s;
}

}  // namespace traverse::sensors
