#include "sensors/Rplidar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace traverse::sensors {
namespace {

constexpr std::uint8_t kSync = 0xA5, kSync2 = 0x5A;

bool nodeValid(const std::uint8_t* p) {
  const bool s = (p[0] & 1) != 0, notS = (p[0] & 2) != 0;
  return s != notS && (p[1] & 1) != 0;
}

RplidarNode decodeNode(const std::uint8_t* p) {
  RplidarNode n;
  n.start = (p[0] & 1) != 0;
  n.quality = static_cast<std::uint8_t>(p[0] >> 2);
  const unsigned angle = (p[1] >> 1) | (static_cast<unsigned>(p[2]) << 7);
  n.angleDeg = angle / 64.0;
  n.distanceMm = (p[3] | p[4] << 8) / 4.0;
  return n;
}

}  // namespace

std::vector<std::uint8_t> rplidarRequest(RplidarCommand command,
                                         const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out{kSync, static_cast<std::uint8_t>(command)};
  if (payload.empty()) return out;
  out.push_back(static_cast<std::uint8_t>(payload.size()));
  out.insert(out.end(), payload.begin(), payload.end());
  std::uint8_t sum = 0;
  for (auto b : out) sum ^= b;
  out.push_back(sum);
  return out;
}

std::vector<std::uint8_t> rplidarDescriptor(std::uint32_t length, bool multiple, RplidarType type) {
  const std::uint32_t word = (length & 0x3FFFFFFFu) | (multiple ? 1u << 30 : 0u);
  return {kSync, kSync2, static_cast<std::uint8_t>(word), static_cast<std::uint8_t>(word >> 8),
          static_cast<std::uint8_t>(word >> 16), static_cast<std::uint8_t>(word >> 24),
          static_cast<std::uint8_t>(type)};
}

void encodeRplidarNode(const RplidarNode& n, std::uint8_t out[5]) {
  const auto angle = static_cast<unsigned>(std::lround(n.angleDeg * 64.0)) % (360u * 64u);
  const auto dist = static_cast<unsigned>(std::min(65535L, std::lround(n.distanceMm * 4.0)));
  out[0] = static_cast<std::uint8_t>((n.quality & 0x3F) << 2 | (n.start ? 1 : 2));
  out[1] = static_cast<std::uint8_t>((angle & 0x7F) << 1 | 1);
  out[2] = static_cast<std::uint8_t>(angle >> 7);
  out[3] = static_cast<std::uint8_t>(dist);
  out[4] = static_cast<std::uint8_t>(dist >> 8);
}

std::uint16_t rplidarAngleQ6(double angleDeg) {
  long q = std::lround(angleDeg * 64.0) % (360L * 64L);
  if (q < 0) q += 360L * 64L;
  return static_cast<std::uint16_t>(q);
}

void encodeRplidarCapsule(const RplidarCapsule& c, std::uint8_t out[kRplidarCapsuleSize]) {
  const unsigned angle = (c.startAngleQ6 & 0x7FFFu) | (c.start ? 0x8000u : 0u);
  out[2] = static_cast<std::uint8_t>(angle);
  out[3] = static_cast<std::uint8_t>(angle >> 8);
  for (std::size_t cabin = 0; cabin < 16; ++cabin) {
    std::uint8_t* p = out + 4 + 5 * cabin;
    unsigned nibbles = 0;
    for (std::size_t j = 0; j < 2; ++j) {
      const std::size_t k = 2 * cabin + j;
      const unsigned d = std::min<unsigned>(c.distanceMm[k], 0x7FFF);
      const unsigned dq = static_cast<unsigned>(c.compensationQ3[k]) & 0x1F;  // 5-bit two's complement
      const unsigned word = d << 1 | dq >> 4;
      p[2 * j] = static_cast<std::uint8_t>(word);
      p[2 * j + 1] = static_cast<std::uint8_t>(word >> 8);
      nibbles |= (dq & 0xF) << (4 * j);
    }
    p[4] = static_cast<std::uint8_t>(nibbles);
  }
  std::uint8_t sum = 0;
  for (std::size_t i = 2; i < kRplidarCapsuleSize; ++i) sum ^= out[i];
  out[0] = static_cast<std::uint8_t>(0xA0 | (sum & 0xF));
  out[1] = static_cast<std::uint8_t>(0x50 | (sum >> 4));
}

