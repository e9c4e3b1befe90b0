#include "EmulatedRig.hpp"

#include <chrono>
#include <cmath>

#include "sensors/Vlp16Decoder.hpp"
#include "sim/Simulator.hpp"

namespace traverse::gui {
namespace {

constexpr std::size_t kStampOffset = 1200;  // a data packet's µs-past-hour stamp (LE uint32)
constexpr std::uint64_t kMicrosPerHour = 3600ull * 1000000ull;

}  // namespace

Result<EmulatedRigSource> simulateEmulatedRig(const std::string& folder, const Progress& progress) {
  sim::SimulationSettings s;
  s.rig = "backpack-vlp16";
  s.duration = kEmulatedRigSeconds;
  s.writeReference = false;
  s.cameras.enabled = false;
  s.velodynePoints = false;
  s.velodynePackets = true;
  const auto report =
      sim::simulate(kEmulatedRigScene, folder + "/vlp16", s, progress.child(0, 0.7));
  if (!report) return report.error();
  sim::SimulationSettings h;
  h.rig = "hokuyo-3";
  h.duration = kEmulatedRigSeconds;
  h.writeReference = false;
  const auto hreport =
      sim::simulate(kEmulatedRigHokuyoScene, folder + "/hokuyo", h, progress.child(0.7, 1.0));
  if (!hreport) return hreport.error();
  auto packets = devices::loadVlp16Recording(folder + "/vlp16/recording.bag");
  if (!packets) return packets.error();
  auto scans = devices::loadLaserScans(folder + "/hokuyo/recording.bag", "/scan_front");
  if (!scans) return scans.error();
  EmulatedRigSource out;
  out.vlp16 = std::make_shared<const std::vector<devices::EmulatedDatagram>>(std::move(*packets));
  out.hokuyo = std::make_shared<const std::vector<msg::LaserScan>>(std::move(*scans));
  return out;
}

EmulatedHokuyo::EmulatedHokuyo(EmulatedScans scans) : scans_(std::move(scans)) {
  thread_ = std::thread([this] {
    devices::HokuyoEmulatorSettings s;
    s.at = {"127.0.0.1", 0};
    s.repeat = true;
    s.stop = [this] { return stop_.load(); };
    s.ready = [this](std::uint16_t port) { port_ = port; };
    (void)devices::runHokuyoEmulator(*scans_, s);
    done_ = true;
  });
}

EmulatedHokuyo::~EmulatedHokuyo() {
  stop();
}

void EmulatedHokuyo::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::uint16_t EmulatedHokuyo::waitForPort() {
  for (int i = 0; i < 200 && port_ == 0 && !done_; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return port_;
}

void shiftClock(std::vector<devices::EmulatedDatagram>& packets, std::uint64_t shift) {
  for (auto& d : packets) {
    if (d.position || d.bytes.size() != sensors::kVelodyneDataPacketSize) continue;
    std::uint8_t* p = d.bytes.data() + kStampOffset;
    const std::uint64_t us = std::uint64_t{p[0]} | (std::uint64_t{p[1]} << 8) |
                             (std::uint64_t{p[2]} << 16) | (std::uint64_t{p[3]} << 24);
    const auto moved = static_cast<std::uint32_t>((us + shift) % kMicrosPerHour);
    for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(moved >> (8 * i));
  }
}

EmulatedVlp16::EmulatedVlp16(EmulatedPackets packets, std::uint16_t port)
    : packets_(std::move(packets)), port_(port) {
  thread_ = std::thread([this] { run(); });
}

EmulatedVlp16::~EmulatedVlp16() {
  stop();
}

void EmulatedVlp16::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

// Each play's stamps are moved on by the wall time since the first play started, so the
// sensor's clock keeps pace with the host's across the repeats (the copy is made before the
// clock is read: its time is not counted twice).
void EmulatedVlp16::run() {
  devices::Vlp16EmulatorSettings s;
  s.data = {"127.0.0.1", port_};
  s.positionPort = -1;
  s.stop = [this] { return stop_.load(); };
  const auto first = std::chrono::steady_clock::now();
  std::size_t before = 0;
  while (!stop_) {
    std::vector<devices::EmulatedDatagram> play;
    if (plays_ > 0) {
      play = *packets_;
      const auto since = std::chrono::steady_clock::now() - first;
      shiftClock(play, static_cast<std::uint64_t>(
                           std::chrono::duration_cast<std::chrono::microseconds>(since).count()));
    }
    ++plays_;
    auto r = devices::runVlp16Emulator(plays_ == 1 ? *packets_ : play, s);
    if (!r) return;  // nothing to send to (the socket failed): the row shows it silent
    before += r->dataPackets;
    sent_ = before;
  }
}

}  // namespace traverse::gui
