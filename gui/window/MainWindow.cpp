#include "MainWindow.hpp"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QLocale>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QStatusBar>
#include <QUrl>

#include "CloudLoader.hpp"
#include "CloudView.hpp"
#include "LayersDock.hpp"
#include "RecentFiles.hpp"
#include "window/acquire/AcquireFeature.hpp"
#include "window/slam/SlamWorkspace.hpp"
#include "window/bim/ExportModelFeature.hpp"
#include "window/bim/PlanFeature.hpp"
#include "window/changes/ChangesFeature.hpp"
#include "window/compare/CompareFeature.hpp"
#include "window/filters/FilterFeature.hpp"
#include "window/measure/MeasureFeature.hpp"
#include "window/measure/MeasurementStore.hpp"
#include "window/octree/PointBudgetMenu.hpp"
#include "window/planes/PlanesFeature.hpp"
#include "window/project/ProjectFeature.hpp"
#include "window/project/WindowSettings.hpp"
#include "window/slam/SlamResult.hpp"

namespace traverse::gui {
namespace {

QStringList localFiles(const QMimeData* mime) {
  QStringList paths;
  if (mime == nullptr || !mime->hasUrls()) return paths;
  for (const QUrl& url : mime->urls()) {
    const QString path = url.toLocalFile();
    if (url.isLocalFile() && (QFileInfo(path).isFile() || isSlamResult(path) ||
                              CloudLoader::isEpt(path) || ProjectFeature::isProjectPath(path))) {
      paths << path;
    }
  }
  return paths;
}

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      view_(new CloudView(this)),
      layers_(new LayersDock(this)),
      loader_(new CloudLoader(this)),
      slam_(new SlamWorkspace(this, view_)),
      fileLabel_(new QLabel(this)),
      countLabel_(new QLabel(this)) {
  setWindowTitle(tr("Traverse"));
  setAcceptDrops(true);
  setCentralWidget(view_);
  addDockWidget(Qt::LeftDockWidgetArea, layers_);
  statusBar()->addPermanentWidget(fileLabel_);
  statusBar()->addPermanentWidget(countLabel_);
  createFileMenu();
  createViewMenu();
  createToolsMenu();
  createHelpMenu();
  connect(loader_, &CloudLoader::loaded, this, &MainWindow::onLoaded);
  connect(loader_, &CloudLoader::cancelled, this, [this](const QString& path) {
    statusBar()->showMessage(tr("Opening %1 was cancelled").arg(QFileInfo(path).fileName()));
  });
  connect(view_, &CloudView::statusMessage, this, [this](const QString& s) {
    statusBar()->showMessage(s);
  });
  connect(layers_, &LayersDock::layerVisibilityChanged, this, &MainWindow::onLayerVisibility);
  connect(slam_, &SlamWorkspace::resultShown, this, &MainWindow::onSlamResultShown);
  connect(slam_, &SlamWorkspace::sceneChanged, this, [this] {
    layers_->syncVisibility([this](int id) { return view_->layerVisible(id); });
    updateStatus();
  });
  updateStatus();
  updateColourActions();
  measure_ = installMeasuring(this);  // Edit, Measure menus; Measurements and Section docks
  project_ = new ProjectFeature(this, measure_);
  filters_ = new FilterFeature(this, toolsMenu_, measure_->store()->undoStack());
  planes_ = new PlanesFeature(this, toolsMenu_);
  compare_ = new CompareFeature(this, toolsMenu_);
  changes_ = new ChangesFeature(this, toolsMenu_);
  acquire_ = new AcquireFeature(this);
  exportModel_ = new ExportModelFeature(this, fileMenu_, fileEnd_);
  plan_ = new PlanFeature(this, toolsMenu_, measure_->store()->undoStack());
  project_->addMenuEntries(fileMenu_);
  resize(1280, 800);
  restoreWindowSettings(*this);
}

MainWindow::~MainWindow() { measure_->stopJobs(); }

void MainWindow::createFileMenu() {
  QMenu* menu = fileMenu_ = menuBar()->addMenu(tr("&File"));
  QAction* open = menu->addAction(tr("&Open..."), this, &MainWindow::showOpenDialog);
  open->setShortcut(QKeySequence::Open);
  menu->addAction(slam_->openResultAction());
  recent_ = new RecentFiles(menu->addMenu(tr("Open &Recent")), this);
  connect(recent_, &RecentFiles::openRequested, this,
          [this](const QString& path) { openFiles({path}); });
  fileEnd_ = menu->addSeparator();  // File > Export Model… goes above it
  QAction* quit = menu->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);
}

QAction* MainWindow::addColourAction(QMenu* menu, const QString& text, ColourMode mode) {
  QAction* action = menu->addAction(text, this, [this, mode] { view_->setColourMode(mode); });
  action->setCheckable(true);
  colourGroup_->addAction(action);
  return action;
}

void MainWindow::createViewMenu() {
  QMenu* menu = menuBar()->addMenu(tr("&View"));
  colourGroup_ = new QActionGroup(this);
  heightAction_ = addColourAction(menu, tr("Colour by &Height"), ColourMode::Height);
  intensityAction_ = addColourAction(menu, tr("Colour by &Intensity"), ColourMode::Intensity);
  ringAction_ = addColourAction(menu, tr("Colour by &Ring"), ColourMode::Ring);
  heightAction_->setObjectName(QStringLiteral("colourHeight"));
  intensityAction_->setObjectName(QStringLiteral("colourIntensity"));
  ringAction_->setObjectName(QStringLiteral("colourRing"));
  heightAction_->setChecked(true);
  menu->addSeparator();
  QAction* reset = menu->addAction(tr("&Reset View"), view_, &CloudView::resetView);
  reset->setShortcut(Qt::Key_R);
  const std::pair<QString, ViewDirection> directions[] = {
      {tr("&Top"), ViewDirection::Top}, {tr("&Front"), ViewDirection::Front},
      {tr("&Side"), ViewDirection::Side}, {tr("I&so"), ViewDirection::Iso}};
  int key = Qt::Key_1;
  for (const auto& [text, direction] : directions) {
    QAction* action = menu->addAction(text, view_, [this, d = direction] {
      view_->setViewDirection(d);
    });
    action->setShortcut(key++);
  }
  addPointBudgetMenu(menu, view_);
  menu->addSeparator();
  menu->addAction(layers_->toggleViewAction());
}

void MainWindow::createToolsMenu() {
  QMenu* menu = toolsMenu_ = menuBar()->addMenu(tr("&Tools"));
  menu->addAction(slam_->processAction());
}

void MainWindow::createHelpMenu() {
  QMenu* menu = menuBar()->addMenu(tr("&Help"));
  menu->addAction(tr("&About Traverse"), this, &MainWindow::showAbout);
}

QAction* MainWindow::colourAction(ColourMode mode) const {
  switch (mode) {
    case ColourMode::Height: return heightAction_;
    case ColourMode::Intensity: return intensityAction_;
    case ColourMode::Ring: return ringAction_;
    default: break;  // pose, plane, label: MeasureFeature's View entries
  }
  return heightAction_;
}

void MainWindow::openFiles(const QStringList& paths) {
  QStringList clouds;
  for (const QString& path : paths) {
    if (ProjectFeature::isProjectPath(path)) {  // replaces what the window shows
      if (project_->maybeSave()) project_->open(path);
      return;
    }
  }
  for (const QString& path : paths) {
    if (isSlamResult(path)) {
      slam_->openResult(path);
    } else {
      clouds << path;
    }
  }
  if (!clouds.isEmpty()) loader_->open(clouds);
}

void MainWindow::showOpenDialog() {
  const QStringList paths = QFileDialog::getOpenFileNames(
      this, tr("Open point clouds, bags or SLAM results"), QString(),
      CloudLoader::fileDialogFilter() + tr(";;SLAM results (posetree.json)"));
  openFiles(paths);
}

void MainWindow::showAbout() {
  QMessageBox::about(this, tr("About Traverse"),
                     tr("<b>Traverse %1</b><p>Indoor mobile mapping and surveying.</p>")
                         .arg(QApplication::applicationVersion()));
}

void MainWindow::onLoaded(const LoadedFile& file) {
  std::vector<int> ids;
  ids.reserve(file.clouds.size());
  for (const StampedCloud& cloud : file.clouds) ids.push_back(view_->addCloud(cloud.cloud));
  if (file.octree) ids.push_back(view_->addOctree(file.octree));
  layers_->addFile(file, ids);
  if (!ids.empty()) recent_->add(file.path);
  fileLabel_->setText(QFileInfo(file.path).fileName());
  QStringList notes = file.warnings;
  if (file.moreInFile) {
    notes.prepend(tr("%1 holds more point clouds; showing the first %2")
                      .arg(QFileInfo(file.path).fileName())
                      .arg(file.clouds.size()));
  }
  statusBar()->showMessage(notes.join(QStringLiteral("; ")));
  updateStatus();
  updateColourActions();
}

void MainWindow::onSlamResultShown(const QString& folder) {
  fileLabel_->setText(QFileInfo(folder).fileName());
  recent_->add(folder);
  const int layer = slam_->cloudLayer();
  if (layers_->itemForLayer(layer) == nullptr && slam_->result() != nullptr) {
    layers_->addLayer(tr("%1 — SLAM cloud").arg(slam_->result()->name),
                      QDir(folder).filePath(QStringLiteral("cloud.ply")), layer,
                      view_->layerPointCount(layer));
  }
  updateColourActions();
}

void MainWindow::onLayerVisibility(int layerId, bool visible) {
  view_->setLayerVisible(layerId, visible);
  updateStatus();
}

QString MainWindow::pointCountText() const { return countLabel_->text(); }
QString MainWindow::fileText() const { return fileLabel_->text(); }

void MainWindow::updateStatus() {
  // In show-selected-only mode the result's layer is hidden and the selection is an overlay.
  const auto count =
      static_cast<qulonglong>(view_->renderedPointCount() + slam_->alonePointCount());
  QString text = tr("%1 points").arg(QLocale().toString(count));
  if (const QString selected = slam_->selectionText(); !selected.isEmpty()) {
    text += QStringLiteral(" · ") + selected;
  }
  countLabel_->setText(text);
}

void MainWindow::updateColourActions() {
  intensityAction_->setEnabled(view_->anyLayerHas(ColourMode::Intensity));
  ringAction_->setVisible(view_->anyLayerHas(ColourMode::Ring));
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (!localFiles(event->mimeData()).isEmpty()) event->acceptProposedAction();
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!project_->maybeSave()) {
    event->ignore();
    return;
  }
  acquire_->shutDown();  // a recording's bag is closed cleanly
  saveWindowSettings(*this);
  event->accept();
}

void MainWindow::dropEvent(QDropEvent* event) {
  const QStringList paths = localFiles(event->mimeData());
  if (paths.isEmpty()) return;
  event->acceptProposedAction();
  openFiles(paths);
}

}  // namespace traverse::gui
