// Reading a rover-2d recording: the two LaserScan topics, the odometry and rig.json.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"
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

Eigen::Isometry3d defaultVertical() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(0.10, 0.0, -0.05));
  T.rotate(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()));
  return T;
}

Result<Eigen::Isometry3d> frameOf(const nlohmann::json& rig, const std::string& frame,
                                  const std::string& path) {
  for (const auto& f : rig.at("frames")) {
    if (f.at("frame").get<std::string>() != frame) continue;
    const auto& p = f.at("parentFromFrame");
    const auto t = p.at("translation").get<std::vector<double>>();
    const auto q = p.at("quaternion").get<std::vector<double>>();
    if (t.size() != 3 || q.size() != 4) break;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(Eigen::Vector3d(t[0], t[1], t[2]));
    T.rotate(Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized());
    return T;
  }
  return Error::format(path + ": no valid frame " + frame + " in its frames list");
}

Status readExtrinsics(const SlamConfig& c, RoverInput& in, const Progress& progress) {
  const auto path = (std::filesystem::path(c.bagPath).parent_path() / "rig.json").string();
  if (!std::filesystem::exists(path)) {
    progress.warn(fileName(c.bagPath) + " has no rig.json beside it: the vertical scanner's "
                  "extrinsics are the seed-003 build's (0.10, 0, -0.05) m, -90 deg about y");
    in.horizontalFromVertical = defaultVertical();
    in.extrinsicsSource = "seed-003 build default";
    return {};
  }
  std::ifstream f(path);
  const auto rig = nlohmann::json::parse(f, nullptr, false);
  if (rig.is_discarded() || !rig.contains("frames")) {
    return Error::format(path + ": not a rig description (JSON with a frames list)");
  }
  try {
    auto h = frameOf(rig, "laser_horizontal", path);
    auto v = frameOf(rig, "laser_vertical", path);
    if (!v) return v.error();
    in.horizontalFromVertical = (h ? *h : Eigen::Isometry3d::Identity()).inverse() * *v;
  } catch (const nlohmann::json::exception&) {
    return Error::format(path + ": a frame's translation or quaternion is malformed");
  }
  in.extrinsicsSource = path;
  return {};
}

bool selected(const std::vector<SlamInterval>& intervals, double t) {
  if (intervals.empty()) return true;
  for (const auto& i : intervals) {
    if (t >= i.from && t < i.to) return true;
  }
  return false;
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
  TRAVERSE_TRY(readExtrinsics(c, in, progress));
  for (const auto& i : c.intervals) {
    if (i.from > in.recordingDuration) {
      return Error::invalid("interval " + std::to_string(i.from) + ":" + std::to_string(i.to) +
                            " starts after the end of " + name);
    }
  }
  BagQuery q;
  q.topics = {in.horizontalTopic, in.verticalTopic, in.odometryTopic};
  auto st = bag.read(q, [&](const BagMessageView& m) -> Status {
    const auto& topic = m.connection->topic;
    if (topic == in.odometryTopic) {
      auto od = ros::decode<msg::Odometry>(m.data, m.size);
      if (!od) return Error::format(name + ": an odometry message is malformed");
      const auto& qo = od->orientation;
      const double yaw = std::atan2(2 * (qo.w * qo.z + qo.x * qo.y),
                                    1 - 2 * (qo.y * qo.y + qo.z * qo.z));
      in.odometry.push_back({od->header.stamp.toSec(), {od->position.x, od->position.y, yaw}});
      return {};
    }
    auto ls = ros::decode<msg::LaserScan>(m.data, m.size);
    if (!ls) return Error::format(name + ": a LaserScan on " + topic + " is malformed");
    Scan s;
    s.stamp = ls->header.stamp.toSec();
    if (!selected(c.intervals, s.stamp - in.recordingStart)) return {};
    s.angleMin = ls->angleMin;
    s.angleIncrement = ls->angleIncrement;
    s.timeIncrement = ls->timeIncrement;
    s.rangeMin = ls->rangeMin;
    s.rangeMax = ls->rangeMax;
    s.ranges = std::move(ls->ranges);
    (topic == in.horizontalTopic ? in.horizontal : in.vertical).push_back(std::move(s));
    return {};
  }, progress.child(0.1, 1.0));
  if (!st) return st.error();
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
