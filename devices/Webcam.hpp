#pragma once
// A webcam, or a video file or network stream standing in for one (OpenCV VideoCapture).
// Two threads: the capture thread grabs frames and stamps each on the host's wall clock the
// moment its grab returns (a live camera's grab returns when the frame is complete, so the
// stamp is the end of its readout plus the driver's latency, a few ms); the encoder thread
// turns them into JPEG (cv::imencode, `jpegQuality`) and queues sensor_msgs/CompressedImage
// messages for the recorder. Between the two a bounded queue of `captureQueue` raw frames:
// when the encoder falls behind, the newest frame is dropped and counted (captureDrops()),
// and the recorder's queue (queue()) counts its own drops the same way; the capture thread
// never waits on either.
// A video file plays like a live camera: paced at its own frame rate (CAP_PROP_FPS, or
// `fileRate`), each frame stamped when it is grabbed; a pace it cannot keep (a stall) is
// not caught up in a burst, the next frame is due one interval after the late one. At its
// end an `ended` event and the capture stops. A device or stream that stops delivering (a
// camera unplugged) is a `lost` event, then opened again every `reopenSeconds` until stop()
// (a `reopened` event when it is back); nothing crashes, the recorder sees the gap. A stream
// that stalls is lost after `streamTimeout` (FFmpeg's read timeout), which also bounds how
// long stop() waits for its grab; a V4L2 device's grab is bounded by OpenCV's own timeout.
// OpenCV stays in Webcam.cpp.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "core/Result.hpp"
#include "devices/BoundedQueue.hpp"
#include "io/messages/Messages.hpp"

namespace traverse::devices {

enum class WebcamSourceKind { Device, File, Url };
// "0" or "/dev/video0": a V4L2 device; "rtsp://...", "http://...": a stream; else a file.
WebcamSourceKind webcamSourceKind(const std::string& source);

struct WebcamSettings {
  std::string source;  // see webcamSourceKind()
  std::string frameId = "camera_front";
  int jpegQuality = 85;            // 1..100 (the simulator's cameras use 85)
  std::size_t captureQueue = 8;    // raw frames waiting for the encoder (~0.9 MB each at 640x480)
  std::size_t queueCapacity = 64;  // encoded frames waiting for the recorder
  double fileRate = 0.0;           // [Hz] a file's pace; 0: its own rate (30 when it has none)
  double reopenSeconds = 1.0;      // [s] between attempts to open a lost device or stream again
  double streamTimeout = 2.0;      // [s] a URL's open and read timeout: a stalled stream is lost
  Status validate() const;
};

struct WebcamFrame {
  msg::CompressedImage
      image;  // format "jpeg", header.stamp = arrival, header.seq = the grab's number
  int width = 0, height = 0;  // [px] of the frame encoded
  double arrival = 0.0;       // [s since 1970] host time its grab returned
};

// ended (a file's last frame was played), lost, reopened.
struct WebcamEvent {
  std::string event, detail;
  double time = 0.0;  // [s since 1970]
};

class Webcam {
 public:
  // Opens the source now; an error saying what did not open (no such device or file, a file
  // with no video OpenCV can decode, a stream that does not answer).
  static Result<std::unique_ptr<Webcam>> open(const WebcamSettings& settings);
  ~Webcam();

  void start();
  void stop();  // waits for the grab in progress, then encodes what was captured

  BoundedQueue<WebcamFrame>& queue() { return queue_; }
  BoundedQueue<WebcamEvent>& events() { return events_; }
  std::size_t grabbed() const { return grabbed_.load(); }
  std::size_t encoded() const { return encoded_.load(); }
  std::size_t captureDrops() const;  // raw frames dropped: the encoder was behind
  std::size_t badFrames() const { return bad_.load(); }      // grabbed, not decodable or encodable
  std::size_t openings() const { return openings_.load(); }  // 1 + times reopened
  WebcamSourceKind kind() const { return kind_; }
  int width() const { return width_; }  // [px] as opened
  int height() const { return height_; }
  double rate() const {
    return rate_;
  }  // [Hz] a file's pace, a device's announced rate (0: unknown)
  const std::string& backend() const { return backend_; }  // "V4L2", "FFMPEG", ...

  struct Capture;

 private:
  Webcam(const WebcamSettings& settings, WebcamSourceKind kind, std::unique_ptr<Capture> capture);
  void captureLoop();
  void encodeLoop();
  bool reopen();
  void report(const std::string& event, const std::string& detail);

  WebcamSettings settings_;
  WebcamSourceKind kind_;
  std::unique_ptr<Capture> capture_;
  BoundedQueue<WebcamFrame> queue_;
  BoundedQueue<WebcamEvent> events_{256};
  int width_ = 0, height_ = 0;
  double rate_ = 0.0;
  std::string backend_;
  std::atomic<bool> capturing_{false}, encoding_{false};
  std::atomic<std::size_t> grabbed_{0}, encoded_{0}, bad_{0}, openings_{1};
  std::thread captureThread_, encodeThread_;
};

}  // namespace traverse::devices
