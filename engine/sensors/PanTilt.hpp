#pragma once
// The pan-tilt LiDAR-Lite scanner's serial line protocol (seed 001's Arduino, 9600 8N1;
// docs/acquisition.md, "Pan-tilt line protocol"): ASCII lines `<body>*<HH>\r\n`, HH the
// XOR of the body's bytes in two upper-case hex digits (as NMEA 0183), a body at most
// kPanTiltMaxLine bytes. Device to host:
//   P,<range cm>,<pan cdeg>,<tilt cdeg>,<strength>   a scan point
//   O,<distance cm>,<angle deg>                      an odometry packet (one decimal each)
//   S,<station>                                      a station's raster begins
//   E,<station>,<points>                             ... ends, `points` P lines sent in it
//   R,<text>                                         the banner after a (re)boot
//   H                                                alive: after 0.5 s without a line
// Host to device:  M,<modes> (S scan, O odometry, both, or - for none)  G (scan at the next
// stop). Bytes in, messages out: a line with a bad checksum, a malformed body or no end
// within kPanTiltMaxLine bytes is counted and skipped, never fatal. Pure and deterministic;
// one parser per stream, not thread-safe.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace traverse::sensors {

constexpr int kPanTiltBaud = 9600;
constexpr std::size_t kPanTiltMaxLine = 64;  // body bytes

struct PanTiltPoint {
  std::int32_t rangeCm = 0;   // [cm] 1 .. 4000 (LiDAR-Lite v3: 40 m; seed 001 keeps 2.5 cm .. 30 m)
  std::int32_t panCdeg = 0;   // [0.01 deg] -18000 .. 18000, positive to the left
  std::int32_t tiltCdeg = 0;  // [0.01 deg] -9000 .. 9000, positive up
  std::int32_t strength = 0;  // LiDAR-Lite signal strength 0 .. 255
};

struct PanTiltOdometry {
  std::int32_t distanceDcm = 0;  // [0.1 cm] the leg's length, -1e6 .. 1e6
  std::int32_t angleDdeg = 0;    // [0.1 deg] heading from the first leg's, -36000 .. 36000
  std::string text() const;      // "O,352.0,90.0": the body, as the simulator's packets
};

enum class PanTiltKind {
  Point,
  Odometry,
  StationStart,
  StationEnd,
  Ready,
  Heartbeat,
  Modes,
  Start
};

struct PanTiltMessage {
  PanTiltKind kind = PanTiltKind::Point;
  PanTiltPoint point;                     // Point
  PanTiltOdometry odometry;               // Odometry
  std::int32_t station = 0;               // StationStart, StationEnd
  std::int32_t points = 0;                // StationEnd
  bool scan = false, odometryOn = false;  // Modes
  std::string text;                       // Ready
};

// A body (no checksum, no line end) as a message; nullopt when it is none.
std::optional<PanTiltMessage> decodePanTiltBody(std::string_view body);

// The line (checksum and "\r\n" added) of each message.
std::string panTiltLine(std::string_view body);
std::string encodePanTilt(const PanTiltPoint& p);
std::string encodePanTilt(const PanTiltOdometry& o);
std::string panTiltStationStart(std::int32_t station);
std::string panTiltStationEnd(std::int32_t station, std::int32_t points);
std::string panTiltReady(std::string_view text);
std::string panTiltHeartbeat();
std::string panTiltModes(bool scan, bool odometry);
std::string panTiltStart();

class PanTiltParser {
 public:
  std::vector<PanTiltMessage> feed(const std::uint8_t* data, std::size_t size);
  std::size_t lines() const { return lines_; }           // good lines
  std::size_t badChecksums() const { return badSums_; }  // well-formed, checksum wrong
  std::size_t badLines() const { return badLines_; }     // no checksum, too long, malformed
  std::size_t bytes() const { return bytes_; }

 private:
  void endLine(std::vector<PanTiltMessage>& out);
  std::string line_;
  bool overlong_ = false;
  std::size_t lines_ = 0, badSums_ = 0, badLines_ = 0, bytes_ = 0;
};

}  // namespace traverse::sensors
