#include "AcquireDock.hpp"

#include <QCheckBox>
#include <QFileInfo>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "AcquireSession.hpp"

namespace traverse::gui {
namespace {

constexpr int kTouchHeight = 48;  // [px] buttons a finger can hit on a tablet

QPushButton* touchButton(const QString& text, const char* name, QWidget* parent) {
  auto* b = new QPushButton(text, parent);
  b->setObjectName(QLatin1String(name));
  b->setMinimumHeight(kTouchHeight);
  return b;
}

QLineEdit* field(const QString& text, const char* name, QWidget* parent) {
  auto* e = new QLineEdit(text, parent);
  e->setObjectName(QLatin1String(name));
  e->setMinimumHeight(36);
  return e;
}

QCheckBox* check(const QString& text, const char* name, bool on, QWidget* parent) {
  auto* c = new QCheckBox(text, parent);
  c->setObjectName(QLatin1String(name));
  c->setChecked(on);
  c->setMinimumHeight(36);
  return c;
}

QString sizeText(qint64 bytes) {
  return QLocale().formattedDataSize(bytes, 1, QLocale::DataSizeTraditionalFormat);
}

}  // namespace

AcquireDock::AcquireDock(AcquireSession* session, QWidget* parent)
    : QDockWidget(tr("Acquire"), parent), session_(session) {
  setObjectName(QStringLiteral("AcquireDock"));
  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);
  layout->addWidget(buildDevices());
  auto* buttons = new QHBoxLayout;
  connect_ = touchButton(tr("Connect"), "acquireConnect", body);
  disconnect_ = touchButton(tr("Disconnect"), "acquireDisconnect", body);
  buttons->addWidget(connect_);
  buttons->addWidget(disconnect_);
  layout->addLayout(buttons);
  state_ = new QLabel(body);
  state_->setObjectName(QStringLiteral("acquireState"));
  layout->addWidget(state_);
  table_ = new QTableWidget(0, 5, body);
  table_->setObjectName(QStringLiteral("acquireDevices"));
  table_->setHorizontalHeaderLabels(
      {tr("Device"), tr("State"), tr("Rate /s"), tr("Messages"), tr("Last event")});
  table_->horizontalHeader()->setStretchLastSection(true);
  for (int col = 0; col < 4; ++col) {
    table_->horizontalHeader()->setSectionResizeMode(col, QHeaderView::ResizeToContents);
  }
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setMinimumHeight(110);
  layout->addWidget(table_);
  layout->addWidget(buildRecording());
  status_ = new QLabel(body);
  status_->setObjectName(QStringLiteral("acquireStatus"));
  status_->setWordWrap(true);
  layout->addWidget(status_);
  layout->addStretch();
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(body);
  scroll->setWidgetResizable(true);
  setWidget(scroll);

  connect(connect_, &QPushButton::clicked, this, &AcquireDock::connectClicked);
  connect(disconnect_, &QPushButton::clicked, session_, &AcquireSession::disconnectDevices);
  connect(record_, &QPushButton::clicked, this, &AcquireDock::recordClicked);
  connect(stop_, &QPushButton::clicked, session_, &AcquireSession::stopRecording);
  connect(marker_, &QPushButton::clicked, this, [this] {
    const QString label = session_->addMarker();
    if (!label.isEmpty()) setStatus(tr("Added %1").arg(label));
  });
  connect(pause_, &QPushButton::clicked, this, [this] {
    if (session_->paused() ? session_->resumeRecording() : session_->pauseRecording()) {
      setStatus(session_->paused() ? tr("Paused: nothing is written until Resume")
                                   : tr("Recording again"));
    }
  });
  connect(reminder_, QOverload<int>::of(&QSpinBox::valueChanged), this,
          [this](int minutes) { session_->setReminderSeconds(minutes * 60.0); });
  connect(session_, &AcquireSession::warning, this, &AcquireDock::setStatus);
  connect(process_, &QPushButton::clicked, this, &AcquireDock::processClicked);
  connect(chooseBag_, &QPushButton::clicked, this, &AcquireDock::chooseBagClicked);
  connect(loadRig_, &QPushButton::clicked, this, &AcquireDock::loadRigClicked);
  connect(saveRig_, &QPushButton::clicked, this, &AcquireDock::saveRigClicked);
  connect(session_, &AcquireSession::stateChanged, this, &AcquireDock::update);
  connect(session_, &AcquireSession::statusChanged, this, &AcquireDock::update);
  update();
}

