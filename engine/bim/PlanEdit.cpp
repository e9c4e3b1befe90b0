#include "bim/PlanEdit.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bim/internal/PlanParts.hpp"

namespace traverse::bim {
namespace {

constexpr double kJoin = 1e-3;     // [m] wall ends this close are one corner
constexpr double kOnFace = 0.05;   // [m] a room vertex this close to a face lies on it
constexpr double kMinPart = 0.01;  // [m] the shortest wall an edit leaves
constexpr double kSlack = 1e-9;    // [m] rounding allowed at an opening's edges
constexpr double kMaxThickness = 2.0;

std::string metres(double v) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << v << " m";
  return s.str();
}

std::string wallName(std::size_t i) {
  return "wall " + std::to_string(i + 1);
}

Status checkWall(const FloorPlan& plan, std::size_t wall) {
  if (wall >= plan.walls.size()) {
    return Error::invalid("the plan has no " + wallName(wall) + " (it has " +
                          std::to_string(plan.walls.size()) + " walls)");
  }
  return Status::success();
}

Status checkOpeningIndex(const FloorPlan& plan, std::size_t wall, std::size_t opening) {
  TRAVERSE_TRY(checkWall(plan, wall));
  if (opening >= plan.walls[wall].openings.size()) {
    return Error::invalid(wallName(wall) + " has no opening " + std::to_string(opening + 1));
  }
  return Status::success();
}

// An opening's place along the wall: inside it and clear of the others (`skip` left out).
Status checkAlong(const Wall& w, const Opening& o, std::size_t skip) {
  if (!std::isfinite(o.offset) || o.offset < -kSlack || o.offset + o.width > w.length() + kSlack) {
    return Error::invalid("the opening (" + metres(o.offset) + " to " + metres(o.offset + o.width) +
                          ") does not lie inside the wall (0 to " + metres(w.length()) + ")");
  }
  for (std::size_t i = 0; i < w.openings.size(); ++i) {
    const Opening& other = w.openings[i];
    if (i == skip) continue;
    if (o.offset < other.offset + other.width - kSlack &&
        other.offset < o.offset + o.width - kSlack) {
      return Error::invalid("the opening would overlap the " +
                            std::string(openingKindName(other.kind)) + " at " +
                            metres(other.offset) + " along the wall");
    }
  }
  return Status::success();
}

void sortOpenings(Wall& w) {
  std::stable_sort(w.openings.begin(), w.openings.end(),
                   [](const Opening& a, const Opening& b) { return a.offset < b.offset; });
}

// Moves the room vertices on the faces of wall `w` (as it was) by `shift(side)` along its
// normal, side = +1 / -1 for the left / right face, and recomputes the moved rooms' figures.
template <class Shift>
void moveRoomFaces(std::vector<Room>& rooms, const Wall& w, Shift shift) {
  const Eigen::Vector2d u = w.direction();
  const Eigen::Vector2d n(-u.y(), u.x());
  const double reach = w.thickness + kOnFace;
  for (Room& r : rooms) {
    bool moved = false;
    for (Eigen::Vector2d& p : r.polygon) {
      const double s = (p - w.start).dot(u), d = (p - w.start).dot(n);
      if (s < -reach || s > w.length() + reach) continue;
      if (std::abs(std::abs(d) - w.thickness / 2) > kOnFace) continue;
      const double delta = shift(d < 0 ? -1.0 : 1.0);
      if (delta == 0.0) continue;
      p += delta * n;
      moved = true;
    }
    if (!moved) continue;
    r.area = std::abs(internal::polygonArea(r.polygon));
    r.perimeter = internal::polygonPerimeter(r.polygon);
  }
}

// Wall `j`'s ends on a corner of `moved` (as it was) follow it by `by`; its openings keep
// their place in the world.
Status followCorners(Wall& wj, std::size_t j, const Wall& moved, const Eigen::Vector2d& by) {
  const auto onCorner = [&](const Eigen::Vector2d& p) {
    return (p - moved.start).norm() < kJoin || (p - moved.end).norm() < kJoin;
  };
  const bool atStart = onCorner(wj.start), atEnd = onCorner(wj.end);
  if (!atStart && !atEnd) return Status::success();
  const Eigen::Vector2d u = wj.direction();
  if (atStart) {
    wj.start += by;
    for (Opening& o : wj.openings) o.offset -= by.dot(u);
  }
  if (atEnd) wj.end += by;
  if (wj.length() < kMinPart) {
    return Error::invalid("the move would shrink " + wallName(j) +
                          ", which is joined to it, to nothing");
  }
  for (const Opening& o : wj.openings) {
    if (o.offset < -kSlack || o.offset + o.width > wj.length() + kSlack) {
      return Error::invalid("the move would push a " + std::string(openingKindName(o.kind)) +
                            " out of " + wallName(j) + ", which is joined to it");
    }
  }
  return Status::success();
}

}  // namespace