std::optional<RplidarCapsule> decodeRplidarCapsule(const std::uint8_t* p) {
  if ((p[0] >> 4) != 0xA || (p[1] >> 4) != 0x5) return std::nullopt;
  std::uint8_t sum = 0;
  for (std::size_t i = 2; i < kRplidarCapsuleSize; ++i) sum ^= p[i];
  if (sum != ((p[0] & 0xF) | (p[1] & 0xF) << 4)) return std::nullopt;
  RplidarCapsule c;
  const unsigned angle = p[2] | p[3] << 8;
  c.start = (angle & 0x8000u) != 0;
  c.startAngleQ6 = static_cast<std::uint16_t>(angle & 0x7FFFu);
  for (std::size_t cabin = 0; cabin < 16; ++cabin) {
    const std::uint8_t* q = p + 4 + 5 * cabin;
    for (std::size_t j = 0; j < 2; ++j) {
      const unsigned word = q[2 * j] | q[2 * j + 1] << 8;
      const unsigned dq = ((word & 1u) << 4) | ((q[4] >> (4 * j)) & 0xFu);
      c.distanceMm[2 * cabin + j] = static_cast<std::uint16_t>(word >> 1);
      c.compensationQ3[2 * cabin + j] = static_cast<std::int8_t>(dq >= 16 ? int(dq) - 32 : int(dq));
    }
  }
  return c;
}

std::array<RplidarNode, 32> rplidarCapsuleSamples(const RplidarCapsule& c, std::uint16_t nextStartQ6) {
  // AngleDiff: the clockwise step to the next capsule's start, +360 degrees across the wrap.
  int diffQ6 = int(nextStartQ6) - int(c.startAngleQ6);
  if (diffQ6 < 0) diffQ6 += 360 * 64;
  std::array<RplidarNode, 32> out{};
  for (std::size_t k = 0; k < 32; ++k) {
    double a = c.startAngleQ6 / 64.0 + diffQ6 / 64.0 * static_cast<double>(k) / 32.0 -
               c.compensationQ3[k] / 8.0;
    a = std::fmod(a, 360.0);
    if (a < 0) a += 360.0;
    out[k].angleDeg = a;
    out[k].distanceMm = c.distanceMm[k];
  }
  return out;
}

RplidarCapsule rplidarCapsuleFor(const RplidarNode* samples, double nextStartDeg, bool start) {
  RplidarCapsule c;
  c.start = start;
  c.startAngleQ6 = rplidarAngleQ6(samples[0].angleDeg);
  int diffQ6 = int(rplidarAngleQ6(nextStartDeg)) - int(c.startAngleQ6);
  if (diffQ6 < 0) diffQ6 += 360 * 64;
  for (std::size_t k = 0; k < 32; ++k) {
    const double interpolated = c.startAngleQ6 / 64.0 + diffQ6 / 64.0 * static_cast<double>(k) / 32.0;
    double d = std::fmod(interpolated - samples[k].angleDeg, 360.0);  // dθ, wrapped to ±180
    if (d > 180) d -= 360;
    if (d < -180) d += 360;
    c.compensationQ3[k] = static_cast<std::int8_t>(std::clamp(std::lround(d * 8.0), -16L, 15L));
    c.distanceMm[k] = static_cast<std::uint16_t>(
        std::clamp(std::lround(samples[k].distanceMm), 0L, 0x7FFFL));
  }
  return c;
}

void RplidarParser::descriptorByte() {
  if (buffer_.size() == 1 && buffer_[0] != kSync) {
    ++skipped_;
    buffer_.clear();
  } else if (buffer_.size() == 2 && buffer_[1] != kSync2) {
    ++skipped_;
    buffer_.erase(buffer_.begin());
    if (buffer_[0] != kSync) {
      ++skipped_;
      buffer_.clear();
    }
  } else if (buffer_.size() == 7) {
    const std::uint32_t word = buffer_[2] | buffer_[3] << 8 | buffer_[4] << 16 |
                               static_cast<std::uint32_t>(buffer_[5]) << 24;
    length_ = word & 0x3FFFFFFFu;
    const bool multiple = (word >> 30) != 0;
    type_ = static_cast<RplidarType>(buffer_[6]);
    buffer_.clear();
    if (multiple && type_ == RplidarType::ScanNode && length_ == 5) {
      state_ = State::Nodes;
    } else if (multiple && type_ == RplidarType::ExpressCapsule && length_ == kRplidarCapsuleSize) {
      state_ = State::Capsules;
      pending_.reset();
      expressRestart_ = false;
      lastAngle_ = -1.0;
    } else if (!multiple && length_ > 0 && length_ <= 256) {
      state_ = State::Single;
    } else {
      skipped_ += 7;  // a descriptor this parser does not follow (ultra/dense capsules, too long)
    }
  }
}

