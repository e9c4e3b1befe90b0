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
// when there are none, the frames within `nearWindow` of the span. The candidate with the
// highest focus score (Focus.hpp) is chosen; every candidate's score is kept. With an output
// folder, the chosen frame is written to <outDir>/images/kf<id:4 digits>_<camera>.jpg: JPEG
// bytes of a CompressedImage as they are in the bag (.png when the bag holds PNG), raw Images
// encoded to JPEG. A frame that cannot be decoded is skipped with a Progress warning naming
// the topic and stamp.
//
// One pass over the camera messages; memory holds at most two encoded frames per keyframe and
// camera. Single-threaded; Progress: report() per frame, cancelled() -> Error::cancelled().
#include <cstdint>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "images/Focus.hpp"
#include "images/ImageChoice.hpp"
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
  int jpegQuality = 92;            // for raw Image frames written as JPEG
  Status validate() const;
};

// Per span (same order), the choices of the cameras that had candidates, in cameraTopics()
// order. Empty `outDir`: frames are scored and chosen, nothing is written (file stays empty).
Result<std::vector<std::vector<ImageChoice>>> chooseImages(
    const BagReader& bag, const std::vector<KeyframeSpan>& spans, const std::string& outDir,
    const SelectionSettings& settings = {}, const Progress& progress = Progress::none());

}  // namespace traverse::images
