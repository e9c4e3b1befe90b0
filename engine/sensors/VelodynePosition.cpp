#include "sensors/VelodynePosition.hpp"

#include <cstdio>
#include <cstdlib>
#include <vector>

namespace traverse::sensors {
namespace {

std::vector<std::string> splitFields(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == ',') {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

bool toDouble(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// "ddmm.mmmm" (or "dddmm.mmmm") to degrees.
bool degreesMinutes(const std::string& s, double& deg) {
  double v = 0;
  if (!toDouble(s, v) || v < 0) return false;
  const double d = static_cast<int>(v / 100.0);
  deg = d + (v - d * 100.0) / 60.0;
  return true;
}

}  // namespace

const char* ppsStatusName(PpsStatus s) {
  switch (s) {
    case PpsStatus::Absent: return "absent";
    case PpsStatus::Synchronizing: return "synchronizing";
    case PpsStatus::Locked: return "locked";
    default: return "error";
  }
}

Result<NmeaRmc> parseNmeaRmc(const std::string& sentence) {
  NmeaRmc r;
  r.sentence = sentence;
  while (!r.sentence.empty() && (r.sentence.back() == '\r' || r.sentence.back() == '\n')) {
    r.sentence.pop_back();
  }
  std::string body = r.sentence;
  if (body.size() < 7 || body[0] != '$' || body.compare(3, 3, "RMC") != 0) {
    return Error::format("NMEA sentence is not an RMC sentence");
  }
  const auto star = body.find('*');
  if (star != std::string::npos) {
    unsigned sum = 0;
    for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(body[i]);
    const unsigned given = static_cast<unsigned>(std::strtoul(body.substr(star + 1, 2).c_str(), nullptr, 16));
    r.checksumOk = star + 3 <= body.size() && sum == given;
    body = body.substr(0, star);
  }
  const auto f = splitFields(body);
  if (f.size() < 10) return Error::format("NMEA RMC sentence has fewer than 10 fields");
  double hms = 0;
  if (!toDouble(f[1], hms)) return Error::format("NMEA RMC sentence has no UTC time");
  const int hh = static_cast<int>(hms / 10000), mm = static_cast<int>(hms / 100) % 100;
  r.utcSecondsOfDay = hh * 3600 + mm * 60 + (hms - hh * 10000 - mm * 100);
  r.valid = f[2] == "A";
  if (!degreesMinutes(f[3], r.latitudeDeg) || !degreesMinutes(f[5], r.longitudeDeg)) {
    if (r.valid) return Error::format("NMEA RMC sentence has no position despite status A");
  }
  if (f[4] == "S") r.latitudeDeg = -r.latitudeDeg;
  if (f[6] == "W") r.longitudeDeg = -r.longitudeDeg;
  toDouble(f[7], r.speedKnots);
  toDouble(f[8], r.courseDeg);
  if (f[9].size() == 6) {
    const int dmy = std::atoi(f[9].c_str());
    r.day = dmy / 10000;
    r.month = dmy / 100 % 100;
    const int yy = dmy % 100;
    r.year = yy < 80 ? 2000 + yy : 1900 + yy;
  }
  return r;
}

Result<PositionPacket> decodePositionPacket(const std::uint8_t* data, std::size_t size) {
  if (data == nullptr || size != kVelodynePositionPacketSize) {
    return Error::format("Velodyne position packet has " + std::to_string(size) +
                         " bytes instead of 512");
  }
  PositionPacket p;
  const std::uint8_t* t = data + 198;
  p.timestampUs = t[0] | t[1] << 8 | t[2] << 16 | static_cast<std::uint32_t>(t[3]) << 24;
  p.pps = data[202] <= 3 ? static_cast<PpsStatus>(data[202]) : PpsStatus::Error;
  for (std::size_t i = 206; i < 206 + 72 && data[i] != 0; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\r' || c == '\n') break;
    if (c < 32 || c > 126) break;  // not text: the receiver sent no sentence
    p.nmea.push_back(c);
  }
  if (!p.nmea.empty() && p.nmea[0] != '$') p.nmea.clear();
  if (!p.nmea.empty()) {
    auto rmc = parseNmeaRmc(p.nmea);
    if (rmc) p.rmc = std::move(*rmc);
  }
  return p;
}

}  // namespace traverse::sensors
