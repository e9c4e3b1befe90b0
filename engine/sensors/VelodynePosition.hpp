#pragma once
// Velodyne position packets (UDP port 8308, 512-byte payload; VLP-16 user manual ch. 9.4):
// bytes 198..201 timestamp [µs past the hour, little endian], byte 202 PPS status,
// bytes 206..277 the NMEA sentence from the GPS receiver ($GPRMC), zero-padded.
// Pure code; thread-safe (no state).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "core/Result.hpp"

namespace traverse::sensors {

constexpr std::size_t kVelodynePositionPacketSize = 512;

enum class PpsStatus : std::uint8_t { Absent = 0, Synchronizing = 1, Locked = 2, Error = 3 };
const char* ppsStatusName(PpsStatus s);

// A parsed $xxRMC sentence (recommended minimum GNSS data).
struct NmeaRmc {
  std::string sentence;        // as received, without line ending
  bool valid = false;          // status field 'A' (a fix), 'V' = warning
  bool checksumOk = false;     // the *hh checksum matched (false when absent)
  double utcSecondsOfDay = 0;  // hhmmss.ss [s]
  int day = 0, month = 0, year = 0;  // from ddmmyy (year 19xx/20xx: < 80 → 20xx)
  double latitudeDeg = 0;      // positive north
  double longitudeDeg = 0;     // positive east
  double speedKnots = 0;
  double courseDeg = 0;
};

// Fails (Format) when the sentence is not an RMC sentence with the mandatory fields.
Result<NmeaRmc> parseNmeaRmc(const std::string& sentence);

struct PositionPacket {
  std::uint32_t timestampUs = 0;  // [µs] past the hour
  PpsStatus pps = PpsStatus::Absent;
  std::string nmea;               // empty when the receiver sent none
  std::optional<NmeaRmc> rmc;     // when `nmea` is a parsable RMC sentence
};

// Fails (Format) when the payload is not 512 bytes.
Result<PositionPacket> decodePositionPacket(const std::uint8_t* data, std::size_t size);

}  // namespace traverse::sensors
