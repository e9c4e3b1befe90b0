#pragma once
// The VLP-16's part of a recording: its receiver's datagrams assembled into one
// /velodyne_packets velodyne_msgs/VelodyneScan per revolution (Vlp16Scans.hpp), packets byte
// for byte; its events: connected (product, return mode, receive buffer), pps, clock_resync,
// kernel_drops (SO_RXQ_OVFL), queue_drops, bad_packets, silent / reconnected.
#include <cstdint>
#include <memory>
#include <optional>

#include "devices/Vlp16Receiver.hpp"
#include "devices/Vlp16Scans.hpp"
#include "devices/recorder/DeviceSession.hpp"
#include "devices/recorder/SessionBag.hpp"
#include "sensors/VelodynePosition.hpp"

namespace traverse::devices {

class Vlp16Session : public DeviceSession {
 public:
  // Binds the sockets of settings.vlp16 (before the bag is opened, so a port in use leaves
  // no bag behind).
  static Result<std::unique_ptr<Vlp16Session>> open(const RecorderSettings& settings);
  // Adds /velodyne_packets to the bag the session writes.
  void attach(SessionBag& bag);

  std::uint16_t dataPort() const { return receiver_->dataPort(); }
  int positionPort() const { return receiver_->positionPort(); }

  void start(nlohmann::json& started) override;
  // One datagram per call (waiting up to `wait`), so the other devices are served between.
  Result<bool> pump(std::chrono::milliseconds wait) override;
  Status watch() override;
  std::string notHeardFrom() const override;
  void stop() override { receiver_->stop(); }
  Status finish() override { return writeScans(scans_.finish()); }
  void addTotals(RecordReport& report) const override;

 private:
  explicit Vlp16Session(std::unique_ptr<Vlp16Receiver> receiver);
  Status writeScans(const std::vector<CompletedScan>& done);
  Status onData(const Vlp16Datagram& d);
  Status onPosition(const Vlp16Datagram& d);
  Status countDrops(const Vlp16Datagram& d);

  std::unique_ptr<Vlp16Receiver> receiver_;
  SessionBag* bag_ = nullptr;
  std::uint32_t packetConn_ = 0;
  DeviceWatch watch_{"vlp16"};
  Vlp16ScanAssembler scans_;
  std::uint32_t dataDropsSeen_ = 0, positionDropsSeen_ = 0;
  std::size_t queueDropsSeen_ = 0, badSinceEvent_ = 0, resyncsSeen_ = 0;
  std::optional<sensors::PpsStatus> pps_;
};

}  // namespace traverse::devices
