#include "measure/Distances.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace traverse::measure {

double distance3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (b - a).norm(); }

double polylineLength(const std::vector<Eigen::Vector3d>& points) {
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

double heightDifference(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return b.z() - a.z();
}

std::optional<std::size_t> nearestWallLine(const std::vector<WallLine>& lines,
                                           const Eigen::Vector2d& pick, double maxDistance) {
  std::optional<std::size_t> best;
  double bestDistance = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const double d = lines[i].segmentDistance(pick);
    if (d <= maxDistance && d < bestDistance) {
      bestDistance = d;
      best = i;
    }
  }
  return best;
}

double pointToWall(const WallLine& line, const Eigen::Vector2d& point) {
  return std::abs(line.signedDistance(point));
}

Result<WallDistance> wallToWall(const std::vector<WallLine>& lines, const Eigen::Vector2d& pickA,
                                const Eigen::Vector2d& pickB, double maxPickDistance) {
  const auto describe = [](const Eigen::Vector2d& p) {
    std::ostringstream s;
    s.precision(3);
    s << std::fixed << "(" << p.x() << ", " << p.y() << ")";
    return s.str();
  };
  const auto a = nearestWallLine(lines, pickA, maxPickDistance);
  if (!a) return Error::invalid("no wall line within " + std::to_string(maxPickDistance) +
                                " m of the first pick " + describe(pickA));
  const auto b = nearestWallLine(lines, pickB, maxPickDistance);
  if (!b) return Error::invalid("no wall line within " + std::to_string(maxPickDistance) +
                                " m of the second pick " + describe(pickB));
  if (*a == *b) return Error::invalid("both picks are on the same wall line");
  WallDistance r;
  r.lineA = *a;
  r.lineB = *b;
  const WallLine& la = lines[*a];
  const WallLine& lb = lines[*b];
  r.footA = la.project(pickA);
  r.footB = lb.project(pickB);
  r.distance = 0.5 * (pointToWall(lb, r.footA) + pointToWall(la, r.footB));
  const double c = std::min(1.0, std::abs(la.direction.dot(lb.direction)));
  r.angleDeg = std::acos(c) * 180.0 / M_PI;
  return r;
}

}  // namespace traverse::measure
