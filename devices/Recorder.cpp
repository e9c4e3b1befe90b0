#include "devices/Recorder.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <cctype>  // tolower
#include <chrono>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <utility>

#include "devices/recorder/DeviceSession.hpp"
#include "devices/recorder/SessionBag.hpp"
#include "devices/recorder/Vlp16Session.hpp"
#include "devices/recorder/WebcamSession.hpp"
#include "io/recording/RecordingExport.hpp"

namespace traverse::devices {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

// Free bytes for an unprivileged writer on the file system holding `path`.
std::uint64_t freeBytes(const std::string& path) {
  std::error_code ec;
  auto dir = std::filesystem::absolute(path, ec).parent_path();
  struct statvfs v {};
  if (statvfs(dir.c_str(), &v) != 0) return ~0ull;  // unknown: do not stop for it
  return static_cast<std::uint64_t>(v.f_bavail) * v.f_frsize;
}

// Where the recording is written while it runs: the bag itself, or OUT.bag for an MCAP file.
std::string journalPath(const std::string& out) {
  const std::string ext = ".mcap";
  const bool mcap = out.size() > ext.size() &&
                    std::equal(ext.rbegin(), ext.rend(), out.rbegin(), [](char a, char b) {
                      return a == std::tolower(static_cast<unsigned char>(b));
                    });
  return mcap ? out + ".bag" : out;
}

}  // namespace

Status RecorderSettings::validate() const {
  if (out.empty() && !monitorOnly) return Error::invalid("give the bag to write (--out)");
  if (!vlp16 && !hokuyo && rplidar.empty() && pantilt.empty() && webcams.empty()) {
    return Error::invalid(
        "give at least one device to record (--vlp16 HOST:PORT, --hokuyo "
        "HOST:PORT, --rplidar TTY, --pantilt TTY, --webcam SOURCE)");
  }
  TRAVERSE_TRY(validateWebcams(*this));
  if (!(duration >= 0.0)) return Error::invalid("the duration must be >= 0 s");
  if (!(pantiltResetSeconds >= 0.0))
    return Error::invalid("the pan-tilt reset wait must be >= 0 s");
  if (!(silenceSeconds > 0.0) || !(flushSeconds > 0.0)) {
    return Error::invalid("the silence and flush times must be > 0 s");
  }
  if (queueCapacity == 0) return Error::invalid("the queue needs room for at least one packet");
  return {};
}

struct Recorder::Impl {
  RecorderSettings settings;
  SessionBag bag;
  std::unique_ptr<Vlp16Session> vlp16;                 // waited on between the others' turns
  std::vector<std::unique_ptr<DeviceSession>> polled;  // the scanners
  std::vector<DeviceSession*> all;                     // vlp16 (if any), then polled

  std::mutex markMutex;
  // Markers and paused / resumed events with their times, in the order given: not yet written.
  std::vector<std::pair<json, double>> marks;
  bool isPaused = false;
  double pausedSince = 0.0;  // [s since 1970] the running pause's start

  Impl(const RecorderSettings& s, std::optional<BagWriter> b)
      : settings(s), bag(std::move(b), settings) {}

  // The markers, pauses and resumes given since the last call, as events.
  Status writeMarks() {
    std::vector<std::pair<json, double>> due;
    {
      std::lock_guard<std::mutex> lock(markMutex);
      due.swap(marks);
    }
    for (const auto& [e, t] : due) {
      if (e.at("event") == "marker") ++bag.report().markers;
      TRAVERSE_TRY(bag.event(e, t));
    }
    return {};
  }

  // Under markMutex: the paused / resumed event of `time`, queued for writeMarks().
  bool setPaused(bool pause, double time, bool atStop = false) {
    if (settings.monitorOnly) return false;
    if (pause) {
      if (!bag.pause(time)) return false;
      isPaused = true;
      pausedSince = time;
      marks.emplace_back(json{{"device", "recorder"}, {"event", "paused"}}, time);
      return true;
    }
    if (!bag.resume(time)) return false;
    isPaused = false;
    json e{{"device", "recorder"}, {"event", "resumed"}, {"paused_s", time - pausedSince}};
    if (atStop) e["at_stop"] = true;
    marks.emplace_back(e, time);
    return true;
  }

  // Every session, in a fixed order (the loop turns walk it ~500 times a second).
  const std::vector<DeviceSession*>& sessions() const { return all; }

