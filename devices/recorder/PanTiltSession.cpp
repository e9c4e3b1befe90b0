// The pan-tilt LiDAR-Lite's part of a recording: one PointCloud2 per station on
// settings.pantiltTopic (record time = arrival of the station's E line) and each odometry
// packet as std_msgs/String "O,<cm>,<deg>" on settings.pantiltPacketTopic, in the form of a
// simulated static-pantilt session's; events: connected (the banner), the driver's own
// (device_reset / points_lost / station_lost / no_banner), bad_lines, silent / reconnected.
#include <nlohmann/json.hpp>

#include "devices/PanTiltDriver.hpp"
#include "devices/recorder/DeviceSession.hpp"
#include "devices/recorder/SessionBag.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse::devices {
namespace {

using nlohmann::json;

class PanTiltSession : public DeviceSession {
 public:
  explicit PanTiltSession(SessionBag& bag) : bag_(bag) {
    const auto& s = bag.settings();
    PanTiltDriverSettings ps;
    ps.port = s.pantilt;
    ps.resetSeconds = s.pantiltResetSeconds;
    driver_ = std::make_unique<PanTiltDriver>(ps);
    const auto& cloud = ros::typeInfo<msg::PointCloud2>();
    cloudConn_ = bag.addConnection(s.pantiltTopic, cloud.type, cloud.md5sum, cloud.definition);
    const auto& line = ros::stringTypeInfo();
    packetConn_ = bag.addConnection(s.pantiltPacketTopic, line.type, line.md5sum, line.definition);
  }

  void start(json& started) override {
    started["pantilt"] = bag_.settings().pantilt;
    driver_->start();
  }

  Result<bool> pump(std::chrono::milliseconds wait) override {
    return drainQueue(driver_->queue(), wait, [this](const auto& x) { return onItem(x); });
  }

  Status watch() override {
    while (auto e = driver_->events().pop(std::chrono::milliseconds(0))) {
      bag_.progress().warn("pantilt: " + e->detail);
      TRAVERSE_TRY(
          bag_.event({{"device", "pantilt"}, {"event", e->event}, {"detail", e->detail}}, e->time));
    }
    TRAVERSE_TRY(bag_.countGrew(driver_->badChecksums() + driver_->badLines(), damageSeen_,
                                {{"device", "pantilt"},
                                 {"event", "bad_lines"},
                                 {"bad_checksums", driver_->badChecksums()},
                                 {"bad_lines", driver_->badLines()}}));
    auto quiet = bag_.silence(watch_);
    if (!quiet) return quiet.error();
    return {};
  }

  std::string notHeardFrom() const override {
    return watch_.connected ? "" : "pantilt: no lines from " + bag_.settings().pantilt + " yet";
  }

  void stop() override { driver_->stop(); }

  void addTotals(RecordReport& report) const override {
    report.queueDrops += driver_->queue().drops();
    report.pantiltBadChecksums = driver_->badChecksums();
    report.pantiltBadLines = driver_->badLines();
    report.pantiltLostPoints = driver_->lostPoints();
    report.pantiltSessions = driver_->sessions();
  }

 private:
  Status onItem(const PanTiltItem& item) {
    TRAVERSE_TRY(bag_.arrived(
        watch_,
        [&] { return json{{"tty", bag_.settings().pantilt}, {"info", driver_->banner()}}; },
        item.arrival));
    auto& report = bag_.report();
    const bool written = !bag_.pausedAt(item.arrival);
    if (item.kind == PanTiltItem::Station) {
      report.pantiltStations += written;
      if (written) report.pantiltPoints += item.cloud.width * item.cloud.height;
      return bag_.write(cloudConn_, item.arrival, ros::encode(item.cloud));
    }
    if (item.kind == PanTiltItem::Odometry) {
      report.pantiltPackets += written;
      return bag_.write(packetConn_, item.arrival, ros::encodeString(item.packet));
    }
    return {};
  }

  SessionBag& bag_;
  std::unique_ptr<PanTiltDriver> driver_;
  std::uint32_t cloudConn_ = 0, packetConn_ = 0;
  DeviceWatch watch_{"pantilt"};
  std::size_t damageSeen_ = 0;
};

}  // namespace

std::unique_ptr<DeviceSession> panTiltSession(const RecorderSettings& settings, SessionBag& bag) {
  if (settings.pantilt.empty()) return nullptr;
  return std::make_unique<PanTiltSession>(bag);
}

}  // namespace traverse::devices
