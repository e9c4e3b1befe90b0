#include "EmulatedRig.hpp"

#include <chrono>
#include <cmath>

#include "sim/Simulator.hpp"

namespace traverse::gui {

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

// Repeating with the sensor's clock running on (Vlp16EmulatorSettings::repeat).
void EmulatedVlp16::run() {
  devices::Vlp16EmulatorSettings s;
  s.data = {"127.0.0.1", port_};
  s.positionPort = -1;
  s.repeat = true;
  s.stop = [this] { return stop_.load(); };
  auto r = devices::runVlp16Emulator(*packets_, s);
  if (r) sent_ = r->dataPackets;  // else nothing to send to: the row shows it silent
}

}  // namespace traverse::gui
