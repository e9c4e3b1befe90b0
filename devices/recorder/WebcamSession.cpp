#include "devices/recorder/WebcamSession.hpp"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

#include "io/messages/RosSerialization.hpp"

namespace traverse::devices {

using nlohmann::json;

std::string webcamTopic(const std::string& name) {
  return "/camera/" + name + "/image_raw/compressed";
}

std::string defaultWebcamName(std::size_t index) {
  return index == 0 ? "front" : index == 1 ? "back" : "camera" + std::to_string(index + 1);
}

bool isWebcamName(const std::string& name) {
  return !name.empty() && std::isalpha(static_cast<unsigned char>(name[0])) &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
         });
}

Status validateWebcams(const RecorderSettings& settings) {
  const auto& webcams = settings.webcams;
  for (std::size_t i = 0; i < webcams.size(); ++i) {
    if (webcams[i].source.empty()) return Error::invalid("a webcam needs a device, file or URL");
    if (!isWebcamName(webcams[i].name)) {
      return Error::invalid("the webcam name '" + webcams[i].name +
                            "' is not letters, digits and _ (front, back)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (webcams[j].name == webcams[i].name) {
        return Error::invalid("two webcams are named '" + webcams[i].name + "'");
      }
    }
  }
  if (settings.webcamQuality < 1 || settings.webcamQuality > 100) {
    return Error::invalid("the JPEG quality is 1 to 100");
  }
  return {};
}

Result<std::unique_ptr<WebcamSession>> WebcamSession::open(const RecorderSettings& settings,
                                                           std::size_t index) {
  const WebcamInput& input = settings.webcams.at(index);
  WebcamSettings ws;
  ws.source = input.source;
  ws.frameId = "camera_" + input.name;
  ws.jpegQuality = settings.webcamQuality;
  auto camera = Webcam::open(ws);
  if (!camera)
    return Error{camera.error().kind, "--webcam " + input.name + ": " + camera.error().message};
  return std::unique_ptr<WebcamSession>(new WebcamSession(input, std::move(*camera)));
}

WebcamSession::WebcamSession(WebcamInput input, std::unique_ptr<Webcam> camera)
    : input_(std::move(input)), camera_(std::move(camera)), watch_("webcam_" + input_.name) {}

void WebcamSession::attach(SessionBag& bag) {
  bag_ = &bag;
  const auto& type = ros::typeInfo<msg::CompressedImage>();
  conn_ = bag.addConnection(webcamTopic(input_.name), type.type, type.md5sum, type.definition);
}

void WebcamSession::start(json& started) {
  started[watch_.name] = input_.source;
  camera_->start();
}

Result<bool> WebcamSession::pump(std::chrono::milliseconds wait) {
  return drainQueue(camera_->queue(), wait, [this](const auto& x) { return onFrame(x); });
}

Status WebcamSession::onFrame(const WebcamFrame& f) {
  TRAVERSE_TRY(bag_->arrived(
      watch_,
      [&] {
        return json{{"source", input_.source},
                    {"backend", camera_->backend()},
                    {"width", f.width},
                    {"height", f.height},
                    {"rate", camera_->rate()}};
      },
      f.arrival));
  if (!bag_->pausedAt(f.arrival)) ++frames_;
  return bag_->write(conn_, f.arrival, ros::encode(f.image));
}

Status WebcamSession::watch() {
  while (auto e = camera_->events().pop(std::chrono::milliseconds(0))) {
    bag_->progress().warn(watch_.name + ": " + e->detail);
    TRAVERSE_TRY(bag_->event({{"device", watch_.name}, {"event", e->event}, {"detail", e->detail}},
                             e->time));
  }
  auto drops = [&](std::size_t total, std::size_t& seen, const char* stage) -> Status {
    if (total > seen) {
      bag_->progress().warn(watch_.name + ": " + std::to_string(total - seen) +
                            " frame(s) dropped: the " + stage + "'s queue was full");
    }
    return bag_->countGrew(total, seen,
                           {{"device", watch_.name}, {"event", "queue_drops"}, {"stage", stage}});
  };
  TRAVERSE_TRY(drops(camera_->captureDrops(), captureDropsSeen_, "encoder"));
  TRAVERSE_TRY(drops(camera_->queue().drops(), queueDropsSeen_, "recorder"));
  TRAVERSE_TRY(bag_->countGrew(camera_->badFrames(), badSeen_,
                               {{"device", watch_.name}, {"event", "bad_frames"}}));
  auto quiet = bag_->silence(watch_);
  if (!quiet) return quiet.error();
  return {};
}

std::string WebcamSession::notHeardFrom() const {
  return watch_.connected ? "" : watch_.name + ": no frames from " + input_.source + " yet";
}

void WebcamSession::addTotals(RecordReport& report) const {
  RecordedCamera c;
  c.name = input_.name;
  c.source = input_.source;
  c.topic = webcamTopic(input_.name);
  c.frames = frames_;
  c.grabbed = camera_->grabbed();
  c.drops = camera_->captureDrops() + camera_->queue().drops();
  c.badFrames = camera_->badFrames();
  c.openings = camera_->openings();
  c.width = camera_->width();
  c.height = camera_->height();
  c.rate = camera_->rate();
  report.queueDrops += c.drops;
  report.cameras.push_back(c);
}

}  // namespace traverse::devices