Status moveWall(FloorPlan& plan, std::size_t wall, const Eigen::Vector2d& by) {
  TRAVERSE_TRY(checkWall(plan, wall));
  if (!by.allFinite()) return Error::invalid("the move is not a finite distance");
  FloorPlan next = plan;
  const Wall before = plan.walls[wall];
  for (std::size_t j = 0; j < next.walls.size(); ++j) {
    if (j != wall) TRAVERSE_TRY(followCorners(next.walls[j], j, before, by));
  }
  next.walls[wall].start += by;
  next.walls[wall].end += by;
  const Eigen::Vector2d u = before.direction();
  const Eigen::Vector2d n(-u.y(), u.x());
  const double across = by.dot(n);
  moveRoomFaces(next.rooms, before, [across](double) { return across; });
  plan = std::move(next);
  return Status::success();
}

Status splitWall(FloorPlan& plan, std::size_t wall, double at) {
  TRAVERSE_TRY(checkWall(plan, wall));
  const Wall& w = plan.walls[wall];
  if (!std::isfinite(at) || at < kMinPart || at > w.length() - kMinPart) {
    return Error::invalid(
        "a split point must lie inside the wall, at least 1 cm from its ends (0 to " +
        metres(w.length()) + ")");
  }
  for (const Opening& o : w.openings) {
    if (o.offset < at && at < o.offset + o.width) {
      return Error::invalid("the split point " + metres(at) + " lies in the " +
                            std::string(openingKindName(o.kind)) + " from " + metres(o.offset) +
                            " to " + metres(o.offset + o.width));
    }
  }
  Wall first = w, second = w;
  const Eigen::Vector2d p = w.start + at * w.direction();
  first.end = p;
  second.start = p;
  first.openings.clear();
  second.openings.clear();
  for (Opening o : w.openings) {
    if (o.offset + o.width <= at) {
      first.openings.push_back(o);
    } else {
      o.offset -= at;
      second.openings.push_back(o);
    }
  }
  plan.walls[wall] = std::move(first);
  plan.walls.insert(plan.walls.begin() + static_cast<std::ptrdiff_t>(wall) + 1, std::move(second));
  return Status::success();
}

Status setWallThickness(FloorPlan& plan, std::size_t wall, double thickness) {
  TRAVERSE_TRY(checkWall(plan, wall));
  if (!std::isfinite(thickness) || thickness <= 0 || thickness > kMaxThickness) {
    return Error::invalid("a wall's thickness must lie above 0 and at most " +
                          metres(kMaxThickness) + " (got " + metres(thickness) + ")");
  }
  Wall& w = plan.walls[wall];
  const double grow = (thickness - w.thickness) / 2;
  moveRoomFaces(plan.rooms, w, [grow](double side) { return side * grow; });
  w.thickness = thickness;
  w.thicknessAssumed = false;
  return Status::success();
}

Status addOpening(FloorPlan& plan, std::size_t wall, const Opening& opening, std::size_t* index) {
  TRAVERSE_TRY(checkWall(plan, wall));
  Wall& w = plan.walls[wall];
  if (!(opening.width > 0) || !(opening.height > 0) || !(opening.sill >= 0) ||
      !std::isfinite(opening.width + opening.height + opening.sill)) {
    return Error::invalid("an opening needs a width and a height above 0 and a sill of 0 or more");
  }
  if (opening.sill + opening.height > w.height + kSlack) {
    return Error::invalid("the opening's head (" + metres(opening.sill + opening.height) +
                          ") is above the wall's height (" + metres(w.height) + ")");
  }
  TRAVERSE_TRY(checkAlong(w, opening, w.openings.size()));
  w.openings.push_back(opening);
  sortOpenings(w);
  if (index != nullptr) {
    *index = static_cast<std::size_t>(
        std::find_if(w.openings.begin(), w.openings.end(),
                     [&](const Opening& o) { return o.offset == opening.offset; }) -
        w.openings.begin());
  }
  return Status::success();
}

Status moveOpening(FloorPlan& plan, std::size_t wall, std::size_t opening, double offset,
                   std::size_t* index) {
  TRAVERSE_TRY(checkOpeningIndex(plan, wall, opening));
  Wall& w = plan.walls[wall];
  Opening moved = w.openings[opening];
  moved.offset = offset;
  TRAVERSE_TRY(checkAlong(w, moved, opening));
  w.openings.erase(w.openings.begin() + static_cast<std::ptrdiff_t>(opening));
  w.openings.push_back(moved);
  sortOpenings(w);
  if (index != nullptr) {
    *index = static_cast<std::size_t>(
        std::find_if(w.openings.begin(), w.openings.end(),
                     [&](const Opening& o) { return o.offset == offset; }) -
        w.openings.begin());
  }
  return Status::success();
}

Status deleteOpening(FloorPlan& plan, std::size_t wall, std::size_t opening) {
  TRAVERSE_TRY(checkOpeningIndex(plan, wall, opening));
  auto& openings = plan.walls[wall].openings;
  openings.erase(openings.begin() + static_cast<std::ptrdiff_t>(opening));
  return Status::success();
}

Status renameRoom(FloorPlan& plan, std::size_t room, const std::string& name) {
  if (room >= plan.rooms.size()) {
    return Error::invalid("the plan has no room " + std::to_string(room + 1));
  }
  if (name.empty() || name.size() > 200 || name.find_first_of("\r\n") != std::string::npos) {
    return Error::invalid("a room's name must be one line of 1 to 200 characters");
  }
  plan.rooms[room].name = name;
  return Status::success();
}

}  // namespace traverse::bim
