#include "devices/Webcam.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "devices/TimedScan.hpp"   // wallNow

namespace traverse::devices {
namespace {

using Clock = std::chrono::steady_clock;

struct RawFrame {
  cv::Mat image;
  double arrival = 0.0;
  std::uint32_t seq = 0;
};

bool allDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Opens `source` as its kind says; false when OpenCV cannot.
bool openCapture(cv::VideoCapture& cap, const WebcamSettings& settings, WebcamSourceKind kind) {
  const std::string& source = settings.source;
  switch (kind) {
    case WebcamSourceKind::Device:
      return allDigits(source) ? cap.open(std::stoi(source), cv::CAP_V4L2)
                               : cap.open(source, cv::CAP_V4L2);
    case WebcamSourceKind::Url: {
      const int ms = static_cast<int>(settings.streamTimeout * 1000);
      return cap.open(source, cv::CAP_FFMPEG,
                      {cv::CAP_PROP_OPEN_TIMEOUT_MSEC, ms, cv::CAP_PROP_READ_TIMEOUT_MSEC, ms});
    }
    case WebcamSourceKind::File:
      return cap.open(source, cv::CAP_ANY);
  }
  return false;
}

// Sleeps until `t` in steps of at most 50 ms; false when `running` went false first.
bool sleepUntil(Clock::time_point t, const std::atomic<bool>& running) {
  while (running && Clock::now() < t) {
    std::this_thread::sleep_for(
        std::min<Clock::duration>(t - Clock::now(), std::chrono::milliseconds(50)));
  }
  return running;
}

}  // namespace

struct Webcam::Capture {
  explicit Capture(std::size_t rawCapacity) : raw(rawCapacity) {}
  cv::VideoCapture cap;
  BoundedQueue<RawFrame> raw;
};

WebcamSourceKind webcamSourceKind(const std::string& source) {
  if (source.find("://") != std::string::npos) return WebcamSourceKind::Url;
  if (allDigits(source) || source.rfind("/dev/", 0) == 0) return WebcamSourceKind::Device;
  return WebcamSourceKind::File;
}

Status WebcamSettings::validate() const {
  if (source.empty()) return Error::invalid("give the webcam's device, video file or URL");
  if (jpegQuality < 1 || jpegQuality > 100) return Error::invalid("the JPEG quality is 1 to 100");
  if (captureQueue == 0 || queueCapacity == 0) {
    return Error::invalid("the webcam's queues need room for at least one frame");
  }
  if (!(fileRate >= 0.0 && fileRate <= 240.0))
    return Error::invalid("the file rate is 0 to 240 Hz");
  if (!(reopenSeconds > 0.0)) return Error::invalid("the reopen interval must be > 0 s");
  if (!(streamTimeout >= 0.1)) return Error::invalid("the stream timeout must be >= 0.1 s");
  return {};
}

Result<std::unique_ptr<Webcam>> Webcam::open(const WebcamSettings& settings) {
  TRAVERSE_TRY(settings.validate());
  const auto kind = webcamSourceKind(settings.source);
  std::error_code ec;
  if (kind == WebcamSourceKind::File && !std::filesystem::is_regular_file(settings.source, ec)) {
    return Error::io("no video file '" + settings.source +
                     "' (a webcam is a device "
                     "index or /dev/videoN, a stream a URL)");
  }
  auto capture = std::make_unique<Capture>(settings.captureQueue);
  if (!openCapture(capture->cap, settings, kind) ||
      capture->cap.get(cv::CAP_PROP_FRAME_WIDTH) <= 0) {
    switch (kind) {
      case WebcamSourceKind::Device:
        return Error::io("cannot open the webcam '" + settings.source +
                         "' (no such V4L2 device, no permission, or another program has it)");
      case WebcamSourceKind::Url:
        return Error::io("cannot open the video stream '" + settings.source + "'");
      case WebcamSourceKind::File:
        return Error::format("'" + settings.source + "' holds no video OpenCV can decode");
    }
  }
  return std::unique_ptr<Webcam>(new Webcam(settings, kind, std::move(capture)));
}

Webcam::Webcam(const WebcamSettings& settings, WebcamSourceKind kind,
               std::unique_ptr<Capture> capture)
    : settings_(settings),
      kind_(kind),
      capture_(std::move(capture)),
      queue_(settings.queueCapacity) {
  auto& cap = capture_->cap;
  width_ = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH));
  height_ = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  const double fps = cap.get(cv::CAP_PROP_FPS);
  rate_ = std::isfinite(fps) && fps > 0 && fps <= 240 ? fps : 0.0;
  if (kind_ == WebcamSourceKind::File)
    rate_ = settings.fileRate > 0 ? settings.fileRate : (rate_ > 0 ? rate_ : 30.0);
  backend_ = cap.getBackendName();
}