  Status watch() {
    for (auto* s : sessions()) TRAVERSE_TRY(s->watch());
    return {};
  }

  // Writes what the devices queue until `until`, or until none has anything.
  Status drain(Clock::time_point until) {
    const auto wait = std::chrono::milliseconds(polled.empty() ? 20 : 2);
    while (Clock::now() < until) {
      bool any = false;
      for (auto& s : polled) {
        auto got = s->pump(std::chrono::milliseconds(0));
        if (!got) return got.error();
        any = any || *got;
      }
      if (vlp16) {
        auto got = vlp16->pump(wait);
        if (!got) return got.error();
        if (*got) continue;
      } else if (!any) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      if (!any) return {};
    }
    return {};
  }

  // True (and a disk_low event) when the disk holding the recording is nearly full.
  Result<bool> diskLow() {
    if (settings.monitorOnly) return false;
    const std::uint64_t left = freeBytes(settings.out);
    if (left >= settings.minFreeBytes) return false;
    bag.report().stoppedForDisk = true;
    bag.progress().warn("stopping: only " + std::to_string(left >> 20) +
                        " MiB left on the disk of " + settings.out + " (the limit is " +
                        std::to_string(settings.minFreeBytes >> 20) + " MiB)");
    TRAVERSE_TRY(bag.event({{"device", "recorder"},
                            {"event", "disk_low"},
                            {"free_bytes", left},
                            {"limit_bytes", settings.minFreeBytes}},
                           wallNow()));
    return true;
  }

  Status recordUntilStopped(const Progress& progress, Clock::time_point start);
  Status stopped();
};

// The loop: drain, watch, flush every flushSeconds, check the disk every second.
Status Recorder::Impl::recordUntilStopped(const Progress& progress, Clock::time_point start) {
  auto lastFlush = Clock::now();
  auto lastDiskCheck = Clock::now() - std::chrono::seconds(2);
  bool warnedWaiting = false;
  for (;;) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    const bool over = settings.duration > 0 && elapsed >= settings.duration;
    if (over || progress.cancelled() || (settings.stopRequested && settings.stopRequested())) {
      return {};
    }
    if (settings.duration > 0) progress.report(elapsed / settings.duration, "recording");
    if (Clock::now() - lastDiskCheck >= std::chrono::seconds(1)) {
      lastDiskCheck = Clock::now();
      auto low = diskLow();
      if (!low) return low.error();
      if (*low) return {};
    }
    TRAVERSE_TRY(drain(Clock::now() + std::chrono::milliseconds(100)));
    TRAVERSE_TRY(watch());
    TRAVERSE_TRY(writeMarks());
    if (!warnedWaiting && elapsed > 2.0) {
      warnedWaiting = true;
      for (auto* s : sessions()) {
        const std::string quiet = s->notHeardFrom();
        if (!quiet.empty()) progress.warn(quiet);
      }
    }
    if (std::chrono::duration<double>(Clock::now() - lastFlush).count() >= settings.flushSeconds) {
      TRAVERSE_TRY(bag.flush());
      lastFlush = Clock::now();
    }
  }
}

// The recording_stopped event with the session's totals.
Status Recorder::Impl::stopped() {
  const RecordReport& r = bag.report();
  json cameraFrames = json::object();
  for (const auto& c : r.cameras) cameraFrames[c.name] = c.frames;
  return bag.event({{"device", "recorder"},
                    {"event", "recording_stopped"},
                    {"seconds", r.seconds},
                    {"data_packets", r.dataPackets},
                    {"position_packets", r.positionPackets},
                    {"scans", r.scans},
                    {"bad_packets", r.badPackets},
                    {"kernel_drops", r.kernelDrops},
                    {"queue_drops", r.queueDrops},
                    {"hokuyo_scans", r.hokuyoScans},
                    {"hokuyo_checksum_errors", r.hokuyoChecksumErrors},
                    {"rplidar_scans", r.rplidarScans},
                    {"pantilt_stations", r.pantiltStations},
                    {"pantilt_packets", r.pantiltPackets},
                    {"camera_frames", cameraFrames},
                    {"stopped_for_disk", r.stoppedForDisk},
                    {"markers", r.markers},
                    {"paused_messages", r.pausedMessages},
                    {"paused_s", r.pausedSeconds},
                    {"gaps", r.gaps.size()}},
                   wallNow());
}