QWidget* AcquireDock::buildDevices() {
  auto* box = new QGroupBox(tr("Devices"), this);
  auto* grid = new QGridLayout(box);
  vlp16On_ = check(tr("VLP-16 (UDP)"), "acquireVlp16On", true, box);
  vlp16_ = field(QStringLiteral("127.0.0.1:2368"), "acquireVlp16", box);
  hokuyoOn_ = check(tr("Hokuyo (TCP)"), "acquireHokuyoOn", false, box);
  hokuyo_ = field(QStringLiteral("127.0.0.1:10940"), "acquireHokuyo", box);
  rplidarOn_ = check(tr("RPLidar A1 (serial)"), "acquireRplidarOn", false, box);
  rplidar_ = field(QStringLiteral("/dev/ttyUSB0"), "acquireRplidar", box);
  pantiltOn_ = check(tr("Pan-tilt (serial)"), "acquirePantiltOn", false, box);
  pantilt_ = field(QStringLiteral("/dev/ttyACM0"), "acquirePantilt", box);
  webcamsOn_ = check(tr("Webcams"), "acquireWebcamsOn", false, box);
  webcams_ = field(QStringLiteral("/dev/video0"), "acquireWebcams", box);
  webcams_->setToolTip(tr("Devices, video files or URLs, separated by commas: the first is "
                          "the front camera, the second the back one"));
  const std::pair<QCheckBox*, QLineEdit*> rows[] = {{vlp16On_, vlp16_},
                                                    {hokuyoOn_, hokuyo_},
                                                    {rplidarOn_, rplidar_},
                                                    {pantiltOn_, pantilt_},
                                                    {webcamsOn_, webcams_}};
  int row = 0;
  for (const auto& [on, edit] : rows) {
    grid->addWidget(on, row, 0);
    grid->addWidget(edit, row++, 1);
  }
  loadRig_ = touchButton(tr("Load Rig…"), "acquireLoadRig", box);
  loadRig_->setToolTip(tr("The devices of a rig file (rig.json)"));
  saveRig_ = touchButton(tr("Save Rig…"), "acquireSaveRig", box);
  saveRig_->setToolTip(tr("These devices into a rig file (rig.json; its frames are kept)"));
  auto* rig = new QHBoxLayout;
  rig->addWidget(loadRig_);
  rig->addWidget(saveRig_);
  grid->addLayout(rig, row, 0, 1, 2);
  return box;
}

QWidget* AcquireDock::buildRecording() {
  auto* box = new QGroupBox(tr("Recording"), this);
  auto* layout = new QVBoxLayout(box);
  auto* path = new QHBoxLayout;
  bag_ = field(QString(), "acquireBag", box);
  chooseBag_ = touchButton(tr("…"), "acquireChooseBag", box);
  chooseBag_->setMaximumWidth(60);
  path->addWidget(bag_);
  path->addWidget(chooseBag_);
  layout->addLayout(path);
  auto* buttons = new QHBoxLayout;
  record_ = touchButton(tr("Record"), "acquireRecord", box);
  pause_ = touchButton(tr("Pause"), "acquirePause", box);
  marker_ = touchButton(tr("Marker"), "acquireMarker", box);
  stop_ = touchButton(tr("Stop"), "acquireStop", box);
  buttons->addWidget(record_);
  buttons->addWidget(pause_);
  buttons->addWidget(marker_);
  buttons->addWidget(stop_);
  layout->addLayout(buttons);
  auto* remind = new QHBoxLayout;
  remind->addWidget(new QLabel(tr("Remind me after"), box));
  reminder_ = new QSpinBox(box);
  reminder_->setObjectName(QStringLiteral("acquireReminder"));
  reminder_->setRange(0, 24 * 60);
  reminder_->setSuffix(tr(" min"));
  reminder_->setSpecialValueText(tr("never"));
  reminder_->setMinimumHeight(36);
  remind->addWidget(reminder_);
  remind->addStretch();
  layout->addLayout(remind);
  disk_ = new QLabel(box);
  disk_->setObjectName(QStringLiteral("acquireDisk"));
  disk_->setWordWrap(true);
  layout->addWidget(disk_);
  figures_ = new QLabel(box);
  figures_->setObjectName(QStringLiteral("acquireFigures"));
  figures_->setWordWrap(true);
  QFont big = figures_->font();
  big.setPointSizeF(big.pointSizeF() * 1.3);
  figures_->setFont(big);
  layout->addWidget(figures_);
  process_ = touchButton(tr("Process this recording"), "acquireProcess", box);
  process_->setEnabled(false);
  layout->addWidget(process_);
  return box;
}

