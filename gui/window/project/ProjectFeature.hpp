#pragma once
// The project in the main window (DESIGN §3; engine/project): File > New Project, Open
// Project…, Save Project, Save Project As… (a folder). The project is what the window holds:
// the clouds and bags opened, the SLAM results shown (with their parameters and reports),
// the measurements, the exported files and the view (colour mode, point size, eye-dome
// lighting, height clip, camera).
//
// The window title is "NAME[*] — Traverse" and shows '*' while there are unsaved changes
// (a file opened, a SLAM result shown, a measurement edited, a file exported). New, Open and
// closing the window ask to save them first (Save / Discard / Cancel).
// Opening reads project.json first: a missing, corrupt or newer file is refused with its
// one-sentence message and the window keeps what it shows. Otherwise the window is cleared,
// the recordings are reopened (queued in CloudLoader), the last SLAM result too, then the
// measurements and the view are restored and opened() is emitted.
// Threading: UI thread only; a child QObject of the main window.
#include <QObject>
#include <QString>
#include <QStringList>

#include "core/Result.hpp"
#include "project/Project.hpp"

class QAction;
class QMenu;

namespace traverse::gui {

class MainWindow;
class MeasureFeature;

class ProjectFeature : public QObject {
  Q_OBJECT

 public:
  ProjectFeature(MainWindow* window, MeasureFeature* measure);

  // Adds the project entries at the top of `fileMenu`.
  void addMenuEntries(QMenu* fileMenu);

  QString folder() const { return folder_; }  // empty: not saved yet
  QString name() const;                       // "Untitled" before a name is given
  bool isModified() const;
  bool isRestoring() const { return restoring_; }
  // The project as it would be saved now (paths absolute).
  project::Project snapshot() const;

  // Saves into `folder` (created if needed) and makes it the project's folder.
  Status saveTo(const QString& folder);
  // Opens the project folder (or its project.json). Returns at once: false with the message
  // shown (and openFailed()) when project.json cannot be read; true when restoring started
  // (opened() follows once every file is back).
  bool open(const QString& path);
  void newProject();  // empties the window (no prompt; see maybeSave())

  // Asks to save unsaved changes: true to go on (saved or discarded), false to stay.
  bool maybeSave();

  static bool isProjectPath(const QString& path);

 signals:
  void opened(const QString& folder);
  void openFailed(const QString& message);
  void saved(const QString& folder);

 private:
  void markModified();
  void updateTitle();
  void clearWindow();
  void finishRestore();
  void onFileLoaded(const QString& path, bool bag);
  void onSlamResult(const QString& folder);
  void showMessage(const QString& title, const QString& text);
  void chooseAndOpen();
  bool save();
  bool saveAsDialog();

  MainWindow* window_;
  MeasureFeature* measure_;
  QString folder_;
  QString name_;
  std::vector<project::Recording> recordings_;
  std::vector<project::ProcessingRun> runs_;
  std::vector<project::ExportRecord> exports_;
  project::ViewState pendingView_;
  QStringList restoreNotes_;
  bool restoring_ = false;
};

}  // namespace traverse::gui
