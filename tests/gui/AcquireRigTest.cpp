// Acquire > Connect to Emulated Rig end to end under Xvfb: the menu entry simulates the walk,
// fills the dock's VLP-16 row (a free 127.0.0.1 port), connects and starts the emulator; the
// live view shows a revolution; 3 s recorded and stopped, the bag read back with the engine's
// bag reader; a recording paused and resumed (nothing of the pause in the bag, the events
// there), the disk minutes left and the reminder; Disconnect and the window's close stop the
// emulator; the walk played again keeps the sensor's clock running (no clock resync).
// Screenshots in tests/gui/artifacts/.
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStatusBar>
#include <QStorageInfo>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <iostream>
#include <memory>

#include "AcquireDockDriver.hpp"
#include "ImageChecks.hpp"
#include "WindowFixture.hpp"
#include "WindowTestMain.hpp"
#include "devices/Recorder.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"
#include "window/CloudView.hpp"
#include "window/MainWindow.hpp"
#include "window/acquire/AcquireDock.hpp"
#include "window/acquire/AcquireFeature.hpp"
#include "window/acquire/AcquireSession.hpp"
#include "window/acquire/EmulatedRig.hpp"

namespace traverse::gui::test {
namespace {

struct RigBag {
  std::size_t scans = 0, packets = 0;
  std::vector<double> hokuyoTimes, hokuyoStamps;  // /scan: record times, header stamps [s]
  std::vector<double> scanTimes, scanStamps;      // record times, first packets' firings [s]
  std::vector<QJsonObject> events;
  const QJsonObject* first(const QString& name) const {
    for (const auto& e : events) {
      if (e.value(QStringLiteral("event")).toString() == name) return &e;
    }
    return nullptr;
  }
};

RigBag readRigBag(const QString& path) {
  RigBag out;
  auto bag = BagReader::open(path.toStdString());
  if (!bag) {
    QTest::qFail(bag.error().message.c_str(), __FILE__, __LINE__);
    return out;
  }
  BagQuery q;
  q.topics = {"/velodyne_packets", "/traverse/events", "/scan"};
  const Status st = bag->read(q, [&](const BagMessageView& m) -> Status {
    if (m.connection->topic == "/scan") {
      auto scan = ros::decode<msg::LaserScan>(m.data, m.size);
      if (!scan) return scan.error();
      out.hokuyoTimes.push_back(m.time.toSec());
      out.hokuyoStamps.push_back(scan->header.stamp.toSec());
    } else if (m.connection->topic == "/velodyne_packets") {
      auto scan = ros::decode<msg::VelodyneScan>(m.data, m.size);
      if (!scan) return scan.error();
      ++out.scans;
      out.packets += scan->packets.size();
      out.scanTimes.push_back(m.time.toSec());
      out.scanStamps.push_back(scan->packets.empty() ? 0.0 : scan->packets.front().stamp.toSec());
    } else {
      auto text = ros::decodeString(m.data, m.size);
      if (!text) return text.error();
      out.events.push_back(QJsonDocument::fromJson(QByteArray::fromStdString(*text)).object());
    }
    return {};
  });
  if (!st) QTest::qFail(st.error().message.c_str(), __FILE__, __LINE__);
  return out;
}

}  // namespace

class AcquireRigTest : public QObject, AcquireDockDriver {
  Q_OBJECT

 public:
  AcquireRigTest() : AcquireDockDriver(window_) {}

 private slots:
  void initTestCase();
  void cleanupTestCase();
  void aRigFileSavesAndLoadsTheDevices();
  void theMenuEntryConnectsRecordsAndDisconnects();
  void aPauseLeavesItsTimeOut();
  void diskMinutesAndTheReminder();
  void closingTheWindowStopsTheEmulator();
  void theWalkRepeatsWithTheClockRunningOn();

 private:
  void connectRig();  // the menu entry, until the emulator sends
  void record(const QString& bag);
  void stop();

