#pragma once
// A webcam's part of a recording: its JPEG frames as sensor_msgs/CompressedImage on
// /camera/<name>/image_raw/compressed, frame camera_<name> — the topics, type and frames the
// simulator writes for the backpack's front and back cameras, which the SLAM's image choice
// reads (images/ImageSelection.hpp names the camera from the topic) — header stamp and
// record time the grab's host time. Events (device webcam_<name>): connected (source,
// backend, size, rate), queue_drops (stage encoder: raw frames the encoder had no room for;
// stage recorder: JPEGs the recorder's queue had none for), bad_frames, the driver's ended /
// lost / reopened, silent / reconnected.
#include <memory>

#include "devices/Webcam.hpp"
#include "devices/recorder/DeviceSession.hpp"
#include "devices/recorder/SessionBag.hpp"

namespace traverse::devices {

// settings.webcams and webcamQuality: each with a source and a plain name (isWebcamName),
// no name twice, the quality 1..100.
Status validateWebcams(const RecorderSettings& settings);

class WebcamSession : public DeviceSession {
 public:
  // Opens the camera (before the bag is opened: one that does not open leaves no bag).
  static Result<std::unique_ptr<WebcamSession>> open(const RecorderSettings& settings,
                                                     std::size_t index);
  void attach(SessionBag& bag);  // adds the camera's topic

  void start(nlohmann::json& started) override;
  Result<bool> pump(std::chrono::milliseconds wait) override;
  Status watch() override;
  std::string notHeardFrom() const override;
  void stop() override { camera_->stop(); }
  void addTotals(RecordReport& report) const override;

 private:
  WebcamSession(WebcamInput input, std::unique_ptr<Webcam> camera);
  Status onFrame(const WebcamFrame& f);

  WebcamInput input_;
  std::unique_ptr<Webcam> camera_;
  SessionBag* bag_ = nullptr;
  std::uint32_t conn_ = 0;
  DeviceWatch watch_;
  std::size_t frames_ = 0, captureDropsSeen_ = 0, queueDropsSeen_ = 0, badSeen_ = 0;
};

}  // namespace traverse::devices
