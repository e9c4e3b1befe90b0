#pragma once
// The Measurements dock: one row per measurement of the store (name, kind, value, points).
// The name is edited in place (one undo step); Delete removes the selected rows; the tool
// bar starts the measuring modes and exports, saves and opens the list.
// Threading: UI thread only.
#include <QDockWidget>
#include <QList>

class QAction;
class QTableWidget;

namespace traverse::gui {

class MeasurementStore;

class MeasurementsDock : public QDockWidget {
  Q_OBJECT

 public:
  // `actions` go on the dock's tool bar (measuring modes, export, save, open).
  MeasurementsDock(MeasurementStore* store, const QList<QAction*>& actions,
                   QWidget* parent = nullptr);

  QTableWidget* table() const { return table_; }
  void deleteSelected();  // one undo step per row

 private:
  void refresh();
  void onItemChanged(int row, int column);
  MeasurementStore* store_;
  QTableWidget* table_;
  bool refreshing_ = false;
};

}  // namespace traverse::gui
