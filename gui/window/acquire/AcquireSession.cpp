#include "AcquireSession.hpp"

#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QStorageInfo>
#include <QtConcurrent>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "LiveScan.hpp"

namespace traverse::gui {

// One run of the recorder (monitoring or recording), shared by its thread and the session.
// The session joins the thread before it lets go of the run.
struct AcquireRun {
  devices::RecorderSettings settings;
  std::atomic<bool> stop{false};
  std::thread thread;
  std::set<std::string> liveTopics;  // whose latest message the live view shows

  std::mutex mutex;  // guards what follows (the recorder's thread writes, the UI reads)
  devices::Recorder* recorder = nullptr;  // while run() runs
  std::uint16_t port = 0;
  int positionPort = -1;
  std::map<std::string, quint64> counts;  // messages per topic ("/traverse/events" too)
  std::vector<std::string> events;        // not yet read by the UI
  std::vector<std::string> warnings;      // the recorder's Progress warnings, not yet read
  std::string latestTopic;
  std::vector<std::uint8_t> latest;  // the latest live message (serialised)
  quint64 latestSeq = 0;

  bool recording() const { return !settings.monitorOnly; }
};

struct AcquireSession::Decoded {
  PointCloud cloud;
  QString device;
};

namespace {

constexpr int kTickMs = 200;  // the status and the live view's pace (<= 5 redraws a second)
const char* const kEventsTopic = "/traverse/events";

// The recorder on its thread: open (binds the ports), run until stopped, close; the
// recorder is gone (its sockets closed) before the session hears of the end.
void runRecorder(AcquireRun* run, const std::function<void(AcquireRun*)>& opened,
                 const std::function<void(AcquireRun*, Result<devices::RecordReport>)>& ended) {
  auto recorder = devices::Recorder::open(run->settings);
  if (!recorder) {
    ended(run, recorder.error());
    return;
  }
  {
    std::lock_guard<std::mutex> lock(run->mutex);
    run->recorder = recorder->get();
    run->port = (*recorder)->vlp16Port();
    run->positionPort = (*recorder)->vlp16PositionPort();
  }
  opened(run);
  const Progress progress({}, [run](const std::string& message) {
    std::lock_guard<std::mutex> lock(run->mutex);
    run->warnings.push_back(message);
  });
  Result<devices::RecordReport> report = (*recorder)->run(progress);
  {
    std::lock_guard<std::mutex> lock(run->mutex);
    run->recorder = nullptr;
  }
  recorder->reset();
  ended(run, std::move(report));
}

QString describe(const QJsonObject& e) {
  const QString name = e.value(QStringLiteral("event")).toString();
  const auto clock = [](double t) {
    return QDateTime::fromMSecsSinceEpoch(static_cast<qint64>(t * 1000.0), Qt::UTC)
               .toString(QStringLiteral("HH:mm:ss.zzz 'UTC'"));
  };
  if (name == QLatin1String("silent")) {
    return QObject::tr("silent since %1").arg(clock(e.value(QStringLiteral("gap_start")).toDouble()));
  }
  if (name == QLatin1String("reconnected")) {
    return QObject::tr("back at %1 after %2 s")
        .arg(clock(e.value(QStringLiteral("gap_end")).toDouble()))
        .arg(e.value(QStringLiteral("gap_s")).toDouble(), 0, 'f', 1);
  }
  if (e.contains(QStringLiteral("total"))) {
    return QObject::tr("%1: %2").arg(name).arg(e.value(QStringLiteral("total")).toVariant().toULongLong());
  }
  return name;
}

}  // namespace

AcquireSession::AcquireSession(QObject* parent) : QObject(parent) {
  ticker_.setInterval(kTickMs);
  connect(&ticker_, &QTimer::timeout, this, &AcquireSession::tick);
  connect(&decoder_, &QFutureWatcher<std::shared_ptr<Decoded>>::finished, this, [this] {
    const auto decoded = decoder_.result();
    if (decoded != nullptr && !decoded->cloud.empty() && run_ != nullptr) {
      ++liveRedraws_;
      emit liveScan(decoded->cloud, decoded->device);
    }
  });
}

AcquireSession::~AcquireSession() {
  shutDown();
  decoder_.waitForFinished();
}

void AcquireSession::shutDown() {
  pendingBag_.clear();
  resumeMonitoring_ = false;
  if (run_ != nullptr) {
    run_->stop = true;
    if (run_->thread.joinable()) run_->thread.join();
    run_.reset();
  }
  ticker_.stop();
  if (state_ != State::Idle) setState(State::Idle);
}

QString AcquireSession::stateText() const {
  switch (state_) {
    case State::Idle: return tr("Not connected");
    case State::Monitoring: return tr("Connected (live view, not recording)");
    case State::Recording: return tr("Recording");
    case State::Connecting: return tr("Connecting…");
    case State::Switching: return tr("Starting the recording…");
    case State::Stopping: return tr("Stopping…");
  }
  return {};
}

double AcquireSession::recordingSeconds() const {
  return state_ == State::Recording && recordClock_.isValid() ? recordClock_.elapsed() / 1000.0
                                                              : 0.0;
}

void AcquireSession::setState(State s) {
  state_ = s;
  emit stateChanged();
}

void AcquireSession::resetDevices(const devices::RecorderSettings& s) {
  devices_.clear();
  const auto add = [this](const std::string& device, const std::string& topic) {
    DeviceStatus d;
    d.device = QString::fromStdString(device);
    d.topic = QString::fromStdString(topic);
    d.state = tr("waiting");
    devices_.push_back(d);
  };
  if (s.vlp16) add("vlp16", "/velodyne_packets");
  if (s.hokuyo) add("hokuyo", s.hokuyoTopic);
  if (!s.rplidar.empty()) add("rplidar", s.rplidarTopic);
  if (!s.pantilt.empty()) add("pantilt", s.pantiltTopic);
  for (const auto& w : s.webcams) add("webcam_" + w.name, devices::webcamTopic(w.name));
  rateBase_.assign(devices_.size(), 0);
  rateClock_.start();
}

Status AcquireSession::connectDevices(devices::RecorderSettings devices) {
  if (state_ != State::Idle) return Error::invalid("the devices are connected already");
  devices.monitorOnly = true;
  devices.out.clear();
  TRAVERSE_TRY(devices.validate());
  devicesSettings_ = devices;
  start(devices);
  return {};
}

void AcquireSession::disconnectDevices() {
  pendingBag_.clear();
  resumeMonitoring_ = false;
  if (run_ == nullptr) return;
  run_->stop = true;
  setState(State::Stopping);
}

Status AcquireSession::startRecording(const QString& bag) {
  if (state_ != State::Monitoring) return Error::invalid("connect the devices before recording");
  if (bag.trimmed().isEmpty()) return Error::invalid("give the bag to record to");
  const QFileInfo info(bag);
  if (!QDir().mkpath(info.absolutePath())) {
    return Error::io(tr("cannot create the folder %1").arg(info.absolutePath()).toStdString());
  }
  if (info.exists()) {
    return Error::invalid(tr("%1 exists already; choose another name").arg(bag).toStdString());
  }
  pendingBag_ = info.absoluteFilePath();
  run_->stop = true;
  setState(State::Switching);
  return {};
}

void AcquireSession::stopRecording() {
  if (state_ != State::Recording || run_ == nullptr) return;
  resumeMonitoring_ = true;
  run_->stop = true;
  setState(State::Stopping);
}

QString AcquireSession::addMarker(const QString& label) {
  if (state_ != State::Recording || run_ == nullptr) return {};
  const QString text = label.isEmpty() ? tr("marker %1").arg(markers_ + 1) : label;
  std::lock_guard<std::mutex> lock(run_->mutex);
  if (run_->recorder == nullptr) return {};
  run_->recorder->mark(text.toStdString());
  ++markers_;
  return text;
}

bool AcquireSession::pauseRecording() {
  if (state_ != State::Recording || run_ == nullptr || paused_) return false;
  {
    std::lock_guard<std::mutex> lock(run_->mutex);
    if (run_->recorder == nullptr || !run_->recorder->pause()) return false;
  }
  paused_ = true;
  pauseClock_.start();
  bagGrowth_.clear();
  diskMinutes_ = -1.0;
  writeRate_ = 0.0;
  emit stateChanged();
  return true;
}

bool AcquireSession::resumeRecording() {
  if (state_ != State::Recording || run_ == nullptr || !paused_) return false;
  {
    std::lock_guard<std::mutex> lock(run_->mutex);
    if (run_->recorder == nullptr || !run_->recorder->resume()) return false;
  }
  paused_ = false;
  pausedTotal_ += pauseClock_.elapsed() / 1000.0;
  emit stateChanged();
  return true;
}

double AcquireSession::pausedSeconds() const {
  return pausedTotal_ + (paused_ && pauseClock_.isValid() ? pauseClock_.elapsed() / 1000.0 : 0.0);
}

// The free space of the bag's file system and the bag's growth over the last
// kRateWindowSeconds of recording (pauses excluded: the window restarts at a pause).
void AcquireSession::measureDisk() {
  if (paused_) return;
  const double t = recordingSeconds();
  bagGrowth_.emplace_back(t, bagBytes_);
  while (bagGrowth_.size() > 2 && t - bagGrowth_[1].first >= kRateWindowSeconds) {
    bagGrowth_.erase(bagGrowth_.begin());
  }
  diskFree_ = QStorageInfo(QFileInfo(bag_).absolutePath()).bytesAvailable();
  const double span = t - bagGrowth_.front().first;
  const qint64 grown = bagBytes_ - bagGrowth_.front().second;
  if (span < 1.0 || grown <= 0 || diskFree_ < 0) return;  // not known yet
  writeRate_ = grown / span;
  diskMinutes_ = diskFree_ / writeRate_ / 60.0;
  if (diskLow() && !diskWarned_) {
    diskWarned_ = true;
    emit warning(tr("Only %1 minutes of recording left on the disk of %2.")
                     .arg(diskMinutes_, 0, 'f', 1)
                     .arg(QFileInfo(bag_).absolutePath()));
  }
}

void AcquireSession::checkReminder() {
  if (reminded_ || reminderSeconds_ <= 0.0 || recordedSeconds() < reminderSeconds_) return;
  reminded_ = true;
  const int secs = static_cast<int>(reminderSeconds_);
  emit warning(tr("Reminder: %1:%2 recorded, the length you set.")
                   .arg(secs / 60, 2, 10, QLatin1Char('0'))
                   .arg(secs % 60, 2, 10, QLatin1Char('0')));
}

void AcquireSession::start(devices::RecorderSettings settings) {
  auto run = std::make_shared<AcquireRun>();
  AcquireRun* r = run.get();
  if (settings.vlp16) {
    r->liveTopics = {"/velodyne_packets"};
  } else {
    if (settings.hokuyo) r->liveTopics.insert(settings.hokuyoTopic);
    if (!settings.rplidar.empty()) r->liveTopics.insert(settings.rplidarTopic);
  }
  settings.stopRequested = [r] { return r->stop.load(); };
  settings.onMessage = [r](const std::string& topic, double, const std::vector<std::uint8_t>& data) {
    std::lock_guard<std::mutex> lock(r->mutex);
    ++r->counts[topic];
    if (r->liveTopics.count(topic) != 0) {
      r->latestTopic = topic;
      r->latest = data;
      ++r->latestSeq;
    }
  };
  settings.onEvent = [r](const std::string& json) {
    std::lock_guard<std::mutex> lock(r->mutex);
    ++r->counts[kEventsTopic];
    r->events.push_back(json);
  };
  r->settings = std::move(settings);
  resetDevices(r->settings);
  run_ = run;
  const auto opened = [this](AcquireRun* which) {
    QMetaObject::invokeMethod(this, [this, which] { onOpened(which); }, Qt::QueuedConnection);
  };
  const auto ended = [this](AcquireRun* which, Result<devices::RecordReport> report) {
    auto shared = std::make_shared<Result<devices::RecordReport>>(std::move(report));
    QMetaObject::invokeMethod(
        this, [this, which, shared] { onEnded(which, *shared); }, Qt::QueuedConnection);
  };
  r->thread = std::thread(runRecorder, r, opened, ended);
  shownSeq_ = 0;
  ticker_.start();
  setState(r->recording() ? State::Switching : State::Connecting);
}

void AcquireSession::onOpened(AcquireRun* run) {
  if (run != run_.get()) return;
  {
    std::lock_guard<std::mutex> lock(run->mutex);
    vlp16Port_ = run->port;
    vlp16PositionPort_ = run->positionPort;
  }
  if (run->recording()) {
    bag_ = QString::fromStdString(run->settings.out);
    recordClock_.start();
    recordedMessages_ = 0;
    bagBytes_ = 0;
    markers_ = 0;
    paused_ = false;
    pausedTotal_ = 0.0;
    tappedMessages_ = pausedMessages_ = 0;
    bagGrowth_.clear();
    diskMinutes_ = -1.0;
    writeRate_ = 0.0;
    diskWarned_ = false;
    reminded_ = false;
    setState(State::Recording);
  } else if (run->stop) {
    setState(State::Stopping);  // asked to stop before it was up
  } else {
    setState(State::Monitoring);
  }
}

void AcquireSession::onEnded(AcquireRun* run, const Result<devices::RecordReport>& report) {
  if (run != run_.get()) return;
  if (run_->thread.joinable()) run_->thread.join();
  tick();  // the last events and counts
  const bool wasRecording = run_->recording();
  run_.reset();
  if (wasRecording && paused_) pausedTotal_ += pauseClock_.elapsed() / 1000.0;
  paused_ = false;
  if (wasRecording) {
    if (report) {
      lastReport_ = *report;
      bagBytes_ = QFileInfo(bag_).size();
      const auto& r = *report;
      emit recordingFinished(
          bag_, tr("%1: %2 s, %3 messages (%4 VLP-16 scans, %5 Hokuyo, %6 RPLidar scans, %7 "
                   "pan-tilt stations), %8 markers, %9 gaps, %10 queue drops")
                    .arg(QFileInfo(bag_).fileName())
                    .arg(r.seconds, 0, 'f', 1)
                    .arg(recordedMessages_)
                    .arg(r.scans)
                    .arg(r.hokuyoScans)
                    .arg(r.rplidarScans)
                    .arg(r.pantiltStations)
                    .arg(r.markers)
                    .arg(r.gaps.size())
                    .arg(r.queueDrops));
    } else {
      emit failed(tr("The recording to %1 failed: %2")
                      .arg(bag_, QString::fromStdString(report.error().message)));
    }
  } else if (!report) {
    emit failed(QString::fromStdString(report.error().message));
    pendingBag_.clear();
    resumeMonitoring_ = false;
  }
  // The devices as connected, the VLP-16 on the ports already bound (the emulator or sensor
  // sends to them).
  const auto onTheSamePorts = [this] {
    devices::RecorderSettings s = devicesSettings_;
    if (s.vlp16) {
      s.vlp16->port = vlp16Port_;
      s.vlp16PositionPort = vlp16PositionPort_;
    }
    return s;
  };
  if (!pendingBag_.isEmpty()) {
    devices::RecorderSettings s = onTheSamePorts();
    s.monitorOnly = false;
    s.out = pendingBag_.toStdString();
    pendingBag_.clear();
    resumeMonitoring_ = true;  // should the recording fail to open
    bag_ = QString::fromStdString(s.out);
    start(s);
    return;
  }
  if (resumeMonitoring_ || (wasRecording && !report)) {
    resumeMonitoring_ = false;
    start(onTheSamePorts());
    return;
  }
  ticker_.stop();
  setState(State::Idle);
}

void AcquireSession::tick() {
  if (run_ == nullptr) return;
  std::map<std::string, quint64> counts;
  std::vector<std::string> events, warnings;
  {
    std::lock_guard<std::mutex> lock(run_->mutex);
    counts = run_->counts;
    events.swap(run_->events);
    warnings.swap(run_->warnings);
  }
  for (const auto& e : events) applyEvent(QString::fromStdString(e));
  for (const auto& w : warnings) applyWarning(QString::fromStdString(w));
  const double dt = rateClock_.elapsed() / 1000.0;
  const bool newRate = dt >= 1.0;
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    DeviceStatus& d = devices_[i];
    const auto it = counts.find(d.topic.toStdString());
    d.messages = it == counts.end() ? 0 : it->second;
    if (newRate) {
      d.rate = (d.messages - rateBase_[i]) / dt;
      rateBase_[i] = d.messages;
    }
  }
  if (newRate) rateClock_.restart();
  if (run_->recording()) {
    quint64 total = 0;
    for (const auto& [topic, n] : counts) total += n;
    if (paused_) pausedMessages_ += total - tappedMessages_;  // not in the bag
    tappedMessages_ = total;
    recordedMessages_ = total - pausedMessages_;
    bagBytes_ = QFileInfo(bag_).size();
    measureDisk();
    checkReminder();
  }
  decodeLatest();
  emit statusChanged();
}

