#pragma once
// A Slamtec RPLidar A1 on a pseudo-terminal (posix_openpt): a driver opens the slave side
// (the printed path, or `link`, a symlink kept pointing at it) as it would /dev/ttyUSB0.
// Answers STOP, RESET (a boot banner follows, as the A1 prints one), SCAN and FORCE_SCAN
// (5-byte nodes), EXPRESS_SCAN (legacy 84-byte capsules, working mode 0), GET_INFO, GET_HEALTH
// and GET_SAMPLERATE with the A1's descriptors (engine/sensors/Rplidar.hpp).
//
// The samples are the LaserScans of a recording (a simulated rover-2d session's
// /scan_horizontal, say), each scan sent as one clockwise revolution from 0 degrees (the
// beam at counter-clockwise angle a is the A1's clockwise angle -a), sample j of a scan due
// at its stamp + j * scan_time / beams on the host clock from the start. The line is paced
// at the baud rate (10 bits a byte): samples that fall due faster than the line carries them
// wait (the report's worst lateness says by how much). At the A1's 115200 baud that is
// 11,520 bytes/s: 2,304 nodes/s in SCAN mode, 4,388 samples/s as capsules; the simulated
// A1 (360 beams at 5.5 Hz = 1,980 samples/s) loads the line to 86 % with nodes, 45 % with
// capsules.
// Misbehaving: silent for a while (nothing sent, requests ignored: a stalled device), the
// pseudo-terminal closed for a while (unplugged; a new one is opened after it and `link`
// moved to it), random bytes after every Nth scan, every Nth node or capsule damaged (a
// check bit cleared, a checksum broken), a health status of 1 (warning, kept) or 2 (error,
// cleared by RESET). Runs on the calling thread until the recording ends (`duration`), or stop().
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "io/messages/Messages.hpp"
#include "sensors/Rplidar.hpp"

namespace traverse::devices {

// The samples of `scan` as the A1 sends them: clockwise degrees from 0 in increasing order,
// distance in mm (0: no return, outside [range_min, range_max] or not finite), quality 47 for
// a return (the A1's best), the start flag on the first.
std::vector<sensors::RplidarNode> rplidarSamplesOf(const msg::LaserScan& scan);

struct RplidarEmulatorSettings {
  std::string link;               // a symlink to the pty's slave (empty: none)
  int baud = 115200;              // the line's pace, 10 bits a byte
  double silentAt = -1.0;         // [s] into the scans; negative: never
  double silentFor = 0.0;         // [s]
  double closeAt = -1.0;          // [s] into the scans: the pty closed (negative: never)
  double closeFor = 0.0;          // [s] before a new pty is opened
  std::size_t garbageEvery = 0;   // 37 random bytes after every Nth scan (0: never)
  std::size_t badEvery = 0;       // every Nth node (check bit) or capsule (checksum) broken
  std::uint8_t healthStatus = 0;  // GET_HEALTH: 0 good, 1 warning, 2 error (RESET clears it)
  std::uint16_t healthError = 0;  // the error code sent with a status of 1 or 2
  double duration = 0.0;          // [s] of scans to send; 0: all
  std::function<bool()> stop;
  std::function<void(const std::string& tty)> ready;  // each time a pty is opened
  Status validate() const;
};

struct RplidarEmulatorReport {
  std::size_t scansSent = 0;  // revolutions sent whole (from their first sample, in one mode)
  std::size_t samplesSent = 0, capsulesSent = 0, bytesSent = 0;
  std::size_t damaged = 0;  // nodes or capsules sent broken
  std::size_t garbageBytes = 0, commands = 0, resets = 0, healthReplies = 0;
  std::size_t ptys = 0;          // pseudo-terminals opened (1 + one per close)
  std::size_t droppedBytes = 0;  // bytes no reader took (the host's buffer full)
  double seconds = 0.0;
  double worstLateness = 0.0;     // [s] a sample waited for the line, at most
  double samplesPerSecond = 0.0;  // of the recording (beams / scan_time)
  double samplesPerScan = 0.0;
};

Result<RplidarEmulatorReport> runRplidarEmulator(const std::vector<msg::LaserScan>& scans,
                                                 const RplidarEmulatorSettings& settings,
                                                 const Progress& progress = Progress::none());

}  // namespace traverse::devices
