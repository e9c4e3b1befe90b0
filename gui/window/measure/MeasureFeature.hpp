#pragma once
// Measuring and sections in the main window, installed by one call:
//   installMeasuring(mainWindow);
// adds Edit > Undo/Redo (the measurement history), a Measure menu (Distance, Polyline,
// Height Difference, New Section..., Export CSV..., Save/Open Measurements...), View entries
// (colour by pose/plane/label, point size, eye-dome lighting, hide the ceiling), the
// Measurements dock (right) and the Section dock (bottom).
//
// Sections cut the visible layers merged into one cloud (world frame). A vertical section's
// line is drawn with two picks and runs 0.25 m past each (walls picked at its ends are cut
// too). Wall-to-wall
// distances measured on a section's 2-D view join the measurement list.
// Threading: UI thread only; owned by the main window (a child QObject).
#include <QObject>
#include <QString>
#include <memory>

#include "core/Result.hpp"
#include "measure/Section.hpp"

class QAction;
class QMenu;

namespace traverse::gui {

class CloudView;
class MainWindow;
class MeasurementStore;
class MeasurementsDock;
class MeasureTool;
class SectionDock;

class MeasureFeature : public QObject {
  Q_OBJECT

 public:
  explicit MeasureFeature(MainWindow* window);

  MeasurementStore* store() const { return store_; }
  MeasureTool* tool() const { return tool_; }
  MeasurementsDock* measurementsDock() const { return measurementsDock_; }
  SectionDock* sectionDock() const { return sectionDock_; }
  QAction* action(const QString& objectName) const;  // e.g. "measureDistance", "editUndo"

  // Cuts the visible layers and shows the section with its wall lines in the Section dock.
  Status makeHorizontalSection(double z, double dz);
  Status makeVerticalSection(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                             double halfWidth);
  void showSectionDialog();

 private:
  void createMenus();
  void createViewEntries(QMenu* view);
  QAction* addModeAction(QMenu* menu, const QString& text, const QString& name, int mode,
                         const QKeySequence& key);
  Result<std::shared_ptr<const PointCloud>> visibleCloud() const;
  Status showSection(Result<measure::Section> section);
  void exportCsvDialog();
  void saveDialog();
  void openDialog();
  void report(const Status& status, const QString& title);
  void updateViewEntries();

  MainWindow* window_;
  CloudView* view_;
  MeasurementStore* store_;
  MeasureTool* tool_;
  MeasurementsDock* measurementsDock_ = nullptr;
  SectionDock* sectionDock_ = nullptr;
  double pendingHalfWidth_ = 0.1;
};

MeasureFeature* installMeasuring(MainWindow* window);

}  // namespace traverse::gui