Result<devices::RecorderSettings> AcquireDock::deviceSettings() const {
  devices::RecorderSettings s;
  if (vlp16On_->isChecked()) {
    auto e = devices::parseEndpoint(vlp16_->text().trimmed().toStdString(), 2368);
    if (!e) return Error::invalid("VLP-16: " + e.error().message);
    s.vlp16 = *e;
    // A free data port (0) takes a free position port too, so nothing else's 8308 is asked
    // for; a sensor's own port keeps its position packets on 8308 (or a rig file's port).
    s.vlp16PositionPort = e->port == 0 && positionPort_ >= 0 ? 0 : positionPort_;
  }
  if (hokuyoOn_->isChecked()) {
    auto e = devices::parseEndpoint(hokuyo_->text().trimmed().toStdString(), 10940);
    if (!e) return Error::invalid("Hokuyo: " + e.error().message);
    s.hokuyo = *e;
  }
  if (rplidarOn_->isChecked()) s.rplidar = rplidar_->text().trimmed().toStdString();
  if (pantiltOn_->isChecked()) s.pantilt = pantilt_->text().trimmed().toStdString();
  if (webcamsOn_->isChecked()) {
    for (const QString& source : webcams_->text().split(QLatin1Char(','), Qt::SkipEmptyParts)) {
      s.webcams.push_back(
          {source.trimmed().toStdString(), devices::defaultWebcamName(s.webcams.size())});
    }
  }
  if (!s.vlp16 && !s.hokuyo && s.rplidar.empty() && s.pantilt.empty() && s.webcams.empty()) {
    return Error::invalid("Choose at least one device to connect.");
  }
  return s;
}

void AcquireDock::setDeviceFields(const devices::RecorderSettings& s) {
  vlp16On_->setChecked(s.vlp16.has_value());
  if (s.vlp16) vlp16_->setText(QString::fromStdString(s.vlp16->text()));
  positionPort_ = s.vlp16 ? s.vlp16PositionPort : 8308;
  hokuyoOn_->setChecked(s.hokuyo.has_value());
  if (s.hokuyo) hokuyo_->setText(QString::fromStdString(s.hokuyo->text()));
  rplidarOn_->setChecked(!s.rplidar.empty());
  if (!s.rplidar.empty()) rplidar_->setText(QString::fromStdString(s.rplidar));
  pantiltOn_->setChecked(!s.pantilt.empty());
  if (!s.pantilt.empty()) pantilt_->setText(QString::fromStdString(s.pantilt));
  webcamsOn_->setChecked(!s.webcams.empty());
  QStringList sources;
  for (const auto& w : s.webcams) sources << QString::fromStdString(w.source);
  if (!sources.isEmpty()) webcams_->setText(sources.join(QStringLiteral(", ")));
}

void AcquireDock::setBagPath(const QString& path) { bag_->setText(path); }
QString AcquireDock::bagPath() const { return bag_->text().trimmed(); }
void AcquireDock::setStatus(const QString& sentence) { status_->setText(sentence); }
QString AcquireDock::statusText() const { return status_->text(); }
void AcquireDock::setProcessEnabled(bool enabled) { process_->setEnabled(enabled); }