  QTemporaryDir scratch_;
  std::unique_ptr<MainWindow> window_;
};

void AcquireRigTest::initTestCase() {
  QVERIFY(scratch_.isValid());
  window_ = shownWindow();
  QVERIFY(window_ != nullptr);
  window_->resize(1280, 800);  // the tablet
}

void AcquireRigTest::cleanupTestCase() {
  if (window_ != nullptr) acquire()->shutDown();
  window_.reset();
}

void AcquireRigTest::connectRig() {
  QElapsedTimer clock;
  clock.start();
  acquire()->emulatedRigAction()->trigger();
  QVERIFY(dock()->isVisible());
  // The walk simulated once per window, then Connect and the emulator.
  QTRY_VERIFY_WITH_TIMEOUT(acquire()->emulatedVlp16() != nullptr, 90000);
  std::cout << "emulated rig sending " << clock.elapsed() << " ms after the menu entry\n";
  QCOMPARE(session()->state(), AcquireSession::State::Monitoring);
  QCOMPARE(acquire()->emulatedVlp16()->port(), session()->vlp16Port());
  QVERIFY(session()->vlp16Port() != 0);
  QVERIFY(child<QCheckBox>("acquireVlp16On")->isChecked());
  QCOMPARE(child<QLineEdit>("acquireVlp16")->text(), QStringLiteral("127.0.0.1:0"));
  QVERIFY(acquire()->emulatedHokuyo() != nullptr);
  QVERIFY(child<QCheckBox>("acquireHokuyoOn")->isChecked());
  QVERIFY(child<QLineEdit>("acquireHokuyo")->text().startsWith(QStringLiteral("127.0.0.1:")));
  QVERIFY(child<QLineEdit>("acquireHokuyo")->text() != QStringLiteral("127.0.0.1:0"));
  for (const char* off : {"acquireRplidarOn", "acquirePantiltOn", "acquireWebcamsOn"}) {
    QVERIFY2(!child<QCheckBox>(off)->isChecked(), off);
  }
  QTRY_COMPARE_WITH_TIMEOUT(cell(0, 1), QStringLiteral("connected"), 3000);
  QTRY_COMPARE_WITH_TIMEOUT(cell(1, 1), QStringLiteral("connected"), 5000);
  QCOMPARE(cell(0, 0), QStringLiteral("vlp16"));
  QCOMPARE(cell(1, 0), QStringLiteral("hokuyo"));
}

void AcquireRigTest::record(const QString& bag) {
  child<QLineEdit>("acquireBag")->setText(bag);
  click("acquireRecord");
  QTRY_VERIFY_WITH_TIMEOUT(session()->state() == AcquireSession::State::Recording, 3000);
}

void AcquireRigTest::stop() {
  QSignalSpy finished(session(), &AcquireSession::recordingFinished);
  click("acquireStop");
  QVERIFY(finished.wait(5000));
  QTRY_VERIFY_WITH_TIMEOUT(session()->state() == AcquireSession::State::Monitoring, 5000);
}

// Save Rig: the dock's devices into a rig file whose frames (what the SLAM reads) are kept;
// Load Rig: the fields back; bad files are one sentence in the dock.
void AcquireRigTest::aRigFileSavesAndLoadsTheDevices() {
  acquire()->workspaceAction()->trigger();
  const QString path = scratch_.filePath(QStringLiteral("rig.json"));
  const QByteArray frames = R"({"rig": "rover-2d", "trajectoryFrame": "base_link", "frames": [
    {"frame": "laser_horizontal", "parent": "base_link", "parentFromFrame": {"translation": [0, 0, 0], "quaternion": [0, 0, 0, 1]}},
    {"frame": "laser_vertical", "parent": "base_link", "parentFromFrame": {"translation": [0.1, 0, -0.05], "quaternion": [0, -0.707106781187, 0, 0.707106781187]}}]})";
  QFile file(path);
  QVERIFY(file.open(QIODevice::WriteOnly) && file.write(frames) == frames.size());
  file.close();
  devices::RecorderSettings rig;
  rig.vlp16 = devices::Endpoint{"127.0.0.2", 2368};
  rig.vlp16PositionPort = 8309;
  rig.hokuyo = devices::Endpoint{"127.0.0.3", 10940};
  rig.rplidar = "/dev/ttyUSB1";
  rig.webcams = {{"/dev/video0", "front"}, {"/dev/video2", "back"}};
  dock()->setDeviceFields(rig);
  QVERIFY(acquire()->saveRig(path));
  QVERIFY(dock()->statusText().startsWith(QStringLiteral("Saved the rig's devices")));
  QFile saved(path);
  QVERIFY(saved.open(QIODevice::ReadOnly));
  const QJsonObject j = QJsonDocument::fromJson(saved.readAll()).object();
  QCOMPARE(j.value(QStringLiteral("frames")),
           QJsonDocument::fromJson(frames).object().value(QStringLiteral("frames")));  // kept
  QCOMPARE(j.value(QStringLiteral("rig")).toString(), QStringLiteral("rover-2d"));
  const QJsonObject d = j.value(QStringLiteral("devices")).toObject();
  QCOMPARE(d.value(QStringLiteral("vlp16")).toString(), QStringLiteral("127.0.0.2:2368"));
  QCOMPARE(d.value(QStringLiteral("vlp16PositionPort")).toInt(), 8309);
  QCOMPARE(d.value(QStringLiteral("hokuyo")).toString(), QStringLiteral("127.0.0.3:10940"));
  QCOMPARE(d.value(QStringLiteral("rplidar")).toString(), QStringLiteral("/dev/ttyUSB1"));
  QVERIFY(!d.contains(QStringLiteral("pantilt")));
  const QJsonArray cams = d.value(QStringLiteral("webcams")).toArray();
  QCOMPARE(cams.size(), 2);
  QCOMPARE(cams[1].toObject().value(QStringLiteral("name")).toString(), QStringLiteral("back"));

  dock()->setDeviceFields(devices::RecorderSettings{});  // everything off
  QVERIFY(acquire()->loadRig(path));
  QVERIFY(child<QCheckBox>("acquireVlp16On")->isChecked());
  QCOMPARE(child<QLineEdit>("acquireVlp16")->text(), QStringLiteral("127.0.0.2:2368"));
  QVERIFY(child<QCheckBox>("acquireHokuyoOn")->isChecked());
  QCOMPARE(child<QLineEdit>("acquireHokuyo")->text(), QStringLiteral("127.0.0.3:10940"));
  QVERIFY(child<QCheckBox>("acquireRplidarOn")->isChecked());
  QVERIFY(!child<QCheckBox>("acquirePantiltOn")->isChecked());
  QCOMPARE(child<QLineEdit>("acquireWebcams")->text(), QStringLiteral("/dev/video0, /dev/video2"));
  auto settings = dock()->deviceSettings();
  QVERIFY(settings.ok());
  QCOMPARE(settings->webcams.size(), std::size_t{2});
  QCOMPARE(settings->vlp16PositionPort, 8309);

  // Bad files: one sentence each, the fields left as they were.
  const auto refused = [&](const QByteArray& text, const QString& start) {
    const QString bad = scratch_.filePath(QStringLiteral("bad.json"));
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
    f.write(text);
    f.close();
    QVERIFY(!acquire()->loadRig(bad));
    QVERIFY2(dock()->statusText().startsWith(bad + start), qPrintable(dock()->statusText()));
    QCOMPARE(child<QLineEdit>("acquireVlp16")->text(), QStringLiteral("127.0.0.2:2368"));
  };
  refused("{\"frames\": [", QStringLiteral(" is not a rig file (not a JSON object)"));
  refused("{\"frames\": []}", QStringLiteral(" names no devices (no \"devices\" object)"));
  refused("{\"devices\": {\"vlp16\": \"127.0.0.1:x\"}}", QStringLiteral(": devices.vlp16: "));
  refused("{\"devices\": {\"webcams\": [{\"source\": \"a.avi\", \"name\": \"2nd\"}]}}",
          QStringLiteral(": the webcam name '2nd' is not"));
  QVERIFY(!acquire()->loadRig(scratch_.filePath(QStringLiteral("missing.json"))));
  QVERIFY(dock()->statusText().startsWith(QStringLiteral("cannot read the rig file")));
  saveArtifact(window_->grab().toImage(), QStringLiteral("acquire_rig_file"));
}

