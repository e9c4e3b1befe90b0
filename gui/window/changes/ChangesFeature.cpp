#include "ChangesFeature.hpp"

#include <QAction>
#include <QDir>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QStatusBar>

#include "ChangeBoxes.hpp"
#include "ChangesDock.hpp"
#include "window/CloudLoader.hpp"
#include "window/CloudView.hpp"
#include "window/MainWindow.hpp"
#include "window/measure/MeasureFeature.hpp"
#include "window/measure/MeasurementsDock.hpp"

namespace traverse::gui {

ChangesFeature::ChangesFeature(MainWindow* window, QMenu* tools)
    : QObject(window),
      window_(window),
      action_(tools->addAction(tr("C&hanges…"))),
      dock_(new ChangesDock(window)),
      boxes_(std::make_unique<ChangeBoxes>(window->view())) {
  setObjectName(QStringLiteral("ChangesFeature"));
  action_->setObjectName(QStringLiteral("changesAction"));
  action_->setStatusTip(tr("Show a change detection's clusters (changes.json) over the cloud"));
  window->addDockWidget(Qt::RightDockWidgetArea, dock_);
  if (QDockWidget* measurements = window->measure()->measurementsDock()) {
    window->tabifyDockWidget(measurements, dock_);
  }
  dock_->hide();
  connect(action_, &QAction::triggered, this, [this] {
    dock_->show();
    dock_->raise();
    if (file_ == nullptr) showDialog();
  });
  connect(dock_, &ChangesDock::openRequested, this, &ChangesFeature::showDialog);
  connect(dock_, &ChangesDock::changeSelected, this, [this](int index) { boxes_->select(index); });
  connect(window->loader(), &CloudLoader::idle, this, [this] {
    if (waitingForCloud_) draw();
  });
}

ChangesFeature::~ChangesFeature() = default;

void ChangesFeature::showDialog() {
  const QString path = QFileDialog::getOpenFileName(window_, tr("Open changes"), QString(),
                                                    tr("Changes (changes.json *.json)"));
  if (!path.isEmpty()) (void)open(path);
}

Status ChangesFeature::open(const QString& path) {
  const QString file =
      QFileInfo(path).isDir() ? QDir(path).filePath(QStringLiteral("changes.json")) : path;
  QFile in(file);
  Result<changes::ChangesFile> read = Error::invalid("");
  if (!in.open(QIODevice::ReadOnly)) {
    read = Error::io(tr("Cannot read %1: %2").arg(file, in.errorString()).toStdString());
  } else {
    read = changes::readChangesJson(in.readAll().toStdString());
  }
  if (!read) {
    const QString message = QString::fromStdString(read.error().message);
    dock_->setStatus(message);
    window_->statusBar()->showMessage(message);
    emit finished(message);
    return read.error();
  }
  file_ = std::make_unique<changes::ChangesFile>(std::move(*read));
  path_ = file;
  dock_->show();
  dock_->raise();
  dock_->showFile(file, *file_);
  const QString ply = QFileInfo(file).dir().filePath(QStringLiteral("changes.ply"));
  if (window_->view()->layerCount() == 0 && QFileInfo::exists(ply)) {
    boxes_->clear();
    waitingForCloud_ = true;
    window_->openFiles({ply});
  } else {
    draw();
  }
  return {};
}

void ChangesFeature::draw() {
  waitingForCloud_ = false;
  if (file_ == nullptr) return;
  boxes_->show(file_->changes);
  const QString message =
      tr("%1 changes from %2").arg(file_->changes.size()).arg(QFileInfo(path_).filePath());
  window_->statusBar()->showMessage(message);
  emit finished(message);
}

}  // namespace traverse::gui
