#pragma once
// One device's part of a recording (Recorder.hpp): its driver, its topics in the session's
// bag, its events and its totals in the report. The recorder's thread calls, in order:
// start(), then pump() and watch() in turns until the session ends, stop(), pump() for what
// is still queued, finish(), addTotals(). All on the recorder's thread (the drivers have
// their own); errors are the bag's (an Io error stops the recording).
#include <chrono>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::devices {

class SessionBag;
struct RecorderSettings;
struct RecordReport;

class DeviceSession {
 public:
  virtual ~DeviceSession() = default;

  // Starts the driver; adds the device's address to the recording_started event.
  virtual void start(nlohmann::json& started) = 0;
  // Writes what the driver has queued, waiting up to `wait` for it; true when anything was.
  virtual Result<bool> pump(std::chrono::milliseconds wait) = 0;
  // Once per loop turn: the driver's counters and events, the device's silence.
  virtual Status watch() = 0;
  // The warning for a device that has sent nothing 2 s into the session; empty when it has.
  virtual std::string notHeardFrom() const = 0;
  virtual void stop() = 0;
  // Writes what the session still holds (a VLP-16 revolution being assembled).
  virtual Status finish() { return {}; }
  // The driver's final counts into the report (queue drops are added to report.queueDrops).
  virtual void addTotals(RecordReport& report) const = 0;
};

// Every item `queue` (a driver's BoundedQueue) holds, the first waited for up to `wait`, each
// through `handle` (returning a Status); true when there was any. How pump() reads a driver.
template <class Queue, class Handle>
Result<bool> drainQueue(Queue& queue, std::chrono::milliseconds wait, Handle&& handle) {
  bool any = false;
  while (auto item = queue.pop(any ? std::chrono::milliseconds(0) : wait)) {
    TRAVERSE_TRY(handle(*item));
    any = true;
  }
  return any;
}

// The sessions of the serial and TCP scanners, when their device is in the settings (else
// null). Each adds its topics to `bag` now; the driver starts at start().
std::unique_ptr<DeviceSession> hokuyoSession(const RecorderSettings& settings, SessionBag& bag);
std::unique_ptr<DeviceSession> rplidarSession(const RecorderSettings& settings, SessionBag& bag);
std::unique_ptr<DeviceSession> panTiltSession(const RecorderSettings& settings, SessionBag& bag);

}  // namespace traverse::devices