void AcquireRigTest::theMenuEntryConnectsRecordsAndDisconnects() {
  connectRig();
  QVERIFY2(
      dock()->statusText().contains(
          QStringLiteral("Emulated rig: a VLP-16 on 127.0.0.1:%1").arg(session()->vlp16Port())),
      qPrintable(dock()->statusText()));
  // The live view: a revolution of the corridor.
  QTRY_VERIFY_WITH_TIMEOUT(acquire()->liveLayer() >= 0, 3000);
  CloudView* view = window_->view();
  QTRY_VERIFY_WITH_TIMEOUT(view->layerPointCount(acquire()->liveLayer()) > 10000, 3000);
  view->resetView();
  QVERIFY(nonBackgroundFraction(view->grabImage(), CloudView::backgroundColour()) > 0.01);
  saveArtifact(window_->grab().toImage(), QStringLiteral("acquire_rig_live"));
  std::cout << "emulated rig: VLP-16 on 127.0.0.1:" << session()->vlp16Port() << ", live scan of "
            << view->layerPointCount(acquire()->liveLayer()) << " points\n";

  const QString bag = scratch_.filePath(QStringLiteral("rig/three.bag"));
  record(bag);
  QTRY_VERIFY_WITH_TIMEOUT(session()->recordingSeconds() >= 3.0, 6000);
  saveArtifact(window_->grab().toImage(), QStringLiteral("acquire_rig_recording"));
  stop();
  const auto& report = *session()->lastReport();
  const RigBag contents = readRigBag(bag);
  std::cout << "emulated rig: " << report.seconds << " s recorded, " << contents.scans << " scans, "
            << contents.packets << " data packets, " << report.kernelDrops << " kernel and "
            << report.queueDrops << " queue drops\n";
  QCOMPARE(contents.scans, report.scans);
  QCOMPARE(contents.packets, report.dataPackets);
  // 600 rpm, 754 packets a second (the switch to recording misses ~0.1 s): measured 34 scans
  // and 2,446-2,530 packets in 3.33-3.42 s (10.0-10.2 scans/s, 734-739 packets/s); bounds 9
  // scans and 700 packets a second.
  QVERIFY(report.seconds >= 3.0);
  QVERIFY(contents.scans >= static_cast<std::size_t>(9 * report.seconds));
  QVERIFY(contents.packets >= static_cast<std::size_t>(700 * report.seconds));
  QCOMPARE(report.queueDrops, std::size_t{0});
  QVERIFY(contents.first(QStringLiteral("recording_stopped")) != nullptr);
  // The Hokuyo at 40 scans a second: bound 30 a second.
  std::cout << "emulated rig: " << contents.hokuyoTimes.size() << " Hokuyo scans\n";
  QCOMPARE(contents.hokuyoTimes.size(), report.hokuyoScans);
  QVERIFY(report.hokuyoScans >= static_cast<std::size_t>(30 * report.seconds));
  saveArtifact(window_->grab().toImage(), QStringLiteral("acquire_rig_stopped"));

  // Disconnect stops the emulator.
  click("acquireDisconnect");
  QTRY_VERIFY_WITH_TIMEOUT(session()->state() == AcquireSession::State::Idle, 5000);
  QVERIFY(acquire()->emulatedVlp16() == nullptr);
}

