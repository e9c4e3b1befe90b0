#pragma once
// The webcam emulator: a recording's camera frames as video files a Webcam (Webcam.hpp)
// plays like a live camera. Every sensor_msgs/CompressedImage topic of a bag (a simulated
// backpack session's /camera/front and /camera/back, rendered with their known blur) goes
// to <outDir>/<camera>.avi (images::cameraName: front.avi, back.avi), Motion-JPEG in AVI
// (cv::VideoWriter; Debian's OpenCV writes it without FFmpeg), frames in stamp order at the
// topic's rate: (frames - 1) / (last stamp - first stamp). MJPG re-encodes each frame (the
// writer's quality, 95): the content and size are the simulator's, the bytes are not.
// A topic whose frames change size, or that does not decode, is an error naming it.
#include <cstdint>
#include <string>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::devices {

struct CameraVideo {
  std::string topic, path;
  std::string camera;  // images::cameraName of the topic: "front"
  std::size_t frames = 0;
  int width = 0, height = 0;  // [px]
  double rate = 0.0;          // [Hz] the file's frame rate
  double firstStamp = 0.0;    // [s] of its first frame in the bag
};

// One camera topic's frames: JPEG (or PNG) bytes in stamp order, and the topic's rate.
struct CameraFrames {
  std::string topic;
  std::vector<double> stamps;                     // [s] header stamps
  std::vector<std::vector<std::uint8_t>> images;  // as in the bag
  double rate = 0.0;  // [Hz] (frames - 1) / (last stamp - first stamp); 1 for a single frame
};
// `topic` empty: the bag's first CompressedImage topic. An error when there is none or it is empty.
Result<CameraFrames> loadCameraFrames(const std::string& bag, const std::string& topic = {});

Result<std::vector<CameraVideo>> writeCameraVideos(const std::string& bag,
                                                   const std::string& outDir,
                                                   const Progress& progress = Progress::none());

}  // namespace traverse::devices