Webcam::~Webcam() {
  stop();
}

std::size_t Webcam::captureDrops() const {
  return capture_->raw.drops();
}

void Webcam::start() {
  if (capturing_.exchange(true)) return;
  encoding_ = true;
  encodeThread_ = std::thread([this] { encodeLoop(); });
  captureThread_ = std::thread([this] { captureLoop(); });
}

void Webcam::stop() {
  capturing_ = false;
  if (captureThread_.joinable()) captureThread_.join();
  encoding_ = false;
  if (encodeThread_.joinable()) encodeThread_.join();
}

void Webcam::report(const std::string& event, const std::string& detail) {
  events_.push({event, detail, wallNow()});
}

// A lost device or stream, opened again every reopenSeconds; false when stopped first.
bool Webcam::reopen() {
  auto& cap = capture_->cap;
  const auto interval = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(settings_.reopenSeconds));
  while (capturing_) {
    if (!sleepUntil(Clock::now() + interval, capturing_)) return false;
    if (openCapture(cap, settings_, kind_) && cap.get(cv::CAP_PROP_FRAME_WIDTH) > 0) {
      ++openings_;
      report("reopened", settings_.source + " delivers again");
      return true;
    }
  }
  return false;
}

void Webcam::captureLoop() {
  auto& cap = capture_->cap;
  const bool paced = kind_ == WebcamSourceKind::File;
  const auto interval = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(paced ? 1.0 / rate_ : 0.0));
  auto due = Clock::now();
  std::uint32_t seq = 0;
  while (capturing_) {
    if (paced && !sleepUntil(due, capturing_)) break;
    const bool grabbedOk = cap.grab();
    const double arrival = wallNow();
    if (!grabbedOk) {
      cap.release();
      if (paced) {
        report("ended", "the video file " + settings_.source + " ended after " +
                            std::to_string(grabbed()) + " frames");
        break;
      }
      char every[32];
      std::snprintf(every, sizeof every, "%.1f s", settings_.reopenSeconds);
      report("lost", "no frame from " + settings_.source +
                         " (unplugged?); opening it again every " + every);
      if (!reopen()) break;
      continue;
    }
    // A late frame sets the pace from itself: a stall is never caught up in a burst.
    due = std::max(due + interval, Clock::now());
    ++grabbed_;
    RawFrame f;
    f.arrival = arrival;
    f.seq = seq++;
    if (!cap.retrieve(f.image) || f.image.empty()) {
      ++bad_;
      continue;
    }
    // A backend may hand out its own buffer (no refcount of ours, or shared): keep a copy.
    if (f.image.u == nullptr || f.image.u->refcount > 1) f.image = f.image.clone();
    capture_->raw.push(std::move(f));  // full: dropped and counted
  }
}

void Webcam::encodeLoop() {
  const std::vector<int> params{cv::IMWRITE_JPEG_QUALITY, settings_.jpegQuality};
  for (;;) {
    auto f = capture_->raw.pop(std::chrono::milliseconds(50));
    if (!f) {
      if (!encoding_) return;  // stopped and nothing left
      continue;
    }
    WebcamFrame out;
    if (!cv::imencode(".jpg", f->image, out.image.data, params)) {
      ++bad_;
      continue;
    }
    out.image.header.seq = f->seq;
    out.image.header.stamp = msg::Time::fromSec(f->arrival);
    out.image.header.frameId = settings_.frameId;
    out.image.format = "jpeg";
    out.width = f->image.cols;
    out.height = f->image.rows;
    out.arrival = f->arrival;
    ++encoded_;
    queue_.push(std::move(out));  // full: dropped and counted
  }
}

}  // namespace traverse::devices