void AcquireRigTest::aPauseLeavesItsTimeOut() {
  connectRig();  // the walk made already: at once
  const QString bag = scratch_.filePath(QStringLiteral("rig/paused.bag"));
  record(bag);
  QTest::qWait(1500);
  click("acquirePause");
  QVERIFY(session()->paused());
  QCOMPARE(child<QPushButton>("acquirePause")->text(), QStringLiteral("Resume"));
  QVERIFY(child<QLabel>("acquireFigures")->text().contains(QStringLiteral("paused")));
  const quint64 atPause = session()->recordedMessages();
  QTest::qWait(1500);
  saveArtifact(window_->grab().toImage(), QStringLiteral("acquire_rig_paused"));
  QVERIFY(session()->recordedMessages() <= atPause + 2);  // the revolution in hand, an event
  QCOMPARE(cell(0, 1), QStringLiteral("connected"));      // the devices still watched
  QCOMPARE(cell(1, 1), QStringLiteral("connected"));
  click("acquirePause");
  QVERIFY(!session()->paused());
  QTest::qWait(1500);
  stop();
  const auto& report = *session()->lastReport();
  const RigBag contents = readRigBag(bag);
  const QJsonObject* paused = contents.first(QStringLiteral("paused"));
  const QJsonObject* resumed = contents.first(QStringLiteral("resumed"));
  QVERIFY(paused != nullptr && resumed != nullptr);
  const double from = paused->value(QStringLiteral("t")).toDouble();
  const double to = resumed->value(QStringLiteral("t")).toDouble();
  std::cout << "paused " << to - from << " s: " << contents.scans << " scans written, "
            << report.pausedMessages << " kept out\n";
  QVERIFY(to - from >= 1.4);  // the 1.5 s wait
  QCOMPARE(resumed->value(QStringLiteral("paused_s")).toDouble(), to - from);
  std::size_t before = 0, after = 0;
  for (std::size_t i = 0; i < contents.scans; ++i) {
    QVERIFY(!(contents.scanTimes[i] >= from && contents.scanTimes[i] <= to));
    QVERIFY(!(contents.scanStamps[i] >= from && contents.scanStamps[i] <= to));
    (contents.scanTimes[i] < from ? before : after) += 1;
  }
  std::size_t hokuyoBefore = 0, hokuyoAfter = 0;
  for (double t : contents.hokuyoTimes) {
    QVERIFY(!(t >= from && t <= to));
    (t < from ? hokuyoBefore : hokuyoAfter) += 1;
  }
  QVERIFY(hokuyoBefore >= 40 && hokuyoAfter >= 40);  // ~60 each side at 40 a second
  QVERIFY(before >= 10 && after >= 10);              // ~15 each side at 10 a second
  QVERIFY(report.pausedMessages >= 10);              // ~15 revolutions
  QVERIFY(std::abs(report.pausedSeconds - (to - from)) < 1e-6);
  click("acquireDisconnect");
  QTRY_VERIFY_WITH_TIMEOUT(session()->state() == AcquireSession::State::Idle, 5000);
}

