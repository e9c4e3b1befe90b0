#pragma once
// What every device's recording session shares (Recorder.hpp): the bag being written, its
// /traverse/events topic (std_msgs/String, one JSON object per event), the session report
// and the liveness of each device. A device is connected at its first data, silent after
// RecorderSettings::silenceSeconds of wall time without any (a `silent` event with the gap's
// start and the time it was detected, and a Progress warning), and reconnected at its next
// data (a `reconnected` event with the gap's start, end and length; the gap in the report).
// Every message and event also goes to the settings' live taps (onMessage, onEvent); with
// RecorderSettings::monitorOnly there is no bag and the taps are all that sees them.
// Pausing (Recorder::pause): no message whose record time falls in a paused interval is
// written to the bag (the taps still see it; events are always written).
// Used by the recorder's thread only (not thread-safe, like BagWriter), except pause(),
// resume() and pausedAt(), which any thread may call.
#include <chrono>
#include <cstdint>
#include <mutex>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "devices/Recorder.hpp"
#include "devices/TimedScan.hpp"  // wallNow
#include "io/bag/BagWriter.hpp"

namespace traverse::devices {

// "HH:MM:SS.mmm UTC" of a host time [s since 1970], for warnings.
std::string clockText(double t);

// A device's liveness: silent after `silenceSeconds` without data, back at the next.
struct DeviceWatch {
  explicit DeviceWatch(std::string deviceName) : name(std::move(deviceName)) {}
  std::string name;  // "vlp16", "hokuyo", ...: the events' and gaps' device
  bool connected = false, silent = false;
  std::chrono::steady_clock::time_point last;
  double lastArrival = 0.0;  // [s since 1970]
};

class SessionBag {
 public:
  // Adds /traverse/events to `bag` (none: monitoring only, nothing is written).
  SessionBag(std::optional<BagWriter> bag, const RecorderSettings& settings);

  // A connection of the bag (caller id /traverse_record).
  std::uint32_t addConnection(const std::string& topic, const std::string& type,
                              const std::string& md5sum, const std::string& definition);
  // `time` is the record time [s since 1970]; `data` a ROS1-serialised message. Not written
  // (counted in the report's pausedMessages) when pausedAt(time).
  Status write(std::uint32_t connection, double time, const std::vector<std::uint8_t>& data);
  // The live taps only (a message kept out of the bag by the pause).
  void tap(std::uint32_t connection, double time, const std::vector<std::uint8_t>& data);
  // One /traverse/events message: `e` (which names its "device" and "event") with "t": time.
  Status event(const nlohmann::json& e, double time);

  // Data from the device at `arrival`: connected, or back after a silence (the gap's end).
  Status alive(DeviceWatch& w, double arrival);
  // Data from the device at `arrival`: the first time, its "connected" event (what `details()`
  // returns, a JSON object, with the device and the event's name added: built only then, not
  // per message), then alive().
  template <class Details>
  Status arrived(DeviceWatch& w, const Details& details, double arrival) {
    if (!w.connected) TRAVERSE_TRY(connected(w, details(), arrival));
    return alive(w, arrival);
  }
  // `total` is one of the driver's running counts (damaged input, drops): once it has grown
  // past `seen`, the event `e` (naming its device and event) with "count" (the growth) and
  // "total" at wallNow(), and `seen` = `total`.
  Status countGrew(std::size_t total, std::size_t& seen, nlohmann::json e);
  // True when `w` has just gone silent (the event is written).
  Result<bool> silence(DeviceWatch& w);

  // From `time` [s since 1970] until resume(): messages of that time are not written.
  // False when already paused (or resumed: true when it was paused).
  bool pause(double time);
  bool resume(double time);
  // True when a message of record time `time` falls in a paused interval (or after the
  // start of the pause now running).
  bool pausedAt(double time) const;
  double pausedSeconds() const;  // [s] of closed paused intervals

  Status flush() { return bag_ ? bag_->flush() : Status{}; }
  Status close() { return bag_ ? bag_->close() : Status{}; }

  const RecorderSettings& settings() const { return settings_; }
  RecordReport& report() { return report_; }
  const Progress& progress() const { return *progress_; }
  void setProgress(const Progress& progress) { progress_ = &progress; }

 private:
  Status connected(const DeviceWatch& w, nlohmann::json details, double arrival);

  std::optional<BagWriter> bag_;
  const RecorderSettings& settings_;
  std::vector<std::string> topics_;  // by connection id (for the onMessage tap)
  RecordReport report_;
  const Progress* progress_ = &Progress::none();
  std::uint32_t eventConn_ = 0;
  mutable std::mutex pauseMutex_;
  std::vector<std::pair<double, double>> paused_;  // [start, end]; end 0 while paused
};

}  // namespace traverse::devices
