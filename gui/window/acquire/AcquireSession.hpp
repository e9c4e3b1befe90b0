#pragma once
// What the Acquire workspace drives: the devices/ Recorder (the one behind `traverse record`)
// on a thread of its own. Connect starts it monitoring (RecorderSettings::monitorOnly: the
// devices connected, watched and tapped, nothing written); Record stops that and starts a
// recording of a bag on the same ports; Stop closes the bag and monitoring resumes;
// Disconnect ends it. Each switch reopens the devices: a VLP-16 stays on its bound port and
// misses ~0.1 s of packets (a pan-tilt's Arduino resets, up to RecorderSettings::
// pantiltResetSeconds).
// The recorder's live taps fill a LiveTap (messages per topic, the latest scan, the
// events); a 200 ms timer on the UI thread reads it: each device's state (from the
// /traverse/events the recorder writes: connected, silent, reconnected, drops, ...), its rate,
// the recording's elapsed time, messages and bag size, and the latest scan decoded off the
// UI thread (at most 5 a second) for the live view (liveScan()).
// Pause / Resume (Recorder::pause): nothing of the paused time is written, the events topic
// has a `paused` and a `resumed` event, the live view goes on. While recording it also
// estimates the disk minutes left (the free space of the bag's file system over the bag's
// growth in the last kRateWindowSeconds), warns once under diskWarningMinutes(), and
// reminds once when the recorded time (pauses left out) reaches reminderSeconds().
// Destroying the session (closing the window) while it records stops it and closes the bag
// cleanly (it waits for the recorder: ~0.5 s).
// Threading: create and call on the UI thread; signals are emitted there.
#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <QTimer>
#include <memory>
#include <optional>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"
#include "devices/Recorder.hpp"

namespace traverse::gui {

struct AcquireRun;

// One device's row in the workspace.
struct DeviceStatus {
  QString device;     // "vlp16", "hokuyo", "rplidar", "pantilt", "webcam_<name>"
  QString topic;      // the topic its data goes to (the pan-tilt's point clouds)
  QString state;      // "waiting", "connected", "silent", "reconnected"
  double rate = 0.0;  // [messages/s] over the last second
  quint64 messages = 0;  // since the current monitoring or recording started
  QString lastEvent;     // the last event other than connected ("silent since 12:00:01 UTC")
  int silences = 0;      // silent events seen
};

class AcquireSession : public QObject {
  Q_OBJECT

 public:
  // Connecting: the recorder opens the devices to monitor them (at Connect, after a Stop);
  // Switching: monitoring stopped, the recording opens.
  enum class State { Idle, Connecting, Monitoring, Recording, Switching, Stopping };

  explicit AcquireSession(QObject* parent = nullptr);
  ~AcquireSession() override;  // stops and waits; a bag being written is closed cleanly

  // Idle -> Monitoring on the devices of `devices` (its out and monitorOnly are set here).
  // An error (one sentence) for settings without a device; a device that cannot be opened
  // arrives as failed().
  Status connectDevices(devices::RecorderSettings devices);
  void disconnectDevices();  // -> Idle once the recorder returned
  // Monitoring -> Recording into `bag` (its folder created). Error when not monitoring.
  Status startRecording(const QString& bag);
  void stopRecording();  // Recording -> Monitoring; recordingFinished() at the bag's close
  // A marker event in the recording, labelled `label` (empty: "marker N"); its label, or an
  // empty string when not recording.
  QString addMarker(const QString& label = {});
  // Recording -> paused and back; false when not recording, or already so.
  bool pauseRecording();
  bool resumeRecording();
  bool paused() const { return paused_; }
  double pausedSeconds() const;  // [s] paused in this recording so far
  // Disk: minutes of recording left at the recent write rate; negative when not known yet
  // (not recording, paused, nothing written for kRateWindowSeconds). A warning (warning())
  // once it falls under the threshold [min] (default 10).
  static constexpr double kRateWindowSeconds = 5.0;
  double diskMinutesLeft() const { return diskMinutes_; }
  double writeRate() const { return writeRate_; }  // [bytes/s] over the window; 0: unknown
  qint64 diskFreeBytes() const { return diskFree_; }  // when last measured
  void setDiskWarningMinutes(double minutes) { diskWarningMinutes_ = minutes; }
  double diskWarningMinutes() const { return diskWarningMinutes_; }
  bool diskLow() const { return diskMinutes_ >= 0.0 && diskMinutes_ < diskWarningMinutes_; }
  // The reminder: once per recording at this recorded length [s] (0: none).
  void setReminderSeconds(double seconds) { reminderSeconds_ = seconds; }
  double reminderSeconds() const { return reminderSeconds_; }
  double recordedSeconds() const { return recordingSeconds() - pausedSeconds(); }
  // Stops whatever runs and waits for the recorder (the window's close).
  void shutDown();