void AcquireRigTest::diskMinutesAndTheReminder() {
  connectRig();
  child<QSpinBox>("acquireReminder")->setValue(1);
  QCOMPARE(session()->reminderSeconds(), 60.0);
  session()->setReminderSeconds(2.0);  // a minute is too long a wait for a test
  QSignalSpy warnings(session(), &AcquireSession::warning);
  record(scratch_.filePath(QStringLiteral("rig/disk.bag")));
  // The reminder, once, at 2 s recorded.
  QTRY_VERIFY_WITH_TIMEOUT(dock()->statusText().startsWith(QStringLiteral("Reminder: 00:02")),
                           4000);
  // The rate over a full window (the bag grows at each 0.5 s flush: within ~10 %).
  QTRY_VERIFY_WITH_TIMEOUT(session()->recordingSeconds() >= 5.5, 6000);
  QVERIFY(session()->diskMinutesLeft() > 0.0);
  // The estimate is the free space over the bag's recent growth.
  const double free = QStorageInfo(scratch_.path()).bytesAvailable();
  const double expected = free / session()->writeRate() / 60.0;
  std::cout << "disk: " << session()->diskMinutesLeft() << " min left at "
            << session()->writeRate() / 1e6 << " MB/s (" << free / 1e9
            << " GB free): " << dock()->diskText().toStdString() << "\n";
  QVERIFY(std::abs(session()->diskMinutesLeft() - expected) < 0.05 * expected);
  // The VLP-16 writes ~0.92 MB/s (754 packets of 1,206 bytes, their stamps, the bag's
  // records), the Hokuyo ~0.25 MB/s (40 scans of 1,081 ranges and intensities): measured 1.16.
  QVERIFY(session()->writeRate() > 0.9e6 && session()->writeRate() < 1.5e6);
  QVERIFY(dock()->diskText().startsWith(QStringLiteral("Disk: ")));
  QVERIFY(!session()->diskLow());  // the scratch disk holds hours of it
  // A threshold above what is left: the warning, once, and the line in red.
  session()->setDiskWarningMinutes(2.0 * session()->diskMinutesLeft());
  QTRY_VERIFY_WITH_TIMEOUT(dock()->diskText().startsWith(QStringLiteral("⚠")), 2000);
  QTRY_VERIFY_WITH_TIMEOUT(dock()->statusText().startsWith(QStringLiteral("Only ")), 2000);
  QVERIFY(child<QLabel>("acquireDisk")->styleSheet().contains(QStringLiteral("200, 40, 40")));
  QTest::qWait(600);
  int reminders = 0, disk = 0;
  for (const auto& w : warnings) {
    reminders += w.at(0).toString().startsWith(QStringLiteral("Reminder"));
    disk += w.at(0).toString().startsWith(QStringLiteral("Only "));
  }
  QCOMPARE(reminders, 1);
  QCOMPARE(disk, 1);
  QVERIFY(window_->statusBar()->currentMessage().startsWith(QStringLiteral("Only ")));
  dock()->findChild<QScrollArea*>()->ensureWidgetVisible(child<QLabel>("acquireDisk"));
  saveArtifact(window_->grab().toImage(), QStringLiteral("acquire_rig_disk_warning"));
  session()->setDiskWarningMinutes(10.0);
  stop();
  click("acquireDisconnect");
  QTRY_VERIFY_WITH_TIMEOUT(session()->state() == AcquireSession::State::Idle, 5000);
}

