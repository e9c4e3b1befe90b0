#pragma once
// The measurement list of a project (the GUI's measurement dock works on this model):
// named measurements, editable and deletable, with an undo/redo stack, saved as JSON in
// the project and exported as CSV.
//
// Values: Distance (two points), Polyline (two or more), HeightDifference (b.z - a.z) are
// computed from their points; WallToWall keeps the value it was given (it was measured on a
// section's fitted wall lines; its two points are the feet on the walls).
// Points are world metres. Not thread-safe: one owner (the UI thread) edits it.
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::measure {

enum class MeasurementKind { Distance, Polyline, HeightDifference, WallToWall };

const char* measurementKindName(MeasurementKind kind);  // "distance", "polyline", ...
Result<MeasurementKind> parseMeasurementKind(const std::string& name);

struct Measurement {
  std::string name;
  MeasurementKind kind = MeasurementKind::Distance;
  std::vector<Eigen::Vector3d> points;  // [m] world
  double value = 0.0;                   // in `unit`
  std::string unit = "m";
  std::string note;

  bool operator==(const Measurement& o) const;
  bool operator!=(const Measurement& o) const { return !(*this == o); }
};

// A measurement of `kind` through `points` with its value computed; fails when the kind
// needs more points (WallToWall: give the value).
Result<Measurement> makeMeasurement(const std::string& name, MeasurementKind kind,
                                    std::vector<Eigen::Vector3d> points, double value = 0.0);

class MeasurementList {
 public:
  const std::vector<Measurement>& items() const { return items_; }
  std::size_t size() const { return items_.size(); }
  const Measurement& at(std::size_t i) const;

  // Edits: each is one undoable step. Indices out of range are caller bugs (throw).
  std::size_t add(Measurement m);                       // returns its index (appended)
  void replace(std::size_t index, Measurement m);       // edit points, name, note, value
  void rename(std::size_t index, const std::string& name);
  // New points; the value is recomputed for computed kinds.
  Status movePoints(std::size_t index, std::vector<Eigen::Vector3d> points);
  void remove(std::size_t index);
  void clear();

  bool canUndo() const { return cursor_ > 0; }
  bool canRedo() const { return cursor_ < history_.size(); }
  bool undo();  // false when there is nothing to undo
  bool redo();  // false when there is nothing to redo
  // A loaded list starts with an empty history.

  // {"version": 1, "measurements": [{name, kind, points: [[x,y,z]...], value, unit, note}]}
  std::string toJson() const;
  static Result<MeasurementList> fromJson(const std::string& text, const std::string& source);
  Status save(const std::string& path) const;  // atomic (temporary file + rename)
  static Result<MeasurementList> load(const std::string& path);

  // name,kind,value,unit,points,x1,y1,z1,x2,y2,z2,...,note; one row per measurement.
  std::string toCsv() const;
  Status exportCsv(const std::string& path) const;

 private:
  // One step: the list before and after the change of items [index, index + before.size()).
  struct Step {
    std::size_t index = 0;
    std::vector<Measurement> before, after;
  };
  void apply(Step step);
  void splice(std::size_t index, std::size_t count, const std::vector<Measurement>& with);

  std::vector<Measurement> items_;
  std::vector<Step> history_;
  std::size_t cursor_ = 0;  // steps [0, cursor_) are done; a new edit drops the rest
};

}  // namespace traverse::measure
