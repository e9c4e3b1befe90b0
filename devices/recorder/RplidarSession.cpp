// The RPLidar A1's part of a recording: its driver's whole revolutions as LaserScans on
// settings.rplidarTopic (the form of a simulated rover-2d session's), record time = arrival;
// events: connected (mode, device info), the driver's own (health_warning / health_error /
// reset / motor), bad_data (damaged nodes, bad capsules, stray bytes), silent / reconnected.
#include <nlohmann/json.hpp>

#include "devices/RplidarDriver.hpp"
#include "devices/recorder/DeviceSession.hpp"
#include "devices/recorder/SessionBag.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse::devices {
namespace {

using nlohmann::json;

class RplidarSession : public DeviceSession {
 public:
  explicit RplidarSession(SessionBag& bag) : bag_(bag) {
    const auto& s = bag.settings();
    RplidarDriverSettings ps;
    ps.port = s.rplidar;
    ps.express = s.rplidarExpress;
    ps.motor = s.rplidarMotor;
    driver_ = std::make_unique<RplidarDriver>(ps);
    const auto& laser = ros::typeInfo<msg::LaserScan>();
    conn_ = bag.addConnection(s.rplidarTopic, laser.type, laser.md5sum, laser.definition);
  }

  void start(json& started) override {
    started["rplidar"] = bag_.settings().rplidar;
    driver_->start();
  }

  Result<bool> pump(std::chrono::milliseconds wait) override {
    return drainQueue(driver_->queue(), wait, [this](const auto& x) { return onScan(x); });
  }

  // The driver's own events (health, reset, motor) and its count of damaged input.
  Status watch() override {
    while (auto e = driver_->events().pop(std::chrono::milliseconds(0))) {
      json j{{"device", "rplidar"}, {"event", e->event}, {"detail", e->detail}};
      if (e->status >= 0) {
        j["status"] = e->status;
        j["error_code"] = e->errorCode;
      }
      bag_.progress().warn("rplidar: " + e->detail);
      TRAVERSE_TRY(bag_.event(j, e->time));
    }
    TRAVERSE_TRY(bag_.countGrew(
        driver_->badNodes() + driver_->badCapsules() + driver_->skippedBytes(), damageSeen_,
        {{"device", "rplidar"},
         {"event", "bad_data"},
         {"bad_nodes", driver_->badNodes()},
         {"bad_capsules", driver_->badCapsules()},
         {"skipped_bytes", driver_->skippedBytes()}}));
    auto quiet = bag_.silence(watch_);
    if (!quiet) return quiet.error();
    return {};
  }

  std::string notHeardFrom() const override {
    return watch_.connected ? "" : "rplidar: no scans from " + bag_.settings().rplidar + " yet";
  }

  void stop() override { driver_->stop(); }

  void addTotals(RecordReport& report) const override {
    report.queueDrops += driver_->queue().drops();
    report.rplidarBadNodes = driver_->badNodes();
    report.rplidarBadCapsules = driver_->badCapsules();
    report.rplidarSkippedBytes = driver_->skippedBytes();
    report.rplidarSessions = driver_->sessions();
    report.rplidarResets = driver_->resets();
  }

 private:
  Status onScan(const TimedLaserScan& s) {
    TRAVERSE_TRY(bag_.arrived(
        watch_,
        [&] {
          const auto& settings = bag_.settings();
          return json{{"tty", settings.rplidar},
                      {"mode", settings.rplidarExpress ? "express" : "scan"},
                      {"info", driver_->device()}};
        },
        s.arrival));
    if (!bag_.pausedAt(s.arrival)) ++bag_.report().rplidarScans;
    return bag_.write(conn_, s.arrival, ros::encode(s.scan));
  }

  SessionBag& bag_;
  std::unique_ptr<RplidarDriver> driver_;
  std::uint32_t conn_ = 0;
  DeviceWatch watch_{"rplidar"};
  std::size_t damageSeen_ = 0;
};

}  // namespace

std::unique_ptr<DeviceSession> rplidarSession(const RecorderSettings& settings, SessionBag& bag) {
  if (settings.rplidar.empty()) return nullptr;
  return std::make_unique<RplidarSession>(bag);
}

}  // namespace traverse::devices
