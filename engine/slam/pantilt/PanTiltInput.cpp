// Reading a static-pantilt recording: station clouds and dead-reckoned odometry.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "io/bag/BagReader.hpp"
#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"
#include "slam/pantilt/PanTilt.hpp"

namespace traverse::slam::pantilt {
namespace {

constexpr const char* kCloudType = "sensor_msgs/PointCloud2";
constexpr const char* kOdometryType = "nav_msgs/Odometry";
constexpr const char* kStringType = "std_msgs/String";
constexpr double kPi = 3.14159265358979323846;

struct OdomSample {
  double stamp = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // T_odom_pantilt
};

struct RawCloud {
  double stamp = 0.0, received = 0.0;
  PointCloud cloud;
};

Eigen::Isometry3d planar(double x, double y, double yawRad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yawRad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

Result<std::string> cloudTopic(const BagReader& bag, const SlamConfig& c,
                               const std::string& name) {
  std::vector<std::string> clouds;
  for (const auto& t : bag.info().topics) {
    if (t.type != kCloudType) continue;
    if (!c.topic.empty() && t.topic == c.topic) return t.topic;
    clouds.push_back(t.topic);
  }
  if (!c.topic.empty()) return Error::invalid(name + " has no PointCloud2 topic " + c.topic);
  if (clouds.size() == 1) return clouds.front();
  if (clouds.empty()) return Error::unsupported(name + " has no PointCloud2 topic of scans");
  return Error::invalid(name + " holds several PointCloud2 topics; name the scans with --topic");
}

// The odometry topic: nav_msgs/Odometry first, else a String topic of "O,cm,deg" packets.
std::pair<std::string, std::string> odometryTopic(const BagReader& bag) {
  for (const auto& t : bag.info().topics) {
    if (t.type == kOdometryType) return {t.topic, t.type};
  }
  for (const auto& t : bag.info().topics) {
    if (t.type == kStringType && t.topic.find("odom") != std::string::npos) {
      return {t.topic, t.type};
    }
  }
  return {};
}

// std_msgs/String "O,<distance cm>,<angle deg>" (seed 001 Sec. 3.2).
bool parsePacket(const std::uint8_t* data, std::size_t size, double& metres, double& deg) {
  const auto line = ros::decodeString(data, size);
  double cm = 0;
  if (!line || std::sscanf(line->c_str(), "O,%lf,%lf", &cm, &deg) != 2) return false;
  metres = cm / 100.0;
  return std::isfinite(metres) && std::isfinite(deg);
}

Eigen::Isometry3d odomAt(const std::vector<OdomSample>& odom, double t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (const auto& o : odom) {
    if (o.stamp > t + 1e-6) break;
    pose = o.pose;
  }
  return pose;
}

bool moved(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Isometry3d d = a.inverse() * b;
  return d.translation().norm() > 0.01 ||
         Eigen::AngleAxisd(d.linear()).angle() > 0.5 * kPi / 180.0;
}

bool selected(const SlamConfig& c, double fromStart) {
  if (c.intervals.empty()) return true;
  for (const auto& i : c.intervals) {
    if (fromStart >= i.from && fromStart <= i.to) return true;
  }
  return false;
}

}  // namespace

Result<StationInput> readStations(const SlamConfig& c, const Progress& progress) {
  const std::string name = std::filesystem::path(c.bagPath).filename().string();
  auto bag = BagReader::open(c.bagPath, progress.child(0.0, 0.1));
  if (!bag) return bag.error();
  StationInput in;
  auto topic = cloudTopic(*bag, c, name);
  if (!topic) return topic.error();
  in.topic = *topic;
  const auto [odomTopic, odomType] = odometryTopic(*bag);
  in.odometryTopic = odomTopic;
  in.recordingStart = bag->info().start.toSec();
  in.recordingDuration = bag->info().duration();

  std::vector<OdomSample> odom;
  std::vector<RawCloud> clouds;
  double x = 0, y = 0;  // packet dead reckoning
  BagQuery q;
  q.topics = {in.topic};
  if (!odomTopic.empty()) q.topics.insert(odomTopic);
  auto st = bag->read(q, [&](const BagMessageView& m) -> Status {
    if (progress.cancelled()) return Error::cancelled();
    if (m.connection->topic == in.topic) {
      auto msg = ros::decode<msg::PointCloud2>(m.data, m.size);
      if (!msg) {
        progress.warn(name + ": a scan at " + std::to_string(m.time.toSec()) +
                      " s is skipped (" + msg.error().message + ")");
        return Status::success();
      }
      auto cloud = ros::toPointCloud(*msg);
      if (!cloud) return Error::format(name + ": " + cloud.error().message);
      clouds.push_back({msg->header.stamp.toSec(), m.time.toSec(), std::move(*cloud)});
    } else if (odomType == kOdometryType) {
      auto o = ros::decode<msg::Odometry>(m.data, m.size);
      if (!o) return Error::format(name + ": odometry at " + std::to_string(m.time.toSec()) +
                                   " s: " + o.error().message);
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      const auto& r = o->orientation;
      T.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
      T.translation() = Eigen::Vector3d(o->position.x, o->position.y, o->position.z);
      odom.push_back({o->header.stamp.toSec(), T});
    } else {
      double d = 0, a = 0;
      if (!parsePacket(m.data, m.size, d, a)) {
        progress.warn(name + ": an odometry packet at " + std::to_string(m.time.toSec()) +
                      " s is not 'O,cm,deg' and is skipped");
        return Status::success();
      }
      x += d * std::cos(a * kPi / 180.0);
      y += d * std::sin(a * kPi / 180.0);
      odom.push_back({m.time.toSec(), planar(x, y, a * kPi / 180.0)});
    }
    return Status::success();
  }, progress.child(0.1, 1.0));
  if (!st) return st.error();
  if (clouds.empty()) return Error::format(name + ": topic " + in.topic + " holds no scans");

  const float min2 = static_cast<float>(c.minRange * c.minRange);
  const float max2 = static_cast<float>(c.maxRange * c.maxRange);
  for (const auto& raw : clouds) {
    if (!selected(c, raw.stamp - in.recordingStart)) continue;
    const Eigen::Isometry3d pose = odomAt(odom, raw.stamp);
    if (in.stations.empty() || moved(in.stations.back().odomPose, pose)) {
      StationScan s;
      s.start = raw.stamp;
      s.odomPose = pose;
      in.stations.push_back(std::move(s));
    }
    auto& s = in.stations.back();
    s.end = raw.received;
    ++s.messages;
    const Eigen::Vector3d o = raw.cloud.origin;
    for (std::size_t i = 0; i < raw.cloud.size(); ++i) {
      const Eigen::Vector3f p = (raw.cloud.positions[i].cast<double>() + o).cast<float>();
      const float r2 = p.squaredNorm();
      if (!(r2 >= min2 && r2 <= max2)) continue;
      s.points.push_back(p);
      s.intensity.push_back(raw.cloud.intensity.empty() ? 0.0f : raw.cloud.intensity[i]);
    }
  }
  if (in.stations.empty()) return Error::invalid(name + ": no scan lies in the intervals");
  return in;
}

}  // namespace traverse::slam::pantilt
