#include "measure/Measurements.hpp"

#include <cmath>
#include <string>

#include "measure/Distances.hpp"

namespace traverse::measure {
namespace {

struct KindName {
  MeasurementKind kind;
  const char* name;
};
constexpr KindName kKinds[] = {{MeasurementKind::Distance, "distance"},
                               {MeasurementKind::Polyline, "polyline"},
                               {MeasurementKind::HeightDifference, "height-difference"},
                               {MeasurementKind::WallToWall, "wall-to-wall"}};

std::size_t pointsNeeded(MeasurementKind kind) {
  (void)kind;  // every kind needs two; Polyline takes more
  return 2;
}

bool computed(MeasurementKind kind) { return kind != MeasurementKind::WallToWall; }

double valueOf(MeasurementKind kind, const std::vector<Eigen::Vector3d>& p) {
  switch (kind) {
    case MeasurementKind::Distance: return distance3d(p[0], p[1]);
    case MeasurementKind::Polyline: return polylineLength(p);
    case MeasurementKind::HeightDifference: return heightDifference(p[0], p[1]);
    case MeasurementKind::WallToWall: break;
  }
  return 0.0;
}

Status checkPoints(MeasurementKind kind, const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < pointsNeeded(kind)) {
    return Error::invalid(std::string("a ") + measurementKindName(kind) + " measurement needs " +
                          std::to_string(pointsNeeded(kind)) + " points, not " +
                          std::to_string(points.size()));
  }
  if (kind != MeasurementKind::Polyline && points.size() != 2) {
    return Error::invalid(std::string("a ") + measurementKindName(kind) +
                          " measurement has exactly 2 points");
  }
  for (const auto& p : points) {
    if (!p.allFinite()) return Error::invalid("a measurement point is not a finite number");
  }
  return {};
}

}  // namespace

const char* measurementKindName(MeasurementKind kind) {
  for (const auto& k : kKinds) {
    if (k.kind == kind) return k.name;
  }
  return "unknown";
}

Result<MeasurementKind> parseMeasurementKind(const std::string& name) {
  for (const auto& k : kKinds) {
    if (name == k.name) return k.kind;
  }
  return Error::invalid("unknown measurement kind '" + name + "'");
}

bool Measurement::operator==(const Measurement& o) const {
  return name == o.name && kind == o.kind && points == o.points && value == o.value &&
         unit == o.unit && note == o.note;
}

Result<Measurement> makeMeasurement(const std::string& name, MeasurementKind kind,
                                    std::vector<Eigen::Vector3d> points, double value) {
  TRAVERSE_TRY(checkPoints(kind, points));
  Measurement m;
  m.name = name;
  m.kind = kind;
  m.value = computed(kind) ? valueOf(kind, points) : value;
  m.points = std::move(points);
  return m;
}

const Measurement& MeasurementList::at(std::size_t i) const {
  if (i >= items_.size()) throw PreconditionError("MeasurementList: index out of range");
  return items_[i];
}

void MeasurementList::splice(std::size_t index, std::size_t count,
                             const std::vector<Measurement>& with) {
  const auto first = items_.begin() + static_cast<std::ptrdiff_t>(index);
  items_.erase(first, first + static_cast<std::ptrdiff_t>(count));
  items_.insert(items_.begin() + static_cast<std::ptrdiff_t>(index), with.begin(), with.end());
}

void MeasurementList::apply(Step step) {
  splice(step.index, step.before.size(), step.after);
  history_.resize(cursor_);
  history_.push_back(std::move(step));
  ++cursor_;
}

bool MeasurementList::undo() {
  if (!canUndo()) return false;
  const Step& s = history_[--cursor_];
  splice(s.index, s.after.size(), s.before);
  return true;
}

bool MeasurementList::redo() {
  if (!canRedo()) return false;
  const Step& s = history_[cursor_++];
  splice(s.index, s.before.size(), s.after);
  return true;
}

std::size_t MeasurementList::add(Measurement m) {
  const std::size_t index = items_.size();
  apply({index, {}, {std::move(m)}});
  return index;
}

void MeasurementList::replace(std::size_t index, Measurement m) {
  apply({index, {at(index)}, {std::move(m)}});
}

void MeasurementList::rename(std::size_t index, const std::string& name) {
  Measurement m = at(index);
  m.name = name;
  replace(index, std::move(m));
}

Status MeasurementList::movePoints(std::size_t index, std::vector<Eigen::Vector3d> points) {
  Measurement m = at(index);
  TRAVERSE_TRY(checkPoints(m.kind, points));
  if (computed(m.kind)) m.value = valueOf(m.kind, points);
  m.points = std::move(points);
  replace(index, std::move(m));
  return {};
}

void MeasurementList::remove(std::size_t index) { apply({index, {at(index)}, {}}); }

void MeasurementList::clear() {
  if (!items_.empty()) apply({0, items_, {}});
}

}  // namespace traverse::measure
