#include "sim/People.hpp"

#include <cmath>

namespace traverse::sim {
namespace {

// Waypoint i of the polyline walked: the path, closed back to its start when looping
// (no copy: this runs for every ray and person).
std::size_t walkedCount(const Person& p) {
  const bool closes = p.loop && (p.path.back() - p.path.front()).norm() > 1e-9;
  return p.path.size() + (closes ? 1 : 0);
}
const Eigen::Vector2d& walked(const Person& p, std::size_t i) {
  return p.path[i % p.path.size()];
}

double lineLength(const Person& p) {
  double length = 0.0;
  for (std::size_t i = 1; i < walkedCount(p); ++i) length += (walked(p, i) - walked(p, i - 1)).norm();
  return length;
}

// Position and direction `s` metres along the walked line (0 <= s <= its length).
PersonPose along(const Person& p, double s) {
  PersonPose pose;
  for (std::size_t i = 1; i < walkedCount(p); ++i) {
    const Eigen::Vector2d d = walked(p, i) - walked(p, i - 1);
    const double length = d.norm();
    if (length < 1e-12) continue;
    pose.heading = d / length;
    pose.position = walked(p, i - 1) + pose.heading * std::min(s, length);
    if (s <= length) return pose;
    s -= length;
  }
  return pose;
}

}  // namespace

double personPeriodLength(const Person& person) {
  const double length = lineLength(person);
  return person.loop ? length : 2.0 * length;
}

PersonPose personPose(const Person& person, double t) {
  const double length = lineLength(person);
  const double period = person.loop ? length : 2.0 * length;
  if (!(period > 0)) return along(person, 0.0);
  double s = std::fmod(person.offset + person.speed * t, period);
  if (s < 0) s += period;
  if (person.loop || s <= length) return along(person, s);
  PersonPose back = along(person, period - s);  // on the way back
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