// "Disk: N min left" while recording (red, with a warning sign, under the threshold).
void AcquireDock::updateDisk() {
  const double minutes = session_->diskMinutesLeft();
  if (session_->state() != AcquireSession::State::Recording || minutes < 0.0) {
    disk_->setText(session_->paused() ? tr("Disk: not written while paused") : QString());
    disk_->setStyleSheet(QString());
    return;
  }
  const QString left = minutes >= 600.0 ? tr("%1 h").arg(minutes / 60.0, 0, 'f', 0)
                                        : tr("%1 min").arg(minutes, 0, 'f', minutes < 10 ? 1 : 0);
  const QString text = tr("Disk: %1 left (%2 free, %3/s)")
                           .arg(left, sizeText(session_->diskFreeBytes()),
                                sizeText(static_cast<qint64>(session_->writeRate())));
  if (session_->diskLow()) {
    disk_->setText(tr("⚠ %1: under %2 min").arg(text).arg(session_->diskWarningMinutes(), 0, 'f', 0));
    disk_->setStyleSheet(QStringLiteral("color: rgb(200, 40, 40); font-weight: bold;"));
  } else {
    disk_->setText(text);
    disk_->setStyleSheet(QString());
  }
}

QString AcquireDock::diskText() const { return disk_->text(); }

void AcquireDock::update() {
  using State = AcquireSession::State;
  const State s = session_->state();
  const bool idle = s == State::Idle;
  for (QWidget* w : std::initializer_list<QWidget*>{vlp16On_, vlp16_, hokuyoOn_, hokuyo_, rplidarOn_,
                                                    rplidar_, pantiltOn_, pantilt_, webcamsOn_,
                                                    webcams_, loadRig_}) {
    w->setEnabled(idle);
  }
  connect_->setEnabled(idle);
  disconnect_->setEnabled(s == State::Connecting || s == State::Monitoring || s == State::Recording);
  record_->setEnabled(s == State::Monitoring);
  bag_->setEnabled(s != State::Recording && s != State::Switching);
  chooseBag_->setEnabled(bag_->isEnabled());
  marker_->setEnabled(s == State::Recording);
  pause_->setEnabled(s == State::Recording);
  pause_->setText(session_->paused() ? tr("Resume") : tr("Pause"));
  stop_->setEnabled(s == State::Recording);
  QString state = session_->stateText();
  if (session_->vlp16Port() != 0 && !idle) {
    state += tr(" · VLP-16 on port %1").arg(session_->vlp16Port());
  }
  state_->setText(state);

  const auto& devices = session_->devices();
  table_->setRowCount(static_cast<int>(devices.size()));
  for (int row = 0; row < table_->rowCount(); ++row) {
    const DeviceStatus& d = devices[static_cast<std::size_t>(row)];
    const QString cells[] = {d.device, d.state, QString::number(d.rate, 'f', 1),
                             QLocale().toString(d.messages), d.lastEvent};
    for (int col = 0; col < 5; ++col) {
      QTableWidgetItem* item = table_->item(row, col);
      if (item == nullptr) table_->setItem(row, col, item = new QTableWidgetItem);
      if (item->text() != cells[col]) item->setText(cells[col]);
      if (col == 1) {
        item->setForeground(d.state == tr("silent") ? QColor(200, 40, 40) : palette().text().color());
      }
    }
  }
  updateDisk();
  if (s == State::Recording) {
    const int secs = static_cast<int>(session_->recordedSeconds());
    figures_->setText(tr("%6 %1:%2 · %3 messages · %4 · markers: %5")
                          .arg(secs / 60, 2, 10, QLatin1Char('0'))
                          .arg(secs % 60, 2, 10, QLatin1Char('0'))
                          .arg(QLocale().toString(session_->recordedMessages()))
                          .arg(sizeText(session_->bagBytes()))
                          .arg(session_->markers())
                          .arg(session_->paused() ? tr("❚❚ paused") : tr("●")));
  } else if (session_->lastReport()) {
    figures_->setText(tr("Last: %1 · %2 messages · %3")
                          .arg(QFileInfo(session_->bagPath()).fileName())
                          .arg(QLocale().toString(session_->recordedMessages()))
                          .arg(sizeText(session_->bagBytes())));
  } else {
    figures_->clear();
  }
}

}  // namespace traverse::gui
