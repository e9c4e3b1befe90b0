// The Hokuyo's part of a recording: its driver's LaserScans on settings.hokuyoTopic, stamped
// with the sensor's clock on the host's (TM sync), record time = arrival; events: connected
// (with the clock offset and the sync round trip), checksum_errors, silent / reconnected.
#include <nlohmann/json.hpp>

#include "devices/HokuyoDriver.hpp"
#include "devices/recorder/DeviceSession.hpp"
#include "devices/recorder/SessionBag.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse::devices {
namespace {

using nlohmann::json;

class HokuyoSession : public DeviceSession {
 public:
  explicit HokuyoSession(SessionBag& bag) : bag_(bag) {
    HokuyoDriverSettings hs;
    hs.at = *bag.settings().hokuyo;
    driver_ = std::make_unique<HokuyoDriver>(hs);
    const auto& laser = ros::typeInfo<msg::LaserScan>();
    conn_ =
        bag.addConnection(bag.settings().hokuyoTopic, laser.type, laser.md5sum, laser.definition);
  }

  void start(json& started) override {
    started["hokuyo"] = bag_.settings().hokuyo->text();
    driver_->start();
  }

  Result<bool> pump(std::chrono::milliseconds wait) override {
    return drainQueue(driver_->queue(), wait, [this](const auto& x) { return onScan(x); });
  }

  Status watch() override {
    TRAVERSE_TRY(bag_.countGrew(driver_->checksumErrors(), errorsSeen_,
                                {{"device", "hokuyo"}, {"event", "checksum_errors"}}));
    auto quiet = bag_.silence(watch_);
    if (!quiet) return quiet.error();
    return {};
  }

  std::string notHeardFrom() const override {
    return watch_.connected ? ""
                            : "hokuyo: no scans from " + bag_.settings().hokuyo->text() + " yet";
  }

  void stop() override { driver_->stop(); }

  void addTotals(RecordReport& report) const override {
    report.queueDrops += driver_->queue().drops();
    report.hokuyoChecksumErrors = driver_->checksumErrors();
    report.hokuyoConnections = driver_->connections();
  }

 private:
  Status onScan(const HokuyoScan& s) {
    TRAVERSE_TRY(bag_.arrived(
        watch_,
        [&] {
          return json{{"endpoint", bag_.settings().hokuyo->text()},
                      {"clock_offset", driver_->clockOffset()},
                      {"sync_round_trip", driver_->syncRoundTrip()}};
        },
        s.arrival));
    if (!bag_.pausedAt(s.arrival)) ++bag_.report().hokuyoScans;
    return bag_.write(conn_, s.arrival, ros::encode(s.scan));
  }

  SessionBag& bag_;
  std::unique_ptr<HokuyoDriver> driver_;
  std::uint32_t conn_ = 0;
  DeviceWatch watch_{"hokuyo"};
  std::size_t errorsSeen_ = 0;
};

}  // namespace

std::unique_ptr<DeviceSession> hokuyoSession(const RecorderSettings& settings, SessionBag& bag) {
  if (!settings.hokuyo) return nullptr;
  return std::make_unique<HokuyoSession>(bag);
}

}  // namespace traverse::devices
