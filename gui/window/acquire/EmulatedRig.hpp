#pragma once
// What Acquire > Connect to Emulated Rig runs: a VLP-16 emulator (devices/Vlp16Emulator) and
// a Hokuyo UTM-30LX emulator (devices/HokuyoEmulator, SCIP 2.0 over TCP) in this process, on
// 127.0.0.1 only, so the workspace can be tried without hardware. Their data are simulated
// walks (engine/sim, kEmulatedRigSeconds long): the backpack-vlp16 rig along
// kEmulatedRigScene (raw packets only) and the hokuyo-3 robot's front scanner in
// kEmulatedRigHokuyoScene, simulated once into a folder the caller owns. The VLP-16 sends at
// real rate to the port the recorder bound, the Hokuyo listens on an ephemeral port (no fixed
// port that may be taken); when the data end both play them again from the start with the
// sensor's clock running on, as a live sensor's would (the walk starts over; the recorder
// sees no clock jump and the TCP link stays up).
// Threading: simulateEmulatedRig() blocks (run it off the UI thread); each emulator runs on a
// thread of its own from construction until stop() or destruction (which waits for it: at
// most a packet's time, 0.1 s for the Hokuyo).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "devices/HokuyoEmulator.hpp"
#include "devices/Vlp16Emulator.hpp"

namespace traverse::gui {

inline constexpr const char* kEmulatedRigScene = "corridor-55m";
inline constexpr const char* kEmulatedRigHokuyoScene = "seminar-epochs";
inline constexpr double kEmulatedRigSeconds = 30.0;  // [s] of walk before it repeats

using EmulatedPackets = std::shared_ptr<const std::vector<devices::EmulatedDatagram>>;
using EmulatedScans = std::shared_ptr<const std::vector<msg::LaserScan>>;

struct EmulatedRigSource {
  EmulatedPackets vlp16;  // data packets
  EmulatedScans hokuyo;   // the front UTM-30LX's scans, 40 a second
};

// Simulates the walks into `folder` (vlp16/ and hokuyo/) and loads their data.
Result<EmulatedRigSource> simulateEmulatedRig(const std::string& folder,
                                              const Progress& progress = Progress::none());

class EmulatedVlp16 {
 public:
  EmulatedVlp16(EmulatedPackets packets, std::uint16_t port);
  ~EmulatedVlp16();
  EmulatedVlp16(const EmulatedVlp16&) = delete;
  EmulatedVlp16& operator=(const EmulatedVlp16&) = delete;

  void stop();
  std::uint16_t port() const { return port_; }
  std::size_t sent() const { return sent_; }  // data packets, once stopped

 private:
  void run();

  EmulatedPackets packets_;
  std::uint16_t port_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> sent_{0};
  std::thread thread_;
};

// A UTM-30LX serving `scans` on an ephemeral 127.0.0.1 port, repeating them until stop().
class EmulatedHokuyo {
 public:
  explicit EmulatedHokuyo(EmulatedScans scans);
  ~EmulatedHokuyo();
  EmulatedHokuyo(const EmulatedHokuyo&) = delete;
  EmulatedHokuyo& operator=(const EmulatedHokuyo&) = delete;

  // The port it listens on, once it does (waits up to 2 s); 0 when it could not listen.
  std::uint16_t waitForPort();
  void stop();

 private:
  EmulatedScans scans_;
  std::atomic<bool> stop_{false}, done_{false};
  std::atomic<std::uint16_t> port_{0};
  std::thread thread_;
};

}  // namespace traverse::gui