void AcquireRigTest::closingTheWindowStopsTheEmulator() {
  connectRig();
  record(scratch_.filePath(QStringLiteral("rig/closed.bag")));
  QTest::qWait(1000);
  QVERIFY(window_->close());
  QCOMPARE(session()->state(), AcquireSession::State::Idle);
  QVERIFY(acquire()->emulatedVlp16() == nullptr);
  const RigBag contents = readRigBag(scratch_.filePath(QStringLiteral("rig/closed.bag")));
  QVERIFY(contents.first(QStringLiteral("recording_stopped")) != nullptr);
}

// The walks' first 1.2 s played over and over into a recorder: every revolution and scan
// recorded, the stamps rising across the repeats, no clock_resync (the VLP-16's clock ran
// on) and one TCP connection (the Hokuyo's link stayed up).
void AcquireRigTest::theWalkRepeatsWithTheClockRunningOn() {
  auto source = simulateEmulatedRig(scratch_.filePath(QStringLiteral("walk")).toStdString());
  QVERIFY2(source.ok(), source.ok() ? "" : source.error().message.c_str());
  const auto& packets = *source->vlp16;
  auto head = std::make_shared<std::vector<devices::EmulatedDatagram>>();
  for (const auto& d : packets) {
    if (d.time - packets.front().time > 1.2) break;
    head->push_back(d);
  }
  const auto& scans = *source->hokuyo;
  auto scanHead = std::make_shared<std::vector<msg::LaserScan>>();
  for (const auto& scan : scans) {
    if (scan.header.stamp.toSec() - scans.front().header.stamp.toSec() > 1.2) break;
    scanHead->push_back(scan);
  }
  EmulatedHokuyo hokuyo(scanHead);
  QVERIFY(hokuyo.waitForPort() != 0);
  devices::RecorderSettings s;
  s.out = scratch_.filePath(QStringLiteral("rig/repeats.bag")).toStdString();
  s.vlp16 = devices::Endpoint{"127.0.0.1", 0};
  s.vlp16PositionPort = -1;
  s.hokuyo = devices::Endpoint{"127.0.0.1", hokuyo.waitForPort()};
  s.duration = 4.0;
  auto recorder = devices::Recorder::open(s);
  QVERIFY2(recorder.ok(), recorder.ok() ? "" : recorder.error().message.c_str());
  std::unique_ptr<EmulatedVlp16> emulator =
      std::make_unique<EmulatedVlp16>(head, (*recorder)->vlp16Port());
  auto report = (*recorder)->run();
  emulator.reset();
  hokuyo.stop();
  QVERIFY2(report.ok(), report.ok() ? "" : report.error().message.c_str());
  const RigBag contents = readRigBag(QString::fromStdString(s.out));
  double widest = 0.0;
  for (std::size_t i = 1; i < contents.scanStamps.size(); ++i) {
    QVERIFY(contents.scanStamps[i] > contents.scanStamps[i - 1]);
    widest = std::max(widest, contents.scanStamps[i] - contents.scanStamps[i - 1]);
  }
  std::cout << "repeats: a 1.2 s clip for 4 s, " << contents.scans << " scans, "
            << report->clockResyncs << " clock resyncs, widest stamp step " << widest << " s\n";
  QCOMPARE(report->clockResyncs, std::size_t{0});
  // 10 a second over 4 s and the last queued (one play of the clip: 12); measured 44.
  QVERIFY(contents.scans >= 36);
  QVERIFY(widest < 0.25);  // a revolution is 0.1 s; none lost at a repeat
  double hokuyoWidest = 0.0;
  for (std::size_t i = 1; i < contents.hokuyoStamps.size(); ++i) {
    QVERIFY(contents.hokuyoStamps[i] > contents.hokuyoStamps[i - 1]);
    hokuyoWidest = std::max(hokuyoWidest, contents.hokuyoStamps[i] - contents.hokuyoStamps[i - 1]);
  }
  std::cout << "repeats: " << contents.hokuyoStamps.size() << " Hokuyo scans over "
            << report->hokuyoConnections << " connection(s), widest stamp step " << hokuyoWidest
            << " s\n";
  QCOMPARE(report->hokuyoConnections, std::size_t{1});
  QVERIFY(contents.hokuyoStamps.size() >= 120);  // 40 a second over the ~3.5 s connected
  QVERIFY(hokuyoWidest < 0.06);                  // 25 ms apart; none lost at a repeat
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::AcquireRigTest)
#include "AcquireRigTest.moc"
