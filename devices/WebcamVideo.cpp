#include "devices/WebcamVideo.hpp"

#include <algorithm>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "images/ImageSelection.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse::devices {
namespace {

Result<CameraFrames> readFrames(const BagReader& bag, const std::string& topic) {
  std::vector<std::pair<double, std::vector<std::uint8_t>>> frames;
  BagQuery q;
  q.topics = {topic};
  auto st = bag.read(q, [&](const BagMessageView& m) -> Status {
    auto image = ros::decode<msg::CompressedImage>(m.data, m.size);
    if (!image) return Error::format(topic + ": " + image.error().message);
    frames.emplace_back(image->header.stamp.toSec(), std::move(image->data));
    return {};
  });
  if (!st) return st.error();
  std::stable_sort(frames.begin(), frames.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  CameraFrames out;
  out.topic = topic;
  for (auto& [stamp, bytes] : frames) {
    out.stamps.push_back(stamp);
    out.images.push_back(std::move(bytes));
  }
  const double span = out.stamps.empty() ? 0.0 : out.stamps.back() - out.stamps.front();
  out.rate =
      out.stamps.size() > 1 && span > 0 ? static_cast<double>(out.stamps.size() - 1) / span : 1.0;
  return out;
}

Result<CameraVideo> writeVideo(const CameraFrames& frames, const std::string& path) {
  CameraVideo v;
  v.topic = frames.topic;
  v.path = path;
  v.firstStamp = frames.stamps.front();
  v.rate = frames.rate;
  cv::VideoWriter writer;
  for (std::size_t i = 0; i < frames.images.size(); ++i) {
    const double stamp = frames.stamps[i];
    const cv::Mat image = cv::imdecode(frames.images[i], cv::IMREAD_COLOR);
    if (image.empty()) {
      return Error::format(v.topic + ": the frame at " + std::to_string(stamp) +
                           " s does not decode");
    }
    if (!writer.isOpened()) {
      v.width = image.cols;
      v.height = image.rows;
      if (!writer.open(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), v.rate,
                       cv::Size(v.width, v.height))) {
        return Error::io("cannot write the Motion-JPEG video " + path);
      }
    }
    if (image.cols != v.width || image.rows != v.height) {
      return Error::format(v.topic + ": the frames change size at " + std::to_string(stamp) + " s");
    }
    writer.write(image);
    ++v.frames;
  }
  writer.release();
  return v;
}

}  // namespace

Result<CameraFrames> loadCameraFrames(const std::string& bagPath, const std::string& topic) {
  auto bag = BagReader::open(bagPath);
  if (!bag) return bag.error();
  std::string use = topic;
  for (const auto& cam : images::cameraTopics(*bag)) {
    if (use.empty() && cam.type == "sensor_msgs/CompressedImage") use = cam.topic;
  }
  if (use.empty()) return Error::invalid(bagPath + " holds no sensor_msgs/CompressedImage topic");
  auto frames = readFrames(*bag, use);
  if (!frames) return frames.error();
  if (frames->images.empty()) return Error::invalid(bagPath + " has no frames on " + use);
  return frames;
}

Result<std::vector<CameraVideo>> writeCameraVideos(const std::string& bagPath,
                                                   const std::string& outDir,
                                                   const Progress& progress) {
  auto bag = BagReader::open(bagPath, progress);
  if (!bag) return bag.error();
  const auto cameras = images::cameraTopics(*bag);
  std::vector<CameraVideo> out;
  std::error_code ec;
  std::filesystem::create_directories(outDir, ec);
  for (const auto& cam : cameras) {
    if (cam.type != "sensor_msgs/CompressedImage") continue;
    if (progress.cancelled()) return Error::cancelled();
    auto frames = readFrames(*bag, cam.topic);
    if (!frames) return frames.error();
    if (frames->images.empty()) continue;
    auto video = writeVideo(*frames, outDir + "/" + cam.camera + ".avi");
    if (!video) return video.error();
    video->camera = cam.camera;
    out.push_back(*video);
  }
  if (out.empty()) return Error::invalid(bagPath + " holds no sensor_msgs/CompressedImage frames");
  return out;
}

}  // namespace traverse::devices
