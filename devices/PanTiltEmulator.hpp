#pragma once
// Seed 001's pan-tilt LiDAR-Lite scanner (an Arduino Uno at 9600 8N1) on a pseudo-terminal
// (devices/Pty.hpp), speaking the line protocol of sensors/PanTilt.hpp.
//
// Its survey is a simulated static-pantilt session (PanTiltSession): each station's points
// become P lines spread evenly over the station's scan window, between S and E markers, and
// each odometry packet an O line at its time. On every new pty the Uno "boots": silent for
// `resetSeconds` (the bootloader after the DTR reset a real Uno does when a host opens the
// port, ~2 s), host bytes ignored, then the R banner; the survey's clock starts at the first
// banner. Modes start off: M,S / M,O / M,SO turn on the stations / the odometry packets; a
// station is scanned only when in scan mode and armed by a G (the device waits up to 1 s at a
// stop for it, then skips the station); an O packet outside odometry
// mode is not sent. An H line goes out after 0.5 s (wall) without a line.
//
// Pace: the line carries baud / 10 bytes/s (960 at 9600 baud) times `speed`; a line waits
// for the Uno's 64-byte transmit buffer, and the survey's clock waits with it (the sketch
// blocks in Serial.print), so a line-bound raster runs late: the report's `lag` says how
// much. `speed` > 1 runs the survey's clock and the line that many times faster (tests).
// Misbehaving: silent for a while (nothing sent, commands ignored, the survey going on),
// the pty closed for a while (a new one after it, `link` moved, the Uno booting again),
// 37 random bytes after every Nth line, every Nth line's checksum broken. Runs on the
// calling thread until the survey ends or stop().
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "sensors/PanTilt.hpp"

namespace traverse::devices {

// What a static-pantilt recording holds (engine/sim's /pantilt/points and /odometry_packets).
struct PanTiltSession {
  struct Station {
    std::int32_t index = 0;
    double start = 0.0, end = 0.0;  // [s] header stamp; record time (after the last point)
    PointCloud cloud;               // frame "pantilt": positions, intensity
  };
  std::vector<Station> stations;
  struct Packet {
    double time = 0.0;  // [s] record time
    sensors::PanTiltOdometry odometry;
  };
  std::vector<Packet> packets;
};

// The stations and odometry packets of `bag` (a static-pantilt recording: a PointCloud2
// topic `cloudTopic` and std_msgs/String "O,cm,deg" packets on `packetTopic`).
Result<PanTiltSession> loadPanTiltSession(const std::string& bag,
                                          const std::string& cloudTopic = "/pantilt/points",
                                          const std::string& packetTopic = "/odometry_packets");

// A scanner-frame point as the device measures it: range in cm, pan and tilt in 0.01 deg
// (rounded), strength the intensity rounded into 0..255; nullopt outside 1 cm .. 40 m.
std::optional<sensors::PanTiltPoint> panTiltPointOf(const Eigen::Vector3f& p, float intensity);
// ... and back: the point [m] in frame "pantilt".
Eigen::Vector3f panTiltPosition(const sensors::PanTiltPoint& p);

struct PanTiltEmulatorSettings {
  std::string link;  // a symlink to the pty's slave (empty: none)
  int baud = sensors::kPanTiltBaud;
  double speed = 1.0;            // survey clock and line pace multiplier (1: real time)
  double resetSeconds = 2.0;     // [s] wall, silent after each pty is opened (the Uno's boot)
  double silentAt = -1.0;        // [s] wall from the start; negative: never
  double silentFor = 0.0;        // [s]
  double closeAt = -1.0;         // [s] wall from the start: the pty closed (negative: never)
  double closeFor = 0.0;         // [s] before a new pty is opened
  std::size_t garbageEvery = 0;  // 37 random bytes after every Nth line (0: never)
  std::size_t badEvery = 0;      // every Nth line's checksum broken (0: never)
  double duration = 0.0;         // [s] of survey time to send; 0: all
  std::function<bool()> stop;
  std::function<void(const std::string& tty)> ready;  // each time a pty is opened
  Status validate() const;
};

struct PanTiltEmulatorReport {
  std::size_t stationsSent = 0, stationsSkipped = 0;  // whole S..E; not armed or in scan mode
  std::size_t pointsSent = 0, packetsSent = 0, packetsSkipped = 0;
  std::size_t linesSent = 0, heartbeats = 0, bytesSent = 0, droppedBytes = 0;
  std::size_t damaged = 0, garbageBytes = 0, commands = 0, ptys = 0, boots = 0;
  double seconds = 0.0;         // [s] wall
  double lag = 0.0;             // [s] of survey time the line held the device back, at the end
  double bytesPerSecond = 0.0;  // [bytes/s] sent over the wall time the line was open
};

Result<PanTiltEmulatorReport> runPanTiltEmulator(const PanTiltSession& session,
                                                 const PanTiltEmulatorSettings& settings,
                                                 const Progress& progress = Progress::none());

}  // namespace traverse::devices
