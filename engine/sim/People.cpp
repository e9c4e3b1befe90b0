#include "sim/People.hpp"

#include <cmath>

namespace traverse::sim {
namespace {

// The polyline walked: the waypoints, closed when looping.
std::vector<Eigen::Vector2d> walkedLine(const Person& p) {
  std::vector<Eigen::Vector2d> line = p.path;
  if (p.loop && (line.back() - line.front()).norm() > 1e-9) line.push_back(line.front());
  return line;
}

double lineLength(const std::vector<Eigen::Vector2d>& line) {
  double length = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) length += (line[i] - line[i - 1]).norm();
  return length;
}

// Position and direction `s` metres along `line` (0 <= s <= its length).
PersonPose along(const std::vector<Eigen::Vector2d>& line, double s) {
  PersonPose pose;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector2d d = line[i] - line[i - 1];
    const double length = d.norm();
    if (length < 1e-12) continue;
    pose.heading = d / length;
    pose.position = line[i - 1] + pose.heading * std::min(s, length);
    if (s <= length) return pose;
    s -= length;
  }
  return pose;
}

}  // namespace

double personPeriodLength(const Person& person) {
  const double length = lineLength(walkedLine(person));
  return person.loop ? length : 2.0 * length;
}

PersonPose personPose(const Person& person, double t) {
  const auto line = walkedLine(person);
  const double length = lineLength(line);
  const double period = person.loop ? length : 2.0 * length;
  if (!(period > 0)) return along(line, 0.0);
  double s = std::fmod(person.offset + person.speed * t, period);
  if (s < 0) s += period;
  if (person.loop || s <= length) return along(line, s);
  PersonPose back = along(line, period - s);  // on the way back
  back.heading = -back.heading;
  return back;
}

PersonHit Crowd::intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                           float minRange, float maxRange, double rosTime) const {
  PersonHit best;
  const double t = rosTime - timeOrigin;
  const Eigen::Vector3d o = origin.cast<double>(), d = direction.cast<double>();
  for (std::size_t i = 0; i < people.size(); ++i) {
    const Person& p = people[i];
    const double top = floorZ + p.height;
    const PersonPose pose = personPose(p, t);
    // Body frame: u along the heading (semi-axis depth/2), v across (width/2), scaled to a
    // unit circle.
    const Eigen::Vector2d h = pose.heading, n(-h.y(), h.x());
    const double au = 0.5 * p.depth, av = 0.5 * p.width;
    const Eigen::Vector2d rel = o.head<2>() - pose.position;
    const Eigen::Vector2d q(rel.dot(h) / au, rel.dot(n) / av);
    const Eigen::Vector2d e(d.head<2>().dot(h) / au, d.head<2>().dot(n) / av);
    const bool insideEllipse = q.squaredNorm() <= 1.0;
    if (insideEllipse && o.z() >= floorZ && o.z() <= top) continue;  // starts in the body
    double hitT = -1.0;
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    const double a = e.squaredNorm(), b = 2.0 * q.dot(e), c = q.squaredNorm() - 1.0;
    const double disc = b * b - 4.0 * a * c;
    if (a > 1e-12 && disc >= 0) {
      const double side = (-b - std::sqrt(disc)) / (2.0 * a);  // entering the side
      const double z = o.z() + side * d.z();
      if (side >= 0 && z >= floorZ && z <= top) {
        hitT = side;
        const Eigen::Vector2d g = q + side * e;  // unit circle point -> ellipse normal
        const Eigen::Vector2d world = (g.x() / au) * h + (g.y() / av) * n;
        normal = Eigen::Vector3d(world.x(), world.y(), 0.0).normalized();
      }
    }
    if (o.z() > top && d.z() < 0) {  // the head seen from above
      const double cap = (top - o.z()) / d.z();
      const Eigen::Vector2d g = q + cap * e;
      if (g.squaredNorm() <= 1.0 && (hitT < 0 || cap < hitT)) {
        hitT = cap;
        normal = Eigen::Vector3d::UnitZ();
      }
    }
    if (hitT < minRange || hitT > maxRange) continue;
    if (best.hit() && hitT >= best.distance) continue;
    best.distance = static_cast<float>(hitT);
    best.person = static_cast<int>(i);
    best.normal = normal.cast<float>();
  }
  return best;
}

bool Crowd::inside(const Eigen::Vector3d& point, double rosTime, double margin) const {
  const double t = rosTime - timeOrigin;
  for (const auto& p : people) {
    if (point.z() < floorZ - margin || point.z() > floorZ + p.height + margin) continue;
    const PersonPose pose = personPose(p, t);
    const Eigen::Vector2d rel = point.head<2>() - pose.position;
    const Eigen::Vector2d n(-pose.heading.y(), pose.heading.x());
    const double u = rel.dot(pose.heading) / (0.5 * p.depth + margin);
    const double v = rel.dot(n) / (0.5 * p.width + margin);
    if (u * u + v * v <= 1.0) return true;
  }
  return false;
}

}  // namespace traverse::sim