  State state() const { return state_; }
  QString stateText() const;
  const std::vector<DeviceStatus>& devices() const { return devices_; }
  std::uint16_t vlp16Port() const { return vlp16Port_; }  // bound; 0 until connected
  QString bagPath() const { return bag_; }          // the recording's (or the last one's)
  double recordingSeconds() const;                  // elapsed, 0 when not recording
  quint64 recordedMessages() const { return recordedMessages_; }  // in the bag so far
  qint64 bagBytes() const { return bagBytes_; }
  int markers() const { return markers_; }
  // The last recording's report, once its bag is closed.
  const std::optional<devices::RecordReport>& lastReport() const { return lastReport_; }
  int liveRedraws() const { return liveRedraws_; }  // live scans decoded and shown so far

 signals:
  void stateChanged();
  void statusChanged();  // every tick: devices, figures
  // The latest scan (a VLP-16 revolution, else a 2-D scan at z = 0), in its sensor's frame.
  void liveScan(const traverse::PointCloud& cloud, const QString& device);
  void recordingFinished(const QString& bag, const QString& summary);
  void failed(const QString& message);  // one sentence (a device not opened, the bag)
  void warning(const QString& message);  // the disk nearly full, the reminder: one sentence

 private:
  void start(devices::RecorderSettings settings);
  void onOpened(AcquireRun* run);
  void onEnded(AcquireRun* run, const Result<devices::RecordReport>& report);
  void tick();
  void applyEvent(const QString& json);
  void applyWarning(const QString& message);
  void decodeLatest();
  void setState(State s);
  void resetDevices(const devices::RecorderSettings& s);
  void measureDisk();
  void checkReminder();

  std::shared_ptr<AcquireRun> run_;
  devices::RecorderSettings devicesSettings_;  // what Connect was given
  State state_ = State::Idle;
  QString pendingBag_;       // Record asked: the bag to start once monitoring stopped
  bool resumeMonitoring_ = false;
  std::vector<DeviceStatus> devices_;
  std::vector<quint64> rateBase_;
  QElapsedTimer rateClock_, recordClock_;
  std::uint16_t vlp16Port_ = 0;
  int vlp16PositionPort_ = -1;
  QString bag_;
  quint64 recordedMessages_ = 0;
  qint64 bagBytes_ = 0;
  int markers_ = 0;
  bool paused_ = false;
  QElapsedTimer pauseClock_;
  double pausedTotal_ = 0.0;  // [s] of the pauses ended
  quint64 tappedMessages_ = 0, pausedMessages_ = 0;  // all the taps saw; seen while paused
  std::vector<std::pair<double, qint64>> bagGrowth_;  // (recording s, bag bytes) in the window
  double diskMinutes_ = -1.0, writeRate_ = 0.0, diskWarningMinutes_ = 10.0;
  qint64 diskFree_ = -1;
  bool diskWarned_ = false;
  double reminderSeconds_ = 0.0;
  bool reminded_ = false;
  int liveRedraws_ = 0;
  quint64 shownSeq_ = 0;  // the run's latest message last decoded
  std::optional<devices::RecordReport> lastReport_;
  QTimer ticker_;
  struct Decoded;
  QFutureWatcher<std::shared_ptr<Decoded>> decoder_;
};

}  // namespace traverse::gui
