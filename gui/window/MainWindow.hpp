#pragma once
// The Traverse main window: a 3-D CloudView in the centre, the Layers dock on the left, a
// status bar with the point count and the last file, and the File / View / Tools / Help menus.
// Files arrive through File > Open, drag-and-drop or openFiles(); CloudLoader reads them off
// the UI thread. A SLAM result (a folder holding posetree.json, or that file) goes to the
// SlamWorkspace instead (Tools > SLAM Post-process…, Composition and Image Pair docks), whose
// cloud is listed in the Layers dock too; a project folder (or its project.json) to the
// ProjectFeature (File > New/Open/Save Project); Tools > Filter… is the FilterFeature, Tools >
// Planes… the PlanesFeature, Tools > Compare… the CompareFeature, Tools > Changes… the
// ChangesFeature; Acquire > Acquire Workspace… the AcquireFeature (devices live, recording);
// File > Export Model… the ExportModelFeature (floor plan, IFC, DXF, SVG, meshes); Tools >
// Floor Plan… the PlanFeature (the plan in 2-D, edited with undo). The
// window's geometry, docks and view preferences are restored at start and saved on close
// (WindowSettings).
// Threading: UI thread only.
#include <QMainWindow>
#include <QStringList>

class QAction;
class QActionGroup;
class QLabel;

namespace traverse::gui {

class AcquireFeature;
class CloudLoader;
class CloudView;
class ChangesFeature;
class CompareFeature;
class ExportModelFeature;
class FilterFeature;
class LayersDock;
class MeasureFeature;
class PlanFeature;
class PlanesFeature;
class ProjectFeature;
class RecentFiles;
class SlamWorkspace;
struct LoadedFile;
enum class ColourMode;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;  // stops the background jobs that read the view's layers

  void openFiles(const QStringList& paths);  // queued; returns at once

  CloudView* view() const { return view_; }
  LayersDock* layers() const { return layers_; }
  RecentFiles* recentFiles() const { return recent_; }
  CloudLoader* loader() const { return loader_; }
  SlamWorkspace* slam() const { return slam_; }
  MeasureFeature* measure() const { return measure_; }
  ProjectFeature* project() const { return project_; }
  FilterFeature* filters() const { return filters_; }
  PlanesFeature* planes() const { return planes_; }
  CompareFeature* compare() const { return compare_; }
  ChangesFeature* changes() const { return changes_; }
  AcquireFeature* acquire() const { return acquire_; }
  ExportModelFeature* exportModel() const { return exportModel_; }
  PlanFeature* plan() const { return plan_; }
  QString pointCountText() const;  // what the status bar shows, e.g. "1,065 points"
  QString fileText() const;        // the last file opened, e.g. "simple.las"
  QAction* colourAction(ColourMode mode) const;
  void updateStatus();  // the point count and file labels, after a layer's points changed

 protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void closeEvent(QCloseEvent* event) override;  // asks to save; keeps the settings

 private:
  void createFileMenu();
  void createViewMenu();
  void createToolsMenu();
  void createHelpMenu();
  QAction* addColourAction(QMenu* menu, const QString& text, ColourMode mode);
  void showOpenDialog();
  void showAbout();
  void onLoaded(const LoadedFile& file);
  void onLayerVisibility(int layerId, bool visible);
  void onSlamResultShown(const QString& folder);
  void updateColourActions();

  CloudView* view_;
  LayersDock* layers_;
  RecentFiles* recent_ = nullptr;
  CloudLoader* loader_;
  SlamWorkspace* slam_;
  MeasureFeature* measure_ = nullptr;
  ProjectFeature* project_ = nullptr;
  FilterFeature* filters_ = nullptr;
  PlanesFeature* planes_ = nullptr;
  CompareFeature* compare_ = nullptr;
  ChangesFeature* changes_ = nullptr;
  AcquireFeature* acquire_ = nullptr;
  ExportModelFeature* exportModel_ = nullptr;
  PlanFeature* plan_ = nullptr;
  QMenu* fileMenu_ = nullptr;
  QAction* fileEnd_ = nullptr;  // the separator above File > Quit
  QMenu* toolsMenu_ = nullptr;
  QLabel* fileLabel_;
  QLabel* countLabel_;
  QActionGroup* colourGroup_ = nullptr;
  QAction* heightAction_ = nullptr;
  QAction* intensityAction_ = nullptr;
  QAction* ringAction_ = nullptr;
};

}  // namespace traverse::gui
