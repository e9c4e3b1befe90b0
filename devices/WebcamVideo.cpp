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

struct Frame {
  double stamp = 0.0;
  std::vector<std::uint8_t> jpeg;
};

Result<std::vector<Frame>> readFrames(const BagReader& bag, const std::string& topic) {
  std::vector<Frame> frames;
  BagQuery q;
  q.topics = {topic};
  auto st = bag.read(q, [&](const BagMessageView& m) -> Status {
    auto image = ros::decode<msg::CompressedImage>(m.data, m.size);
    if (!image) return Error::format(topic + ": " + image.error().message);
    frames.push_back({image->header.stamp.toSec(), std::move(image->data)});
    return {};
  });
  if (!st) return st.error();
  std::stable_sort(frames.begin(), frames.end(),
                   [](const Frame& a, const Frame& b) { return a.stamp < b.stamp; });
  return frames;
}

Result<CameraVideo> writeVideo(const std::vector<Frame>& frames, const std::string& topic,
                               const std::string& path) {
  CameraVideo v;
  v.topic = topic;
  v.path = path;
  v.firstStamp = frames.front().stamp;
  const double span = frames.back().stamp - frames.front().stamp;
  v.rate = frames.size() > 1 && span > 0 ? static_cast<double>(frames.size() - 1) / span : 1.0;
  cv::VideoWriter writer;
  for (const auto& f : frames) {
    const cv::Mat image = cv::imdecode(f.jpeg, cv::IMREAD_COLOR);
    if (image.empty()) {
      return Error::format(topic + ": the frame at " + std::to_string(f.stamp) + " s does not decode");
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
      return Error::format(topic + ": the frames change size at " + std::to_string(f.stamp) + " s");
    }
    writer.write(image);
    ++v.frames;
  }
  writer.release();
  return v;
}

}  // namespace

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
    if (frames->empty()) continue;
    auto video = writeVideo(*frames, cam.topic, outDir + "/" + cam.camera + ".avi");
    if (!video) return video.error();
    out.push_back(*video);
  }
  if (out.empty()) return Error::invalid(bagPath + " holds no sensor_msgs/CompressedImage frames");
  return out;
}

}  // namespace traverse::devices
