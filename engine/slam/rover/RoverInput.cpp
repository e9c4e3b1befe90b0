// Reading a rover-2d recording: the two LaserScan topics, the odometry and the vertical
// scanner's extrinsics (RoverExtrinsics.hpp).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"
#include "slam/rover/RoverExtrinsics.hpp"
#include "slam/rover/RoverInternal.hpp"

namespace traverse::slam::rover::internal {
namespace {

constexpr const char* kScanType = "sensor_msgs/LaserScan";
constexpr const char* kOdomType = "nav_msgs/Odometry";

std::string fileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

Result<std::string> topicNamed(const BagReader& bag, const std::string& name,
                               const std::string& type, const std::string& hint) {
  std::vector<std::string> found;
  for (const auto& t : bag.info().topics) {
    if (t.type == type && (hint.empty() || t.topic.find(hint) != std::string::npos)) {
      found.push_back(t.topic);
    }
  }
  if (found.size() == 1) return found.front();
  const std::string what = type + (hint.empty() ? "" : " topic named *" + hint + "*");
  if (found.empty()) return Error::unsupported(name + " has no " + what + " (rover-2d profile)");
  return Error::invalid(name + " has several " + what + " topics: choose one with --topic");
}

bool selected(const std::vector<SlamInterval>& intervals, double t) {
  if (intervals.empty()) return true;
  for (const auto& i : intervals) {
    if (t >= i.from && t < i.to) return true;
  }
  return false;
}

// The topics of tf2_msgs/TFMessage (or ROS1 tf's tf/tfMessage, the same layout).
std::set<std::string> tfTopics(const BagReader& bag) {
  std::set<std::string> out;
  for (const auto& t : bag.info().topics) {
    if (t.type == "tf2_msgs/TFMessage" || t.type == "tf/tfMessage") out.insert(t.topic);
  }
  return out;
}

bool isTfStatic(const std::string& topic) {
  const std::string suffix = "tf_static";
  return topic.size() >= suffix.size() &&
         topic.compare(topic.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// What one pass over the bag gathers besides the scans and the odometry.
struct Gathered {
  std::set<std::string> tfTopics;
  StaticTransforms tf;
  std::size_t badTf = 0;
  std::optional<std::string> horizontalFrame, verticalFrame;  // the first scans' frame_ids
};

Status addScan(const BagMessageView& m, const SlamConfig& c, const std::string& name,
               RoverInput& in, Gathered& g) {
  const auto& topic = m.connection->topic;
  auto ls = ros::decode<msg::LaserScan>(m.data, m.size);
  if (!ls) return Error::format(name + ": a LaserScan on " + topic + " is malformed");
  const bool horizontal = topic == in.horizontalTopic;
  auto& frame = horizontal ? g.horizontalFrame : g.verticalFrame;
  if (!frame && !ls->header.frameId.empty()) frame = ls->header.frameId;
  Scan s;
  s.stamp = ls->header.stamp.toSec();
  if (!selected(c.intervals, s.stamp - in.recordingStart)) return {};
  s.angleMin = ls->angleMin;
  s.angleIncrement = ls->angleIncrement;
  s.timeIncrement = ls->timeIncrement;
  s.rangeMin = ls->rangeMin;
  s.rangeMax = ls->rangeMax;
  s.ranges = std::move(ls->ranges);
  (horizontal ? in.horizontal : in.vertical).push_back(std::move(s));
  return {};
}

Status addMessage(const BagMessageView& m, const SlamConfig& c, const std::string& name,
                  RoverInput& in, Gathered& g) {
  const auto& topic = m.connection->topic;
  if (g.tfTopics.count(topic)) {
    auto tf = ros::decode<msg::TFMessage>(m.data, m.size);
    if (tf) g.tf.add(*tf, isTfStatic(topic));
    g.badTf += tf ? 0 : 1;
    return {};
  }
  if (topic != in.odometryTopic) return addScan(m, c, name, in, g);
  auto od = ros::decode<msg::Odometry>(m.data, m.size);
  if (!od) return Error::format(name + ": an odometry message is malformed");
  const auto& qo = od->orientation;
  const double yaw =
      std::atan2(2 * (qo.w * qo.z + qo.x * qo.y), 1 - 2 * (qo.y * qo.y + qo.z * qo.z));
  in.odometry.push_back({od->header.stamp.toSec(), {od->position.x, od->position.y, yaw}});
  return {};
}

// The extrinsics once the bag has been read: the scans' frames, then chooseExtrinsics.
Status setExtrinsics(const SlamConfig& c, const std::optional<std::vector<FrameLink>>& rig,
                     const Gathered& g, RoverInput& in, const Progress& progress) {
  const std::string name = fileName(c.bagPath);
  if (g.badTf > 0) {
    progress.warn(name + ": " + std::to_string(g.badTf) + " malformed tf message(s) ignored");
  }
  ScannerFrames frames;
  if (g.horizontalFrame) frames.horizontal = *g.horizontalFrame;
  if (g.verticalFrame) frames.vertical = *g.verticalFrame;
  auto e = chooseExtrinsics(c, rig, frames, g.tf, progress);
  if (!e) return e.error();
  in.horizontalFrame = frames.horizontal;
  in.verticalFrame = frames.vertical;
  in.horizontalFromVertical = e->horizontalFromVertical;
  in.extrinsicsSource = e->source;
  in.extrinsicsWarnings = e->warnings;
  return {};
}

}  // namespace

Pose2 odometryAt(const std::vector<OdomSample>& odom, double t) {
  if (odom.empty()) return {};
  if (t <= odom.front().time) return odom.front().pose;
  if (t >= odom.back().time) return odom.back().pose;
  const auto it = std::lower_bound(odom.begin(), odom.end(), t,
                                   [](const OdomSample& s, double v) { return s.time < v; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double f = (t - a.time) / std::max(1e-12, b.time - a.time);
  const double dyaw = std::atan2(std::sin(b.pose.yaw - a.pose.yaw),
                                 std::cos(b.pose.yaw - a.pose.yaw));
  return {a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
          a.pose.yaw + f * dyaw};
}

Result<RoverInput> readRoverInput(const SlamConfig& c, const Progress& progress) {
  const auto name = fileName(c.bagPath);
  std::optional<std::vector<FrameLink>> rig;  // an explicit rig file fails before the bag
  if (!c.rigPath.empty()) {
    auto links = readRigFile(c.rigPath);
    if (!links) return links.error();
    rig = std::move(*links);
  }
  auto opened = BagReader::open(c.bagPath, progress.child(0.0, 0.1));
  if (!opened) return opened.error();
  const BagReader& bag = *opened;
  RoverInput in;
  auto h = c.topic.empty() ? topicNamed(bag, name, kScanType, "horizontal")
                           : topicNamed(bag, name, kScanType, c.topic);
  if (!h) return h.error();
  auto v = topicNamed(bag, name, kScanType, "vertical");
  if (!v) return v.error();
  auto o = topicNamed(bag, name, kOdomType, "");
  if (!o) return o.error();
  in.horizontalTopic = *h;
  in.verticalTopic = *v;
  in.odometryTopic = *o;
  in.recordingStart = bag.info().start.toSec();
  in.recordingDuration = bag.info().duration();
  in.intervals = c.intervals;
  for (const auto& i : c.intervals) {
    if (i.from > in.recordingDuration) {
      return Error::invalid("interval " + std::to_string(i.from) + ":" + std::to_string(i.to) +
                            " starts after the end of " + name);
    }
  }
  Gathered g;
  if (!rig) g.tfTopics = tfTopics(bag);  // an explicit rig file needs no tf
  BagQuery q;
  q.topics = {in.horizontalTopic, in.verticalTopic, in.odometryTopic};
  q.topics.insert(g.tfTopics.begin(), g.tfTopics.end());
  auto st = bag.read(
      q, [&](const BagMessageView& m) { return addMessage(m, c, name, in, g); },
      progress.child(0.1, 1.0));
  if (!st) return st.error();
  TRAVERSE_TRY(setExtrinsics(c, rig, g, in, progress));
  auto byStamp = [](const auto& a, const auto& b) { return a.stamp < b.stamp; };
  std::stable_sort(in.horizontal.begin(), in.horizontal.end(), byStamp);
  std::stable_sort(in.vertical.begin(), in.vertical.end(), byStamp);
  std::stable_sort(in.odometry.begin(), in.odometry.end(),
                   [](const OdomSample& a, const OdomSample& b) { return a.time < b.time; });
  if (in.horizontal.size() < 2) {
    return Error::invalid(name + ": fewer than two horizontal scans in the selected intervals");
  }
  if (in.odometry.size() < 2) return Error::invalid(name + ": fewer than two odometry messages");
  return in;
}

}  // namespace traverse::slam::rover::internal
