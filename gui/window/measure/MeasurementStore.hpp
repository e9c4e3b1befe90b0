#pragma once
// The project's measurements for the window: engine/measure's MeasurementList behind a
// QUndoStack, so every edit (add, rename, delete, load) is one Edit > Undo step.
//
// The list's own history and the undo stack move together: each QUndoCommand's first redo
// makes the edit on the list, later undo/redo call the list's undo/redo. Loading a file
// replaces the list and clears both histories. Threading: UI thread only.
#include <QObject>
#include <QString>

#include "core/Result.hpp"
#include "measure/Measurements.hpp"

class QUndoStack;

namespace traverse::gui {

class MeasurementStore : public QObject {
  Q_OBJECT

 public:
  explicit MeasurementStore(QObject* parent = nullptr);

  const measure::MeasurementList& list() const { return list_; }
  QUndoStack* undoStack() const { return undo_; }

  void add(measure::Measurement m);  // one undo step each
  void rename(std::size_t index, const QString& name);
  void remove(std::size_t index);
  // "Distance 3": the kind's word and the first number no measurement of the list uses.
  QString nextName(measure::MeasurementKind kind) const;

  Status exportCsv(const QString& path) const;
  Status save(const QString& path) const;  // JSON (MeasurementList::toJson)
  Status load(const QString& path);        // replaces the list; clears the undo history
  void replaceAll(measure::MeasurementList list);  // the same, from a project

  // Internal to the undo commands.
  measure::MeasurementList& mutableList() { return list_; }
  void notify() { emit changed(); }

 signals:
  void changed();

 private:
  measure::MeasurementList list_;
  QUndoStack* undo_;
};

QString kindTitle(measure::MeasurementKind kind);  // "Distance", "Polyline", ...

}  // namespace traverse::gui
