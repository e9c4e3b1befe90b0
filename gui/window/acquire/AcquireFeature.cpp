#include "AcquireFeature.hpp"

#include <QAction>
#include <QDateTime>
#include <QDir>
#include <QFileDialog>
#include <QMenu>
#include <QMenuBar>
#include <QStatusBar>

#include "AcquireDock.hpp"
#include "AcquireSession.hpp"
#include "window/CloudView.hpp"
#include "window/MainWindow.hpp"
#include "window/measure/MeasureFeature.hpp"
#include "window/measure/MeasurementsDock.hpp"
#include "window/project/ProjectFeature.hpp"
#include "window/slam/SlamDialog.hpp"
#include "window/slam/SlamWorkspace.hpp"

namespace traverse::gui {

AcquireFeature::AcquireFeature(MainWindow* window)
    : QObject(window),
      window_(window),
      session_(new AcquireSession(this)),
      dock_(new AcquireDock(session_, window)) {
  setObjectName(QStringLiteral("AcquireFeature"));
  auto* menu = new QMenu(tr("&Acquire"), window->menuBar());
  const QList<QAction*> menus = window->menuBar()->actions();  // Help stays the last
  window->menuBar()->insertMenu(menus.isEmpty() ? nullptr : menus.last(), menu);
  action_ = menu->addAction(tr("Acquire &Workspace…"));
  action_->setObjectName(QStringLiteral("acquireAction"));
  action_->setStatusTip(tr("Connect the rig's devices, see them live and record a bag"));
  window->addDockWidget(Qt::RightDockWidgetArea, dock_);
  if (QDockWidget* measurements = window->measure()->measurementsDock()) {
    window->tabifyDockWidget(measurements, dock_);  // the whole height for the controls
  }
  dock_->hide();
  connect(action_, &QAction::triggered, this, [this] {
    if (dock_->bagPath().isEmpty()) dock_->setBagPath(suggested_ = defaultBagPath());
    dock_->show();
    dock_->raise();
  });
  connect(dock_, &AcquireDock::connectClicked, this, &AcquireFeature::onConnect);
  connect(dock_, &AcquireDock::recordClicked, this, &AcquireFeature::onRecord);
  connect(dock_, &AcquireDock::processClicked, this, &AcquireFeature::processLastRecording);
  connect(dock_, &AcquireDock::chooseBagClicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(window_, tr("Record to"), dock_->bagPath(),
                                                      tr("ROS bags (*.bag);;MCAP (*.mcap)"));
    if (!path.isEmpty()) dock_->setBagPath(path);
  });
  connect(session_, &AcquireSession::liveScan, this,
          [this](const PointCloud& cloud, const QString&) { showLive(cloud); });
  connect(session_, &AcquireSession::failed, this, [this](const QString& message) {
    dock_->setStatus(message);
    window_->statusBar()->showMessage(message);
  });
  connect(session_, &AcquireSession::recordingFinished, this,
          [this](const QString& bag, const QString& summary) {
            lastBag_ = bag;
            dock_->setStatus(tr("Recorded %1").arg(summary));
            dock_->setProcessEnabled(true);
            if (dock_->bagPath() == bag || dock_->bagPath() == suggested_) {
              dock_->setBagPath(suggested_ = defaultBagPath());
            }
          });
}

AcquireFeature::~AcquireFeature() = default;

void AcquireFeature::shutDown() { session_->shutDown(); }

QString AcquireFeature::defaultBagPath() const {
  const QString project = window_->project()->folder();
  const QString folder = project.isEmpty()
                             ? QDir::home().filePath(QStringLiteral("Traverse/recordings"))
                             : QDir(project).filePath(QStringLiteral("recordings"));
  const QString name = QStringLiteral("session-%1.bag")
                           .arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss")));
  return QDir(folder).filePath(name);
}

void AcquireFeature::onConnect() {
  auto settings = dock_->deviceSettings();
  Status st = settings ? session_->connectDevices(*settings) : Status(settings.error());
  dock_->setStatus(st ? tr("Connecting…") : QString::fromStdString(st.error().message));
}

void AcquireFeature::onRecord() {
  if (dock_->bagPath().isEmpty()) dock_->setBagPath(suggested_ = defaultBagPath());
  const Status st = session_->startRecording(dock_->bagPath());
  dock_->setStatus(st ? tr("Recording to %1").arg(dock_->bagPath())
                      : QString::fromStdString(st.error().message));
}

void AcquireFeature::showLive(const PointCloud& cloud) {
  CloudView* view = window_->view();
  if (liveLayer_ < 0 || !view->replaceCloud(liveLayer_, cloud)) {
    liveLayer_ = view->addCloud(cloud);
    view->resetView();  // framed on the first scan; the operator's camera kept after
  }
  window_->updateStatus();
}

void AcquireFeature::processLastRecording() {
  if (lastBag_.isEmpty()) return;
  SlamWorkspace* slam = window_->slam();
  slam->showDialog();
  slam->dialog()->setBagFile(lastBag_);
}

}  // namespace traverse::gui
