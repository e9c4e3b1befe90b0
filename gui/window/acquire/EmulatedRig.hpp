#pragma once
// What Acquire > Connect to Emulated Rig runs: a VLP-16 emulator (devices/Vlp16Emulator) in
// this process, sending to 127.0.0.1 only, so the workspace can be tried without hardware.
// Its packets are a simulated walk (engine/sim: kEmulatedRigScene with the backpack-vlp16
// rig, raw packets only, kEmulatedRigSeconds long), simulated once into a folder the caller
// owns. The emulator sends them at real rate to the port the recorder bound (an ephemeral
// one: no fixed port that may be taken) and, when they end, plays them again from the
// start with the sensor's µs clock running on, as a live sensor's would (the walk starts
// over; the recorder sees no clock jump).
// Threading: simulateEmulatedRig() blocks (run it off the UI thread); EmulatedVlp16 sends on
// a thread of its own from construction until stop() or destruction (which waits for it,
// at most one packet's time).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "devices/Vlp16Emulator.hpp"

namespace traverse::gui {

inline constexpr const char* kEmulatedRigScene = "corridor-55m";
inline constexpr double kEmulatedRigSeconds = 30.0;  // [s] of walk before it repeats

using EmulatedPackets = std::shared_ptr<const std::vector<devices::EmulatedDatagram>>;

// Simulates the walk into `folder` (its recording.bag) and loads its VLP-16 data packets.
Result<EmulatedPackets> simulateEmulatedRig(const std::string& folder,
                                            const Progress& progress = Progress::none());

// Moves every data packet's µs-past-hour stamp on by `shift` [µs] (modulo the hour); the
// position packets and the rest of the bytes are left as they are.
void shiftClock(std::vector<devices::EmulatedDatagram>& packets, std::uint64_t shift);

class EmulatedVlp16 {
 public:
  EmulatedVlp16(EmulatedPackets packets, std::uint16_t port);
  ~EmulatedVlp16();
  EmulatedVlp16(const EmulatedVlp16&) = delete;
  EmulatedVlp16& operator=(const EmulatedVlp16&) = delete;

  void stop();
  std::uint16_t port() const { return port_; }
  std::size_t sent() const { return sent_; }  // data packets of the finished plays
  int plays() const { return plays_; }        // times the walk was started

 private:
  void run();

  EmulatedPackets packets_;
  std::uint16_t port_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> sent_{0};
  std::atomic<int> plays_{0};
  std::thread thread_;
};

}  // namespace traverse::gui