Result<std::unique_ptr<Recorder>> Recorder::open(const RecorderSettings& settings) {
  TRAVERSE_TRY(settings.validate());
  std::unique_ptr<Vlp16Session> vlp16;
  if (settings.vlp16) {
    auto v = Vlp16Session::open(settings);
    if (!v) return v.error();
    vlp16 = std::move(*v);
  }
  std::vector<std::unique_ptr<WebcamSession>> webcams;
  for (std::size_t i = 0; i < settings.webcams.size(); ++i) {
    auto w = WebcamSession::open(settings, i);
    if (!w) return w.error();
    webcams.push_back(std::move(*w));
  }
  std::optional<BagWriter> writer;
  if (!settings.monitorOnly) {
    auto bag = BagWriter::open(journalPath(settings.out));
    if (!bag) return bag.error();
    writer = std::move(*bag);
  }
  auto impl = std::make_unique<Impl>(settings, std::move(writer));
  impl->vlp16 = std::move(vlp16);
  if (impl->vlp16) impl->vlp16->attach(impl->bag);
  for (auto make : {hokuyoSession, rplidarSession, panTiltSession}) {
    if (auto s = make(impl->settings, impl->bag)) impl->polled.push_back(std::move(s));
  }
  for (auto& w : webcams) {
    w->attach(impl->bag);
    impl->polled.push_back(std::move(w));
  }
  if (impl->vlp16) impl->all.push_back(impl->vlp16.get());
  for (const auto& s : impl->polled) impl->all.push_back(s.get());
  return std::unique_ptr<Recorder>(new Recorder(std::move(impl)));
}

Recorder::Recorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Recorder::~Recorder() = default;

std::uint16_t Recorder::vlp16Port() const {
  return impl_->vlp16 ? impl_->vlp16->dataPort() : 0;
}
int Recorder::vlp16PositionPort() const {
  return impl_->vlp16 ? impl_->vlp16->positionPort() : -1;
}

Result<RecordReport> Recorder::run(const Progress& progress) {
  Impl& r = *impl_;
  r.bag.setProgress(progress);
  const auto start = Clock::now();
  const double startWall = wallNow();
  json started{{"device", "recorder"}, {"event", "recording_started"}};
  for (auto* s : r.sessions()) s->start(started);
  Status failure = r.bag.event(started, startWall);
  if (failure.ok()) failure = r.recordUntilStopped(progress, start);
  for (auto* s : r.sessions()) s->stop();
  if (failure.ok())
    failure = r.drain(Clock::now() + std::chrono::milliseconds(300));  // what is queued
  for (auto* s : r.sessions()) {
    if (failure.ok()) failure = s->finish();
  }
  {
    std::lock_guard<std::mutex> lock(r.markMutex);
    r.setPaused(false, wallNow(), true);  // a stop while paused ends the pause
  }
  if (failure.ok()) failure = r.writeMarks();  // given while the loop ended
  RecordReport& report = r.bag.report();
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  report.queueDrops = 0;
  report.pausedSeconds = r.bag.pausedSeconds();
  for (auto* s : r.sessions()) s->addTotals(report);
  if (failure.ok()) failure = r.stopped();
  const Status closed = r.bag.close();
  if (!failure.ok()) return failure.error();
  if (!closed.ok()) return closed.error();
  const std::string journal = journalPath(r.settings.out);
  if (!r.settings.monitorOnly && journal != r.settings.out) {
    // The MCAP file, message for message from the journal; the journal stays if that fails.
    ExportSettings es;
    es.format = "mcap";
    auto exported = exportRecording(journal, r.settings.out, es, progress);
    if (!exported) {
      return Error::io(exported.error().message + " (the recording is kept in " + journal + ")");
    }
    std::error_code ec;
    std::filesystem::remove(journal, ec);
  }
  return report;
}

void Recorder::mark(const std::string& label) {
  std::lock_guard<std::mutex> lock(impl_->markMutex);
  impl_->marks.emplace_back(json{{"device", "recorder"}, {"event", "marker"}, {"label", label}},
                            wallNow());
}

bool Recorder::pause() {
  std::lock_guard<std::mutex> lock(impl_->markMutex);
  return impl_->setPaused(true, wallNow());
}

bool Recorder::resume() {
  std::lock_guard<std::mutex> lock(impl_->markMutex);
  return impl_->setPaused(false, wallNow());
}

bool Recorder::paused() const {
  std::lock_guard<std::mutex> lock(impl_->markMutex);
  return impl_->isPaused;
}

}  // namespace traverse::devices
