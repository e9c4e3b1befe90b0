#pragma once
// The least-blurred frame of each camera near each pose-tree keyframe (seed 000 section 2.1:
// the image pair shown with a pose).
//
//   auto choices = images::chooseImages(bag, spans, "out/", settings, progress);
//   // choices[k] lists, per camera, the frame chosen for spans[k]
//
// Cameras are the topics of type sensor_msgs/CompressedImage or sensor_msgs/Image; a camera
// is named from its topic (cameraName()). Frames are placed by their header stamps. For a
// keyframe span [from, to] the candidates of a camera are its frames with from <= stamp <= to;
// when there are none, the frames within `nearWindow` of the span. Every candidate keeps its
// focus score (Focus.hpp). The choice walks the candidates in time order and keeps the sharper
// of the kept one and the next, compared on the scene both show (SharedView.hpp: their focus
// scores over the shared region, ln ratio) minus `gyroWeight` times the difference of their
// gyro rates: the mean |angular velocity| of the bag's first sensor_msgs/Imu topic within
// `gyroWindow` of each frame's stamp, since rotation during the exposure smears the image
// (skipped for a pair when a frame has no IMU sample, or with gyroWeight 0). With
// sharedView = false the whole-frame scores are compared instead (ln ratio, same gyro term).
// A camera's chosen frame is therefore not always its highest whole-frame score. With an
// output folder, the chosen frame is written to <outDir>/images/kf<id:4 digits>_<camera>.jpg:
// JPEG bytes of a CompressedImage as they are in the bag (.png when the bag holds PNG), raw
// Images encoded to JPEG. A frame that cannot be decoded is skipped with a Progress warning
// naming the topic and stamp.
//
// One pass over the IMU, one over the camera messages; a span's candidates (encoded bytes) are
// held until the stream has passed the span's end plus the near window (and 1 s), then
// decided and released. Single-threaded; Progress: report() per frame, cancelled() ->
// Error::cancelled().
#include <cstdint>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "images/Focus.hpp"
#include "images/ImageChoice.hpp"
#include "images/SharedView.hpp"
#include "io/bag/BagReader.hpp"

namespace traverse::images {

struct CameraTopic {
  std::string topic;
  std::string type;    // "sensor_msgs/CompressedImage" or "sensor_msgs/Image"
  std::string camera;  // unique within the bag
};

// "/camera/front/image_raw/compressed" -> "front", "/usb_cam/image_raw" -> "usb_cam":
// the last topic part that is not a transport or image-stream suffix (compressed,
// image_raw, image_rect_color, ...) nor the generic "camera" before the stream name.
std::string cameraName(const std::string& topic);

// The bag's camera topics, sorted by topic; equal names get "_2", "_3", ...
std::vector<CameraTopic> cameraTopics(const BagReader& bag);

struct KeyframeSpan {
  std::uint32_t id = 0;            // names the file (kf0003_...)
  double from = 0.0, to = 0.0;     // [s] header-time span of the keyframe, from <= to
};

struct SelectionSettings {
  double nearWindow = 0.5;         // [s] fallback window around a span without frames
  std::vector<std::string> topics; // camera topics to use; empty = all of cameraTopics()
  FocusSettings focus;
  bool sharedView = true;          // compare candidates on their shared region
  SharedViewSettings shared;
  double gyroWeight = 0.3;         // [1 / (rad/s)] >= 0, in ln focus-ratio units; 0 = no IMU
  double gyroWindow = 0.0125;      // [s] > 0, half width around a frame's stamp
  int jpegQuality = 92;            // for raw Image frames written as JPEG
  Status validate() const;
};

// Per span (same order), the choices of the cameras that had candidates, in cameraTopics()
// order. Empty `outDir`: frames are scored and chosen, nothing is written (file stays empty).
Result<std::vector<std::vector<ImageChoice>>> chooseImages(
    const BagReader& bag, const std::vector<KeyframeSpan>& spans, const std::string& outDir,
    const SelectionSettings& settings = {}, const Progress& progress = Progress::none());

}  // namespace traverse::images
