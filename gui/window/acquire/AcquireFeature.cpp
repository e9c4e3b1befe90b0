#include "AcquireFeature.hpp"

#include <QAction>
#include <QDateTime>
#include <QDir>
#include <QFileDialog>
#include <QMenu>
#include <QMenuBar>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtConcurrent>

#include "AcquireDock.hpp"
#include "AcquireSession.hpp"
#include "devices/RigFile.hpp"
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
  rigAction_ = menu->addAction(tr("Connect to &Emulated Rig"));
  rigAction_->setObjectName(QStringLiteral("acquireEmulatedRigAction"));
  rigAction_->setStatusTip(tr("Try the workspace without hardware: a VLP-16 emulated on "
                              "127.0.0.1, streaming a simulated corridor walk"));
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
  connect(rigAction_, &QAction::triggered, this, &AcquireFeature::onEmulatedRig);
  connect(&rigSimulation_,
          &QFutureWatcher<std::pair<std::optional<EmulatedRigSource>, QString>>::finished, this,
          [this] {
            const auto [source, error] = rigSimulation_.result();
            rigAction_->setEnabled(true);
            if (!source) {
              dock_->setStatus(tr("The emulated rig could not be made: %1").arg(error));
              return;
            }
            rigSource_ = source;
            connectEmulatedRig();
          });
  connect(session_, &AcquireSession::stateChanged, this, &AcquireFeature::onSessionState);
  connect(dock_, &AcquireDock::connectClicked, this, &AcquireFeature::onConnect);
  connect(dock_, &AcquireDock::recordClicked, this, &AcquireFeature::onRecord);
  connect(dock_, &AcquireDock::processClicked, this, &AcquireFeature::processLastRecording);
  connect(dock_, &AcquireDock::chooseBagClicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(window_, tr("Record to"), dock_->bagPath(),
                                                      tr("ROS bags (*.bag);;MCAP (*.mcap)"));
    if (!path.isEmpty()) dock_->setBagPath(path);
  });
  connect(dock_, &AcquireDock::loadRigClicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(window_, tr("Load Rig"), QString(),
                                                      tr("Rig files (*.json)"));
    if (!path.isEmpty()) (void)loadRig(path);
  });
  connect(dock_, &AcquireDock::saveRigClicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(window_, tr("Save Rig"),
                                                      QStringLiteral("rig.json"),
                                                      tr("Rig files (*.json)"));
    if (!path.isEmpty()) (void)saveRig(path);
  });
  connect(session_, &AcquireSession::liveScan, this,
          [this](const PointCloud& cloud, const QString&) { showLive(cloud); });
  connect(session_, &AcquireSession::failed, this, [this](const QString& message) {
    dock_->setStatus(message);
    window_->statusBar()->showMessage(message);
  });
  connect(session_, &AcquireSession::warning, this, [this](const QString& message) {
    window_->statusBar()->showMessage(message);  // seen with the dock scrolled elsewhere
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

AcquireFeature::~AcquireFeature() {
  rigSimulation_.waitForFinished();
  shutDown();
}

void AcquireFeature::shutDown() {
  session_->shutDown();
  rigConnecting_ = false;
  emulated_.reset();
  emulatedHokuyo_.reset();
}

void AcquireFeature::onEmulatedRig() {
  action_->trigger();  // the dock shown
  if (session_->state() != AcquireSession::State::Idle) {
    dock_->setStatus(tr("Disconnect the devices before connecting the emulated rig."));
    return;
  }
  if (rigSource_) {
    connectEmulatedRig();
    return;
  }
  if (rigSimulation_.isRunning()) return;
  rigFolder_ = std::make_unique<QTemporaryDir>(QDir::temp().filePath(QStringLiteral("traverse-rig-XXXXXX")));
  if (!rigFolder_->isValid()) {
    dock_->setStatus(tr("The emulated rig needs a temporary folder: %1").arg(rigFolder_->errorString()));
    return;
  }
  rigAction_->setEnabled(false);
  dock_->setStatus(tr("Simulating %1 s of walks along %2 and in %3 for the emulated VLP-16 "
                      "and Hokuyo…")
                       .arg(kEmulatedRigSeconds)
                       .arg(QLatin1String(kEmulatedRigScene), QLatin1String(kEmulatedRigHokuyoScene)));
  const std::string folder = rigFolder_->path().toStdString();
  rigSimulation_.setFuture(QtConcurrent::run([folder] {
    auto made = simulateEmulatedRig(folder);
    using Made = std::pair<std::optional<EmulatedRigSource>, QString>;
    return made ? Made(*made, QString())
                : Made(std::nullopt, QString::fromStdString(made.error().message));
  }));
}

// The Hokuyo listening first (the recorder connects to it), the VLP-16 on a free port of
// 127.0.0.1; its emulator follows once the port is bound.
void AcquireFeature::connectEmulatedRig() {
  if (session_->state() != AcquireSession::State::Idle) return;
  emulatedHokuyo_ = std::make_unique<EmulatedHokuyo>(rigSource_->hokuyo);
  const std::uint16_t hokuyoPort = emulatedHokuyo_->waitForPort();
  if (hokuyoPort == 0) {
    emulatedHokuyo_.reset();
    dock_->setStatus(tr("The emulated Hokuyo could not listen on 127.0.0.1."));
    return;
  }
  devices::RecorderSettings rig;
  rig.vlp16 = devices::Endpoint{"127.0.0.1", 0};
  rig.hokuyo = devices::Endpoint{"127.0.0.1", hokuyoPort};
  dock_->setDeviceFields(rig);
  onConnect();
  rigConnecting_ = session_->state() != AcquireSession::State::Idle;
  if (!rigConnecting_) emulatedHokuyo_.reset();
}

void AcquireFeature::onSessionState() {
  const auto state = session_->state();
  if (state == AcquireSession::State::Idle) {
    rigConnecting_ = false;
    emulated_.reset();  // Disconnect, or the connection failed
    emulatedHokuyo_.reset();
  } else if (state == AcquireSession::State::Monitoring && rigConnecting_ && emulated_ == nullptr &&
             session_->vlp16Port() != 0) {
    rigConnecting_ = false;
    emulated_ = std::make_unique<EmulatedVlp16>(rigSource_->vlp16, session_->vlp16Port());
    dock_->setStatus(tr("Emulated rig: a VLP-16 on 127.0.0.1:%1 and a Hokuyo on 127.0.0.1:%2 "
                        "(simulated walks in %3 and %4, %5 s, repeating)")
                         .arg(session_->vlp16Port())
                         .arg(emulatedHokuyo_ ? emulatedHokuyo_->waitForPort() : 0)
                         .arg(QLatin1String(kEmulatedRigScene), QLatin1String(kEmulatedRigHokuyoScene))
                         .arg(kEmulatedRigSeconds));
  }
}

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

Status AcquireFeature::loadRig(const QString& path) {
  if (session_->state() != AcquireSession::State::Idle) {
    const Status busy = Error::invalid("Disconnect the devices before loading a rig.");
    dock_->setStatus(QString::fromStdString(busy.error().message));
    return busy;
  }
  auto rig = devices::readRigDevices(path.toStdString());
  if (!rig) {
    dock_->setStatus(QString::fromStdString(rig.error().message));
    return rig.error();
  }
  dock_->setDeviceFields(*rig);
  dock_->setStatus(tr("Loaded the rig %1").arg(path));
  return {};
}

Status AcquireFeature::saveRig(const QString& path) {
  auto devices = dock_->deviceSettings();
  Status st = devices ? devices::writeRigDevices(path.toStdString(), *devices)
                      : Status(devices.error());
  dock_->setStatus(st ? tr("Saved the rig's devices to %1").arg(path)
                      : QString::fromStdString(st.error().message));
  return st;
}

void AcquireFeature::processLastRecording() {
  if (lastBag_.isEmpty()) return;
  SlamWorkspace* slam = window_->slam();
  slam->showDialog();
  slam->dialog()->setBagFile(lastBag_);
}

}  // namespace traverse::gui
