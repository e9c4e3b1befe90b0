#include "core/Trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace traverse {

Eigen::Isometry3d StampedPose::transform() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation.normalized().toRotationMatrix();
  T.translation() = translation;
  return T;
}

StampedPose StampedPose::fromTransform(double time, const Eigen::Isometry3d& T_world_sensor) {
  StampedPose p;
  p.time = time;
  p.translation = T_world_sensor.translation();
  p.rotation = Eigen::Quaterniond(T_world_sensor.rotation()).normalized();
  return p;
}

Trajectory::Trajectory(std::vector<StampedPose> poses) : poses_(std::move(poses)) {
  std::stable_sort(poses_.begin(), poses_.end(),
                   [](const StampedPose& a, const StampedPose& b) { return a.time < b.time; });
}

void Trajectory::add(const StampedPose& pose) {
  if (poses_.empty() || poses_.back().time <= pose.time) {
    poses_.push_back(pose);
    return;
  }
  auto it = std::upper_bound(poses_.begin(), poses_.end(), pose.time,
                             [](double t, const StampedPose& p) { return t < p.time; });
  poses_.insert(it, pose);
}

double Trajectory::startTime() const { return poses_.empty() ? 0.0 : poses_.front().time; }
double Trajectory::endTime() const { return poses_.empty() ? 0.0 : poses_.back().time; }

double Trajectory::pathLength() const {
  double length = 0.0;
  for (std::size_t i = 1; i < poses_.size(); ++i) {
    length += (poses_[i].translation - poses_[i - 1].translation).norm();
  }
  return length;
}

Result<StampedPose> Trajectory::at(double t) const {
  if (poses_.empty()) return Error::invalid("the trajectory is empty");
  if (t < startTime() || t > endTime()) {
    std::ostringstream msg;
    msg << std::setprecision(12) << "time " << t << " s is outside the trajectory ["
        << startTime() << ", " << endTime() << "] s";
    return Error::invalid(msg.str());
  }
  auto hi = std::lower_bound(poses_.begin(), poses_.end(), t,
                             [](const StampedPose& p, double v) { return p.time < v; });
  if (hi == poses_.begin()) return *hi;
  auto lo = hi - 1;
  const double span = hi->time - lo->time;
  const double a = span > 0.0 ? (t - lo->time) / span : 0.0;
  StampedPose p;
  p.time = t;
  p.translation = (1.0 - a) * lo->translation + a * hi->translation;
  p.rotation = lo->rotation.slerp(a, hi->rotation).normalized();
  return p;
}

namespace {

Error lineError(const std::string& path, int line, const std::string& what) {
  return Error::format(path + ":" + std::to_string(line) + ": " + what);
}

bool isBlankOrComment(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

}  // namespace

Result<Trajectory> readTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error::io("cannot open trajectory file '" + path + "'");
  std::vector<StampedPose> poses;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (isBlankOrComment(line)) continue;
    std::istringstream ss(line);
    double v[8];
    for (double& x : v) {
      if (!(ss >> x)) return lineError(path, lineNo, "expected 8 numbers 't tx ty tz qx qy qz qw'");
    }
    StampedPose p;
    p.time = v[0];
    p.translation = {v[1], v[2], v[3]};
    p.rotation = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);
    if (std::abs(p.rotation.norm() - 1.0) > 1e-3) {
      return lineError(path, lineNo, "quaternion is not of unit length");
    }
    p.rotation.normalize();
    poses.push_back(p);
  }
  return Trajectory(std::move(poses));
}

Status writeTum(const std::string& path, const Trajectory& trajectory) {
  const std::string tmp = path + ".part";
  {
    std::ofstream out(tmp);
    if (!out) return Error::io("cannot write trajectory file '" + path + "'");
    out << "# timestamp tx ty tz qx qy qz qw\n" << std::fixed;
    for (const auto& p : trajectory.poses()) {
      const auto& q = p.rotation;
      out << std::setprecision(9) << p.time << ' ' << std::setprecision(6) << p.translation.x()
          << ' ' << p.translation.y() << ' ' << p.translation.z() << ' ' << std::setprecision(9)
          << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
    }
    if (!out) return Error::io("writing '" + path + "' failed (disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    return Error::io("cannot move '" + tmp + "' to '" + path + "'");
  }
  return {};
}

Result<Trajectory> readKitti(const std::string& path, const std::string& timesPath,
                             double period) {
  std::ifstream in(path);
  if (!in) return Error::io("cannot open trajectory file '" + path + "'");
  std::vector<double> times;
  if (!timesPath.empty()) {
    std::ifstream tin(timesPath);
    if (!tin) return Error::io("cannot open times file '" + timesPath + "'");
    double t;
    while (tin >> t) times.push_back(t);
  }
  std::vector<StampedPose> poses;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (isBlankOrComment(line)) continue;
    std::istringstream ss(line);
    Eigen::Matrix<double, 3, 4, Eigen::RowMajor> m;
    for (int k = 0; k < 12; ++k) {
      if (!(ss >> m.data()[k])) return lineError(path, lineNo, "expected 12 numbers (3x4 matrix)");
    }
    const std::size_t i = poses.size();
    if (!timesPath.empty() && i >= times.size()) {
      return Error::format("'" + timesPath + "' has fewer times than '" + path + "' has poses");
    }
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.matrix().topRows<3>() = m;
    const double t = timesPath.empty() ? static_cast<double>(i) * period : times[i];
    poses.push_back(StampedPose::fromTransform(t, T));
  }
  return Trajectory(std::move(poses));
}

Status writeKitti(const std::string& path, const Trajectory& trajectory,
                  const std::string& timesPath) {
  std::ofstream out(path);
  if (!out) return Error::io("cannot write trajectory file '" + path + "'");
  out << std::scientific << std::setprecision(9);
  for (const auto& p : trajectory.poses()) {
    const Eigen::Matrix4d m = p.transform().matrix();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) out << m(r, c) << ((r == 2 && c == 3) ? '\n' : ' ');
    }
  }
  if (!out) return Error::io("writing '" + path + "' failed (disk full?)");
  if (!timesPath.empty()) {
    std::ofstream tout(timesPath);
    if (!tout) return Error::io("cannot write times file '" + timesPath + "'");
    tout << std::fixed << std::setprecision(9);
    for (const auto& p : trajectory.poses()) tout << p.time << '\n';
  }
  return {};
}

}  // namespace traverse