void RplidarParser::addSample(const RplidarNode& n, Output& out) {
  if (n.start) {
    if (scanStarted_ && !scan_.empty()) out.scans.push_back(std::move(scan_));
    scan_.clear();
    scanStarted_ = true;
  }
  if (scanStarted_) scan_.push_back(n);
}

void RplidarParser::nodeBytes(Output& out) {
  // A new descriptor (after STOP + a request) would look like damaged nodes; the stream of
  // nodes ends only with a new parser (the driver resets it on STOP).
  if (buffer_.size() < 5) return;
  if (!nodeValid(buffer_.data())) {
    ++badNodes_;
    buffer_.erase(buffer_.begin());  // slide by one byte to line up again
    return;
  }
  const RplidarNode n = decodeNode(buffer_.data());
  buffer_.clear();
  ++nodeCount_;
  addSample(n, out);
}

void RplidarParser::capsuleBytes(Output& out) {
  // Sync nibbles first, so a lost byte costs a slide of a few bytes, not a capsule.
  if (buffer_.size() == 1 && (buffer_[0] >> 4) != 0xA) {
    ++skipped_;
    buffer_.clear();
    return;
  }
  if (buffer_.size() == 2 && (buffer_[1] >> 4) != 0x5) {
    ++skipped_;
    buffer_.erase(buffer_.begin());
    if ((buffer_[0] >> 4) != 0xA) {
      ++skipped_;
      buffer_.clear();
    }
    return;
  }
  if (buffer_.size() < kRplidarCapsuleSize) return;
  auto capsule = decodeRplidarCapsule(buffer_.data());
  buffer_.clear();
  if (!capsule) {
    ++badCapsules_;
    pending_.reset();  // its successor's start angle is lost with the bad capsule
    return;
  }
  ++capsuleCount_;
  if (capsule->start) {  // a (re)start: analysis begins again with this capsule
    pending_.reset();
    expressRestart_ = true;
    lastAngle_ = -1.0;
  }
  if (pending_) {
    const auto samples = rplidarCapsuleSamples(*pending_, capsule->startAngleQ6);
    for (auto n : samples) {
      n.start = expressRestart_ || (lastAngle_ >= 0 && n.angleDeg < lastAngle_);
      expressRestart_ = false;
      lastAngle_ = n.angleDeg;
      ++nodeCount_;
      addSample(n, out);
    }
  }
  pending_ = *capsule;
}

RplidarParser::Output RplidarParser::feed(const std::uint8_t* data, std::size_t size) {
  Output out;
  for (std::size_t i = 0; i < size; ++i) {
    buffer_.push_back(data[i]);
    switch (state_) {
      case State::Descriptor:
        descriptorByte();
        break;
      case State::Single:
        if (buffer_.size() == length_) {
          out.responses.push_back({type_, buffer_});
          buffer_.clear();
          state_ = State::Descriptor;
        }
        break;
      case State::Nodes:
        nodeBytes(out);
        break;
      case State::Capsules:
        capsuleBytes(out);
        break;
    }
  }
  return out;
}

Result<RplidarInfo> decodeRplidarInfo(const RplidarResponse& r) {
  if (r.type != RplidarType::Info || r.payload.size() != 20) {
    return Error::format("GET_INFO: expected 20 bytes of type 0x04");
  }
  RplidarInfo info;
  info.model = r.payload[0];
  info.firmwareMinor = r.payload[1];
  info.firmwareMajor = r.payload[2];
  info.hardware = r.payload[3];
  for (std::size_t i = 4; i < 20; ++i) {
    char hex[3];
    std::snprintf(hex, sizeof hex, "%02X", r.payload[i]);
    info.serial += hex;
  }
  return info;
}

Result<RplidarHealth> decodeRplidarHealth(const RplidarResponse& r) {
  if (r.type != RplidarType::Health || r.payload.size() != 3) {
    return Error::format("GET_HEALTH: expected 3 bytes of type 0x06");
  }
  RplidarHealth h;
  h.status = r.payload[0];
  h.errorCode = static_cast<std::uint16_t>(r.payload[1] | r.payload[2] << 8);
  if (h.status > 2) return Error::format("GET_HEALTH: status " + std::to_string(h.status) + " is not 0, 1 or 2");
  return h;
}

Result<RplidarSampleRate> decodeRplidarSampleRate(const RplidarResponse& r) {
  if (r.type != RplidarType::SampleRate || r.payload.size() != 4) {
    return Error::format("GET_SAMPLERATE: expected 4 bytes of type 0x15");
  }
  return RplidarSampleRate{static_cast<std::uint16_t>(r.payload[0] | r.payload[1] << 8),
                           static_cast<std::uint16_t>(r.payload[2] | r.payload[3] << 8)};
}

}  // namespace traverse::sensors
