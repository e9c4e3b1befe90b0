#include "MeasurementStore.hpp"

#include <QUndoCommand>
#include <QUndoStack>
#include <functional>
#include <set>
#include <utility>

namespace traverse::gui {
namespace {

class ListEdit : public QUndoCommand {
 public:
  ListEdit(MeasurementStore* store, const QString& text,
           std::function<void(measure::MeasurementList&)> edit)
      : QUndoCommand(text), store_(store), edit_(std::move(edit)) {}

  void redo() override {
    if (!done_) {
      edit_(store_->mutableList());
      done_ = true;
    } else {
      store_->mutableList().redo();
    }
    store_->notify();
  }
  void undo() override {
    store_->mutableList().undo();
    store_->notify();
  }

 private:
  MeasurementStore* store_;
  std::function<void(measure::MeasurementList&)> edit_;
  bool done_ = false;
};

}  // namespace

QString kindTitle(measure::MeasurementKind kind) {
  switch (kind) {
    case measure::MeasurementKind::Distance: return QObject::tr("Distance");
    case measure::MeasurementKind::Polyline: return QObject::tr("Polyline");
    case measure::MeasurementKind::HeightDifference: return QObject::tr("Height");
    case measure::MeasurementKind::WallToWall: return QObject::tr("Wall to wall");
  }
  return QObject::tr("Measurement");
}

MeasurementStore::MeasurementStore(QObject* parent)
    : QObject(parent), undo_(new QUndoStack(this)) {}

void MeasurementStore::add(measure::Measurement m) {
  const QString text = tr("Add %1").arg(QString::fromStdString(m.name));
  undo_->push(new ListEdit(this, text, [m = std::move(m)](measure::MeasurementList& list) {
    list.add(m);
  }));
}

void MeasurementStore::rename(std::size_t index, const QString& name) {
  if (index >= list_.size() || list_.at(index).name == name.toStdString()) return;
  undo_->push(new ListEdit(this, tr("Rename to %1").arg(name),
                           [index, n = name.toStdString()](measure::MeasurementList& list) {
                             list.rename(index, n);
                           }));
}

void MeasurementStore::remove(std::size_t index) {
  if (index >= list_.size()) return;
  const QString text = tr("Delete %1").arg(QString::fromStdString(list_.at(index).name));
  undo_->push(new ListEdit(this, text, [index](measure::MeasurementList& list) {
    list.remove(index);
  }));
}

QString MeasurementStore::nextName(measure::MeasurementKind kind) const {
  const QString word = kindTitle(kind);
  std::set<QString> used;
  for (const auto& m : list_.items()) used.insert(QString::fromStdString(m.name));
  for (int k = 1;; ++k) {
    const QString name = QStringLiteral("%1 %2").arg(word).arg(k);
    if (used.count(name) == 0) return name;
  }
}

Status MeasurementStore::exportCsv(const QString& path) const {
  return list_.exportCsv(path.toStdString());
}

Status MeasurementStore::save(const QString& path) const { return list_.save(path.toStdString()); }

Status MeasurementStore::load(const QString& path) {
  auto loaded = measure::MeasurementList::load(path.toStdString());
  if (!loaded) return loaded.error();
  replaceAll(std::move(*loaded));
  return {};
}

void MeasurementStore::replaceAll(measure::MeasurementList list) {
  list_ = std::move(list);
  undo_->clear();
  emit changed();
}

}  // namespace traverse::gui
