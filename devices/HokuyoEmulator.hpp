#pragma once
// A Hokuyo UTM-30LX on 127.0.0.1: a one-client TCP SCIP 2.0 server (the sensor's port is
// 10940) answering SCIP2.0, VV, PP, II, BM, QT, RS, RB, TM0/TM1/TM2, GD and MD/ME (3-character
// distances, 64-character lines, checksums) with the scans of a recording: the LaserScan
// messages of a bag (a simulated hokuyo-3 session's /scan_front, say), paced at their stamps.
// Ranges are sent in mm; no return (inf, NaN, outside the scan's range) as error code 1.
// The sensor's 24-bit ms clock starts at `clockStartMs` and runs with the host's steady clock.
// Misbehaving: silent for a while (no scans, the connection kept), the link closed for a
// while (unplugged: the client is hung up on), a bad checksum on every Nth scan. Runs on the calling thread until the recording ends (`duration`), or stop().
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "devices/Udp.hpp"
#include "io/messages/Messages.hpp"

namespace traverse::devices {

// Every sensor_msgs/LaserScan of `topic` (empty: the bag's only LaserScan topic).
Result<std::vector<msg::LaserScan>> loadLaserScans(const std::string& bag, const std::string& topic);

// SCIP distance [mm] of a LaserScan range [m]; 1 (an error code) for no return.
std::uint32_t scipRange(float range, float rangeMin, float rangeMax);

struct HokuyoEmulatorSettings {
  Endpoint at{"127.0.0.1", 10940};  // port 0: ephemeral (see the `ready` callback)
  double silentAt = -1.0;           // [s] into the scans; negative: never
  double silentFor = 0.0;           // [s]
  double closeAt = -1.0;            // [s] into the scans: close the link (negative: never)
  double closeFor = 0.0;            // [s] during which a client is hung up on at once
  std::size_t badChecksumEvery = 0; // every Nth scan sent with a broken checksum (0: never)
  double duration = 0.0;            // [s] of scans to send; 0: all (with repeat: until stop)
  // Play the scans again from the first when they end, one scan period after the last, the
  // sensor's clock running on (the walk starts over; the link stays up).
  bool repeat = false;
  std::uint32_t clockStartMs = 5000000;
  std::function<bool()> stop;
  std::function<void(std::uint16_t port)> ready;  // called once listening
  Status validate() const;
};

struct HokuyoEmulatorReport {
  std::size_t scansSent = 0, badChecksums = 0, silenced = 0, clients = 0, commands = 0;
  std::size_t refused = 0;  // clients hung up on while the link was closed
  double seconds = 0.0;
};

Result<HokuyoEmulatorReport> runHokuyoEmulator(const std::vector<msg::LaserScan>& scans,
                                               const HokuyoEmulatorSettings& settings,
                                               const Progress& progress = Progress::none());

}  // namespace traverse::devices
