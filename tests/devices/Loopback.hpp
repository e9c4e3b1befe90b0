#pragma once
// Runs a VLP-16 emulator and the recorder against each other over 127.0.0.1 in one test
// process: the recorder binds ephemeral ports, the emulator sends to them from a thread,
// and the recording stops 1.5 s after the emulator's last packet.
#include <functional>
#include <string>
#include <vector>

#include "devices/Recorder.hpp"
#include "devices/Vlp16Emulator.hpp"
#include "io/messages/Messages.hpp"

namespace traverse::test {

// The simulated session the VLP-16 tests stream: corridor-55m, 20 s of raw packets, seed 1,
// no cameras or reference (cached like every simulated test session). The 60 s run
// is tests/bench/devices (bench_record): a unit test streams at real rate, so its length is
// its run time on a shared machine.
std::string corridorPacketSession();

// The serial-device tests' session: 12 s of the rover in lab-13m (rover-2d: the horizontal
// RPLidar's 360 beams at 5.5 Hz on /scan_horizontal), no reference.
std::string roverLabSession();

// The Hokuyo tests' session: 8 s of the hokuyo-3 rig in seminar-epochs (the front UTM-30LX's
// 40 Hz scans on /scan_front), no reference.
std::string hokuyoSeminarSession();

struct LoopbackRun {
  devices::RecordReport recorded;
  devices::Vlp16EmulatorReport sent;
  std::vector<std::string> warnings;  // what the recorder reported on Progress::warn
};

// `emulator`'s ports are replaced by the recorder's. Fails the test on an error.
// `configure` (if given) adjusts the recorder's settings before it opens (taps, monitorOnly;
// not stopRequested), `opened` (if given) sees the recorder before it runs.
LoopbackRun recordOverLoopback(
    const std::vector<devices::EmulatedDatagram>& recording,
    devices::Vlp16EmulatorSettings emulator, const std::string& bag, bool positionPackets,
    const std::function<void(devices::RecorderSettings&)>& configure = {},
    const std::function<void(devices::Recorder&)>& opened = {});

// A serial device's emulator on a pseudo-terminal and the recorder against each other:
// `emulate` runs on a thread and calls `ready` with each pty it opens; once the first is
// known, `attach` names it in the recorder's settings and the recorder runs until 0.5 s
// after the emulator returned (`limitSeconds` at the most). An error when the emulator
// opened no pty within 2 s or the recorder failed.
Result<devices::RecordReport> recordFromPty(
    const std::function<void(const std::function<void(const std::string&)>& ready)>& emulate,
    devices::RecorderSettings settings,
    const std::function<void(devices::RecorderSettings&, const std::string& tty)>& attach,
    double limitSeconds = 60.0);

// Every /velodyne_packets scan of a bag, in order, with each message's record time.
struct ScanMessage {
  double recordTime = 0.0;
  msg::VelodyneScan scan;
};
std::vector<ScanMessage> readScans(const std::string& bag);

// Every sensor_msgs/LaserScan of `topic`, in order.
std::vector<msg::LaserScan> readLaserScans(const std::string& bag, const std::string& topic);

// Every sensor_msgs/CompressedImage of `topic`, in order, with each message's record time.
struct ImageMessage {
  double recordTime = 0.0;
  msg::CompressedImage image;
};
std::vector<ImageMessage> readImages(const std::string& bag, const std::string& topic);

// Every /traverse/events message's JSON text.
std::vector<std::string> readEvents(const std::string& bag);

// How many /traverse/events messages are the event `name`.
std::size_t countEvents(const std::string& bag, const std::string& name);

// The first silence and the first reconnection /traverse/events reports (0 where none): the
// silence's gap start (the last data before it) and when it was detected, and the
// reconnection's gap start and end.
struct GapEvents {
  double silentFrom = 0.0, detectedAt = 0.0;
  double reconnectedFrom = 0.0, reconnectedAt = 0.0;
};
GapEvents firstGapEvents(const std::string& bag);

}  // namespace traverse::test
