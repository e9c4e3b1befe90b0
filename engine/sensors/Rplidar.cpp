#include "sensors/Rplidar.hpp"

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

RplidarParser::Output RplidarParser::feed(const std::uint8_t* data, std::size_t size) {
  Output out;
  for (std::size_t i = 0; i < size; ++i) {
    buffer_.push_back(data[i]);
    switch (state_) {
      case State::Descriptor:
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
          } else if (!multiple && length_ > 0 && length_ <= 256) {
            state_ = State::Single;
          } else {
            skipped_ += 7;  // a descriptor this parser does not follow (express, too long)
          }
        }
        break;
      case State::Single:
        if (buffer_.size() == length_) {
          out.responses.push_back({type_, buffer_});
          buffer_.clear();
          state_ = State::Descriptor;
        }
        break;
      case State::Nodes:
        // A new descriptor (after STOP + a request) would look like damaged nodes; the
        // stream of nodes ends only with a new parser (the driver resets it on STOP).
        if (buffer_.size() == 5) {
          if (!nodeValid(buffer_.data())) {
            ++badNodes_;
            buffer_.erase(buffer_.begin());  // slide by one byte to line up again
            break;
          }
          const RplidarNode n = decodeNode(buffer_.data());
          buffer_.clear();
          ++nodeCount_;
          if (n.start) {
            if (scanStarted_ && !scan_.empty()) out.scans.push_back(std::move(scan_));
            scan_.clear();
            scanStarted_ = true;
          }
          if (scanStarted_) scan_.push_back(n);
        }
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
