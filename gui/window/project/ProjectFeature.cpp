#include "ProjectFeature.hpp"

#include <QAction>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QStatusBar>
#include <QTimer>

#include "ViewStateIO.hpp"
#include "window/CloudLoader.hpp"
#include "window/CloudView.hpp"
#include "window/LayersDock.hpp"
#include "window/MainWindow.hpp"
#include "window/RecentFiles.hpp"
#include "window/measure/MeasureFeature.hpp"
#include "window/measure/MeasurementStore.hpp"
#include "window/measure/SectionDock.hpp"
#include "window/slam/SlamResult.hpp"
#include "window/slam/SlamResultLoader.hpp"
#include "window/slam/SlamWorkspace.hpp"

namespace traverse::gui {
namespace {

std::string path8(const QString& path) { return QDir::cleanPath(path).toStdString(); }
QString qpath(const std::string& path) { return QString::fromStdString(path); }

}  // namespace

bool ProjectFeature::isProjectPath(const QString& path) { return project::isProject(path8(path)); }

ProjectFeature::ProjectFeature(MainWindow* window, MeasureFeature* measure)
    : QObject(window), window_(window), measure_(measure) {
  setObjectName(QStringLiteral("ProjectFeature"));
  CloudLoader* loader = window->loader();
  connect(loader, &CloudLoader::loaded, this, [this](const LoadedFile& file) {
    if (!file.clouds.empty() || file.octree) {
      onFileLoaded(file.path, file.kind == LoadedFile::Kind::Bag);
    }
  });
  SlamResultLoader* slamLoader = window->slam()->loader();
  connect(window->slam(), &SlamWorkspace::resultShown, this, &ProjectFeature::onSlamResult);
  // Restoring ends once both loaders are done (whatever each file's outcome).
  auto maybeDone = [this] {
    if (restoring_ && !window_->loader()->busy() && !window_->slam()->loader()->busy()) {
      finishRestore();
    }
  };
  connect(loader, &CloudLoader::idle, this, maybeDone);
  connect(slamLoader, &SlamResultLoader::loaded, this, maybeDone);
  connect(slamLoader, &SlamResultLoader::failed, this, maybeDone);
  connect(slamLoader, &SlamResultLoader::cancelled, this, maybeDone);
  connect(measure_->store(), &MeasurementStore::changed, this, &ProjectFeature::markModified);
  connect(measure_, &MeasureFeature::exported, this,
          [this](const QString& path, const QString& kind) {
            const std::string p = QFileInfo(path).absoluteFilePath().toStdString();
            for (const auto& e : exports_) {
              if (e.path == p && e.kind == kind.toStdString()) return;
            }
            exports_.push_back({p, kind.toStdString()});
            markModified();
          });
  updateTitle();
}

void ProjectFeature::addMenuEntries(QMenu* fileMenu) {
  QAction* first = fileMenu->actions().isEmpty() ? nullptr : fileMenu->actions().front();
  auto add = [&](const QString& text, const QString& name, const QKeySequence& key,
                 auto slot) {
    auto* a = new QAction(text, fileMenu);
    a->setObjectName(name);
    a->setShortcut(key);
    connect(a, &QAction::triggered, this, slot);
    fileMenu->insertAction(first, a);
  };
  add(tr("&New Project"), QStringLiteral("projectNew"), QKeySequence::New, [this] {
    if (maybeSave()) newProject();
  });
  add(tr("Open &Project…"), QStringLiteral("projectOpen"), QKeySequence(tr("Ctrl+Shift+O")),
      [this] { chooseAndOpen(); });
  add(tr("&Save Project"), QStringLiteral("projectSave"), QKeySequence::Save, [this] { save(); });
  add(tr("Save Project &As…"), QStringLiteral("projectSaveAs"), QKeySequence::SaveAs,
      [this] { saveAsDialog(); });
  fileMenu->insertSeparator(first);
}

QString ProjectFeature::name() const {
  if (!name_.isEmpty()) return name_;
  return folder_.isEmpty() ? tr("Untitled") : QDir(folder_).dirName();
}

bool ProjectFeature::isModified() const { return window_->isWindowModified(); }

void ProjectFeature::markModified() {
  if (restoring_) return;
  window_->setWindowModified(true);
}

void ProjectFeature::updateTitle() {
  window_->setWindowTitle(tr("%1[*] — Traverse").arg(name()));
}

project::Project ProjectFeature::snapshot() const {
  project::Project p;
  p.name = name().toStdString();
  p.recordings = recordings_;
  p.runs = runs_;
  p.measurements = measure_->store()->list();
  p.exports = exports_;
  p.view = captureViewState(*window_);
  return p;
}

Status ProjectFeature::saveTo(const QString& folder) {
  const QString absolute = QDir::cleanPath(QFileInfo(folder).absoluteFilePath());
  project::Project p = snapshot();
  if (name_.isEmpty()) p.name = QDir(absolute).dirName().toStdString();
  TRAVERSE_TRY(project::saveProject(absolute.toStdString(), p));
  folder_ = absolute;
  name_ = qpath(p.name);
  window_->setWindowModified(false);
  updateTitle();
  window_->recentFiles()->add(folder_);
  window_->statusBar()->showMessage(tr("Project saved in %1").arg(folder_), 5000);
  emit saved(folder_);
  return {};
}

bool ProjectFeature::save() {
  if (folder_.isEmpty()) return saveAsDialog();
  const Status status = saveTo(folder_);
  if (!status) showMessage(tr("Save Project"), qpath(status.error().message));
  return status.ok();
}

bool ProjectFeature::saveAsDialog() {
  const QString folder = QFileDialog::getExistingDirectory(
      window_, tr("Save Project As: choose or create the project's folder"), folder_);
  if (folder.isEmpty()) return false;
  if (QDir::cleanPath(folder) != folder_ && isProjectPath(folder) &&
      QMessageBox::question(window_, tr("Save Project As"),
                            tr("%1 holds a project already. Replace it?").arg(folder)) !=
          QMessageBox::Yes) {
    return false;
  }
  const Status status = saveTo(folder);
  if (!status) showMessage(tr("Save Project"), qpath(status.error().message));
  return status.ok();
}

bool ProjectFeature::maybeSave() {
  if (!isModified()) return true;
  QMessageBox box(QMessageBox::Question, tr("Unsaved changes"),
                  tr("The project %1 has unsaved changes. Save them?").arg(name()),
                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, window_);
  box.setObjectName(QStringLiteral("projectSavePrompt"));
  box.setDefaultButton(QMessageBox::Save);
  switch (box.exec()) {
    case QMessageBox::Save: return save();
    case QMessageBox::Discard: return true;
    default: return false;
  }
}

void ProjectFeature::chooseAndOpen() {
  if (!maybeSave()) return;
  const QString folder = QFileDialog::getExistingDirectory(window_, tr("Open Project"), folder_);
  if (!folder.isEmpty()) open(folder);
}

void ProjectFeature::clearWindow() {
  measure_->stopJobs();  // a section may be reading the layers
  window_->view()->removeAll();
  window_->layers()->clear();
  window_->slam()->clear();
  measure_->sectionDock()->hide();
  measure_->store()->replaceAll({});
  recordings_.clear();
  runs_.clear();
  exports_.clear();
}

void ProjectFeature::newProject() {
  restoring_ = true;  // clearing is no change to save
  clearWindow();
  restoring_ = false;
  folder_.clear();
  name_.clear();
  window_->setWindowModified(false);
  updateTitle();
}

bool ProjectFeature::open(const QString& path) {
  auto loaded = project::loadProject(path8(path));
  if (!loaded) {
    const QString message = qpath(loaded.error().message);
    showMessage(tr("Open Project"), message);
    emit openFailed(message);
    return false;
  }
  restoring_ = true;
  clearWindow();
  project::Project& p = *loaded;
  folder_ = qpath(project::projectFolder(path8(path)));
  name_ = qpath(p.name);
  recordings_ = p.recordings;
  runs_ = p.runs;
  exports_ = p.exports;
  pendingView_ = p.view;
  restoreNotes_.clear();
  measure_->store()->replaceAll(std::move(p.measurements));
  QStringList files;
  for (const auto& r : recordings_) {
    if (QFileInfo::exists(qpath(r.path))) {
      files << qpath(r.path);
    } else {
      restoreNotes_ << tr("%1 is missing").arg(qpath(r.path));
    }
  }
  bool slamPending = false;
  if (!runs_.empty()) {
    const QString result = qpath(runs_.back().resultFolder);
    if (isSlamResult(result)) {
      slamPending = window_->slam()->openResult(result);
    } else {
      restoreNotes_ << tr("the SLAM result %1 is missing").arg(result);
    }
  }
  if (!files.isEmpty()) window_->loader()->open(files);
  updateTitle();
  if (files.isEmpty() && !slamPending) QTimer::singleShot(0, this, [this] { finishRestore(); });
  return true;
}

void ProjectFeature::finishRestore() {
  if (!restoring_) return;
  applyViewState(*window_, pendingView_);
  restoring_ = false;
  window_->setWindowModified(false);
  updateTitle();
  window_->recentFiles()->add(folder_);  // after its files: the project heads the list
  QString text = tr("Opened the project %1").arg(name());
  if (!restoreNotes_.isEmpty()) {
    text += QStringLiteral(": ") + restoreNotes_.join(QStringLiteral("; "));
  }
  window_->statusBar()->showMessage(text);
  emit opened(folder_);
}

void ProjectFeature::onFileLoaded(const QString& path, bool bag) {
  if (restoring_) return;
  const std::string p = QFileInfo(path).absoluteFilePath().toStdString();
  for (const auto& r : recordings_) {
    if (r.path == p) return;
  }
  recordings_.push_back({p, bag ? "bag" : "cloud"});
  markModified();
}

void ProjectFeature::onSlamResult(const QString& folder) {
  if (restoring_) return;
  auto run = project::slamRunFromFolder(path8(folder));
  project::ProcessingRun entry;
  if (run) {
    entry = std::move(*run);
  } else {
    entry.resultFolder = path8(QFileInfo(folder).absoluteFilePath());
    entry.parametersJson = entry.reportJson = "{}";
    window_->statusBar()->showMessage(qpath(run.error().message), 5000);
  }
  // The result shown last is the one reopened: it goes to the end.
  for (auto it = runs_.begin(); it != runs_.end(); ++it) {
    if (it->resultFolder == entry.resultFolder) {
      runs_.erase(it);
      break;
    }
  }
  runs_.push_back(std::move(entry));
  markModified();
}

void ProjectFeature::showMessage(const QString& title, const QString& text) {
  auto* box = new QMessageBox(QMessageBox::Warning, title, text, QMessageBox::Ok, window_);
  box->setObjectName(QStringLiteral("projectMessage"));
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

}  // namespace traverse::gui
