#pragma once
// The Changes dock (Tools > Changes…): changes.json's clusters, one row each — class (in its
// box colour), points, volume, centre and size of the box — and a summary line with the
// registration and the level of detection. Selecting a row emits changeSelected.
// Threading: UI thread only.
#include <QDockWidget>

#include "changes/ChangesFile.hpp"

class QLabel;
class QPushButton;
class QTableWidget;

namespace traverse::gui {

class ChangesDock : public QDockWidget {
  Q_OBJECT

 public:
  explicit ChangesDock(QWidget* parent);

  void showFile(const QString& path, const changes::ChangesFile& file);
  void setStatus(const QString& text);
  QTableWidget* table() const { return table_; }
  QLabel* summaryLabel() const { return summary_; }
  QPushButton* openButton() const { return open_; }

 signals:
  void changeSelected(int index);  // -1: none
  void openRequested();

 private:
  QPushButton* open_;
  QLabel* summary_;
  QTableWidget* table_;
};

}  // namespace traverse::gui
