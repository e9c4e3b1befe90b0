#pragma once
// Measuring and sections in the main window, installed by one call:
//   installMeasuring(mainWindow);
// adds Edit > Undo/Redo (the measurement history), a Measure menu (Distance, Polyline,
// Height Difference, New Section..., Export CSV..., Save/Open Measurements...), View entries
// (colour by pose/plane/label, point size, level of detail, eye-dome lighting, hide the
// ceiling), the Measurements dock (right) and the Section dock (bottom).
//
// Sections cut the visible layers merged into one cloud (world frame) on a worker thread
// (SectionRunner: a progress dialog with Cancel); the result replaces the Section dock's when
// it arrives and sectionFinished() reports the outcome. A vertical section's
// line is drawn with two picks and runs 0.25 m past each (walls picked at its ends are cut
// too). Wall-to-wall
// distances measured on a section's 2-D view join the measurement list.
// Threading: UI thread only; owned by the main window (a child QObject).
#include <QMetaType>
#include <QObject>
#include <QString>
#include <functional>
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
class SectionRunner;

class MeasureFeature : public QObject {
  Q_OBJECT

 public:
  explicit MeasureFeature(MainWindow* window);

  MeasurementStore* store() const { return store_; }
  MeasureTool* tool() const { return tool_; }
  MeasurementsDock* measurementsDock() const { return measurementsDock_; }
  SectionDock* sectionDock() const { return sectionDock_; }
  QAction* action(const QString& objectName) const;  // e.g. "measureDistance", "editUndo"

  // Starts cutting the visible layers; the section with its wall lines is shown in the
  // Section dock when done (sectionFinished). Fails at once when there is nothing to cut or
  // a section is being cut.
  Status makeHorizontalSection(double z, double dz);
  Status makeVerticalSection(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                             double halfWidth);
  void showSectionDialog();
  SectionRunner* sectionRunner() const { return runner_; }
  // Cancels a running section and waits for its worker (before the layers go away).
  void stopJobs();

 signals:
  // A section job ended: success (shown), a one-sentence error (also shown in a message
  // box) or Error::cancelled (nothing changes).
  void sectionFinished(const traverse::Status& status);
  // A file was exported: kind "section-svg|dxf|ply" or "measurements-csv".
  void exported(const QString& path, const QString& kind);

 private:
  void createMenus();
  void createViewEntries(QMenu* view);
  QAction* addModeAction(QMenu* menu, const QString& text, const QString& name, int mode,
                         const QKeySequence& key);
  Result<std::shared_ptr<const PointCloud>> visibleCloud() const;
  Status startSection(const QString& label,
                      std::function<Result<measure::Section>(const PointCloud&,
                                                             const Progress&)> cut);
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
  SectionRunner* runner_ = nullptr;
  double pendingHalfWidth_ = 0.1;
};

MeasureFeature* installMeasuring(MainWindow* window);

}  // namespace traverse::gui

Q_DECLARE_METATYPE(traverse::Status)
