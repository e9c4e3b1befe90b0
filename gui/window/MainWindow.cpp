#include "MainWindow.hpp"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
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
#include "window/measure/MeasureFeature.hpp"

namespace traverse::gui {
namespace {

QStringList localFiles(const QMimeData* mime) {
  QStringList paths;
  if (mime == nullptr || !mime->hasUrls()) return paths;
  for (const QUrl& url : mime->urls()) {
    if (url.isLocalFile() && QFileInfo(url.toLocalFile()).isFile()) paths << url.toLocalFile();
  }
  return paths;
}

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      view_(new CloudView(this)),
      layers_(new LayersDock(this)),
      loader_(new CloudLoader(this)),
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
  createHelpMenu();
  connect(loader_, &CloudLoader::loaded, this, &MainWindow::onLoaded);
  connect(loader_, &CloudLoader::cancelled, this, [this](const QString& path) {
    statusBar()->showMessage(tr("Opening %1 was cancelled").arg(QFileInfo(path).fileName()));
  });
  connect(layers_, &LayersDock::layerVisibilityChanged, this, &MainWindow::onLayerVisibility);
  updateStatus();
  updateColourActions();
  installMeasuring(this);  // Edit, Measure menus; Measurements and Section docks
  resize(1280, 800);
}

void MainWindow::createFileMenu() {
  QMenu* menu = menuBar()->addMenu(tr("&File"));
  QAction* open = menu->addAction(tr("&Open..."), this, &MainWindow::showOpenDialog);
  open->setShortcut(QKeySequence::Open);
  menu->addSeparator();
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
  menu->addSeparator();
  menu->addAction(layers_->toggleViewAction());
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
  if (!paths.isEmpty()) loader_->open(paths);
}

void MainWindow::showOpenDialog() {
  const QStringList paths = QFileDialog::getOpenFileNames(
      this, tr("Open point clouds or bags"), QString(), CloudLoader::fileDialogFilter());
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
  layers_->addFile(file, ids);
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

void MainWindow::onLayerVisibility(int layerId, bool visible) {
  view_->setLayerVisible(layerId, visible);
  updateStatus();
}

QString MainWindow::pointCountText() const { return countLabel_->text(); }
QString MainWindow::fileText() const { return fileLabel_->text(); }

void MainWindow::updateStatus() {
  const auto count = static_cast<qulonglong>(view_->renderedPointCount());
  countLabel_->setText(tr("%1 points").arg(QLocale().toString(count)));
}

void MainWindow::updateColourActions() {
  intensityAction_->setEnabled(view_->anyLayerHas(ColourMode::Intensity));
  ringAction_->setVisible(view_->anyLayerHas(ColourMode::Ring));
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (!localFiles(event->mimeData()).isEmpty()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  const QStringList paths = localFiles(event->mimeData());
  if (paths.isEmpty()) return;
  event->acceptProposedAction();
  openFiles(paths);
}

}  // namespace traverse::gui