void AcquireSession::applyEvent(const QString& json) {
  const QJsonObject e = QJsonDocument::fromJson(json.toUtf8()).object();
  const QString device = e.value(QStringLiteral("device")).toString();
  const QString name = e.value(QStringLiteral("event")).toString();
  for (DeviceStatus& d : devices_) {
    if (d.device != device) continue;
    if (name == QLatin1String("connected")) {
      d.state = tr("connected");
    } else if (name == QLatin1String("silent")) {
      d.state = tr("silent");
      ++d.silences;
      d.lastEvent = describe(e);
    } else if (name == QLatin1String("reconnected")) {
      d.state = tr("reconnected");
      d.lastEvent = describe(e);
    } else {
      d.lastEvent = describe(e);
    }
  }
}

// "DEVICE: sentence" goes to the row of a device not connected yet (not heard from, a tty
// that does not open); once connected its events say more (the warnings repeat them). Any
// other warning (the disk nearly full) goes to failed().
void AcquireSession::applyWarning(const QString& message) {
  const int colon = message.indexOf(QLatin1String(": "));
  for (DeviceStatus& d : devices_) {
    if (colon > 0 && message.left(colon) == d.device) {
      if (d.state == tr("waiting")) d.lastEvent = message.mid(colon + 2);
      return;
    }
  }
  emit failed(message);
}

void AcquireSession::decodeLatest() {
  if (decoder_.isRunning() || run_ == nullptr) return;
  std::string topic;
  std::vector<std::uint8_t> bytes;
  {
    std::lock_guard<std::mutex> lock(run_->mutex);
    if (run_->latest.empty() || run_->latestSeq == shownSeq_) return;
    shownSeq_ = run_->latestSeq;
    topic = run_->latestTopic;
    bytes.swap(run_->latest);
  }
  QString device;
  for (const auto& d : devices_) {
    if (d.topic.toStdString() == topic) device = d.device;
  }
  decoder_.setFuture(QtConcurrent::run([topic, bytes = std::move(bytes), device] {
    auto out = std::make_shared<Decoded>();
    out->device = device;
    auto cloud = liveScanCloud(topic, bytes);
    if (cloud) out->cloud = std::move(*cloud);
    return out;
  }));
}

}  // namespace traverse::gui
