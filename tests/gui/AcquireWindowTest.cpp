// The Acquire workspace end to end against the VLP-16 emulator on 127.0.0.1: a simulated
// corridor-55m walk (engine/sim, raw VLP-16 packets) streamed at real rate, the dock driven
// as an operator would (Connect, live view, Record ~10 s, Marker, Stop, "Process this
// recording"), the bag checked with the engine's bag reader, and the emulator stopped in
// mid-recording (the device's row reports it). Screenshots in tests/gui/artifacts/.
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include <atomic>
#include <iostream>
#include <memory>
#include <thread>

#include "AcquireDockDriver.hpp"
#include "ImageChecks.hpp"
#include "WindowFixture.hpp"
#include "WindowTestMain.hpp"
#include "devices/HokuyoEmulator.hpp"
#include "devices/Vlp16Emulator.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"
#include "sim/Simulator.hpp"
#include "slam/PacketSweeps.hpp"
#include "window/CloudView.hpp"
#include "window/MainWindow.hpp"
#include "window/acquire/AcquireDock.hpp"
#include "window/acquire/AcquireFeature.hpp"
#include "window/acquire/AcquireSession.hpp"
#include "window/slam/SlamDialog.hpp"
#include "window/slam/SlamWorkspace.hpp"

namespace traverse::gui::test {
namespace {

// The emulator on a thread of its own, sending to the dock's bound port until stop().
class Emulator {
 public:
  Emulator(const std::vector<devices::EmulatedDatagram>& recording, std::uint16_t port) {
    devices::Vlp16EmulatorSettings s;
    s.data = {"127.0.0.1", port};
    s.positionPort = -1;
    s.stop = [this] { return stop_.load(); };
    thread_ = std::thread([this, &recording, s] {
      auto r = devices::runVlp16Emulator(recording, s);
      ok_ = r.ok();
      if (r.ok()) sent_ = r->dataPackets;
    });
  }
  ~Emulator() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  bool ok() const { return ok_; }
  std::size_t sent() const { return sent_; }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<bool> ok_{false};
  std::atomic<std::size_t> sent_{0};
  std::thread thread_;
};

// A Hokuyo's SCIP 2.0 server on an ephemeral 127.0.0.1 port, until stop().
class HokuyoServer {
 public:
  explicit HokuyoServer(const std::vector<msg::LaserScan>& scans) {
    devices::HokuyoEmulatorSettings s;
    s.at = {"127.0.0.1", 0};
    s.stop = [this] { return stop_.load(); };
    s.ready = [this](std::uint16_t port) { port_ = port; };
    thread_ = std::thread([this, &scans, s] { ok_ = devices::runHokuyoEmulator(scans, s).ok(); });
  }
  ~HokuyoServer() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::uint16_t port() const { return port_; }
  bool ok() const { return ok_; }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<bool> ok_{false};
  std::atomic<std::uint16_t> port_{0};
  std::thread thread_;
};

// The longest the event loop went without running a 10 ms timer while it lives [ms].
class StallMeter {
 public:
  StallMeter() {
    clock_.start();
    timer_.setInterval(10);
    QObject::connect(&timer_, &QTimer::timeout, [this] {
      worst_ = std::max(worst_, clock_.restart());
    });
    timer_.start();
  }
  qint64 worst() const { return worst_; }

 private:
  QTimer timer_;
  QElapsedTimer clock_;
  qint64 worst_ = 0;
};

struct BagContents {
  std::size_t scans = 0, sweepPoints = 0;
  std::vector<QJsonObject> events;
  std::size_t count(const QString& name) const {
    std::size_t n = 0;
    for (const auto& e : events) n += e.value(QStringLiteral("event")).toString() == name;
    return n;
  }
};

BagContents readBag(const QString& path) {
  BagContents out;
  auto bag = BagReader::open(path.toStdString());
  if (!bag) {
    QTest::qFail(bag.error().message.c_str(), __FILE__, __LINE__);
    return out;
  }
  BagQuery q;
  q.topics = {"/velodyne_packets", "/traverse/events"};
  const Status st = bag->read(q, [&](const BagMessageView& m) -> Status {
    if (m.connection->topic == "/velodyne_packets") {
      ++out.scans;
      if (out.scans == 20) {  // one sweep decoded as the SLAM decodes it
        auto sweep = slam::decodeSweepMessage(m);
        TRAVERSE_TRY(sweep.ok() ? Status{} : Status(sweep.error()));
        out.sweepPoints = sweep->cloud.size();
      }
    } else {
      auto text = ros::decodeString(m.data, m.size);
      TRAVERSE_TRY(text.ok() ? Status{} : Status(text.error()));
      out.events.push_back(QJsonDocument::fromJson(QByteArray::fromStdString(*text)).object());
    }
    return {};
  });
  if (!st) QTest::qFail(st.error().message.c_str(), __FILE__, __LINE__);
  return out;
}

}  // namespace

class AcquireWindowTest : public QObject, AcquireDockDriver {
  Q_OBJECT

 public:
  AcquireWindowTest() : AcquireDockDriver(window_) {}

 private slots:
  void initTestCase();
  void init();
  void cleanup();
  void connectLiveRecordMarkerStopAndProcess();
  void emulatorStoppedMidRecordingIsReported();
  void closingTheWindowClosesTheBag();
  void badInputIsOneSentence();

 private:
  // Opens the workspace on the VLP-16 at an ephemeral port (and a Hokuyo at `hokuyoPort`
  // when not 0) and connects.
  void connectVlp16(const QString& bag, std::uint16_t hokuyoPort = 0);
  QString deviceState(int row = 0) const { return cell(row, 1); }
  quint64 deviceMessages(int row) { return session()->devices()[static_cast<std::size_t>(row)].messages; }

  QTemporaryDir scratch_;
  std::vector<devices::EmulatedDatagram> recording_;
  std::vector<msg::LaserScan> hokuyoScans_;
  std::unique_ptr<MainWindow> window_;
};

void AcquireWindowTest::initTestCase() {
  QVERIFY(scratch_.isValid());
  sim::SimulationSettings s;
  s.rig = "backpack-vlp16";
  s.duration = 22.0;  // the longest test streams ~17 s
  s.writeReference = false;
  s.cameras.enabled = false;
  s.velodynePoints = false;
  s.velodynePackets = true;
  const std::string out = scratch_.filePath(QStringLiteral("corridor")).toStdString();
  const auto report = sim::simulate("corridor-55m", out, s);
  QVERIFY2(report.ok(), report.ok() ? "" : report.error().message.c_str());
  auto loaded = devices::loadVlp16Recording(out + "/recording.bag");
  QVERIFY2(loaded.ok(), loaded.ok() ? "" : loaded.error().message.c_str());
  recording_ = std::move(*loaded);
  QVERIFY(recording_.size() > 15000);  // 754 packets/s at 600 rpm

  sim::SimulationSettings h;  // the front UTM-30LX of a hokuyo-3 walk, 40 scans a second
  h.rig = "hokuyo-3";
  h.duration = 20.0;
  h.writeReference = false;
  const std::string hok = scratch_.filePath(QStringLiteral("hokuyo")).toStdString();
  const auto hreport = sim::simulate("seminar-epochs", hok, h);
  QVERIFY2(hreport.ok(), hreport.ok() ? "" : hreport.error().message.c_str());
  auto scans = devices::loadLaserScans(hok + "/recording.bag", "/scan_front");
  QVERIFY2(scans.ok(), scans.ok() ? "" : scans.error().message.c_str());
  hokuyoScans_ = std::move(*scans);
  QVERIFY(hokuyoScans_.size() > 700);
}

void AcquireWindowTest::init() {
  window_ = shownWindow();
  QVERIFY(window_ != nullptr);
  window_->resize(1280, 800);  // the tablet
  acquire()->workspaceAction()->trigger();
  QVERIFY(dock()->isVisible());
}

void AcquireWindowTest::cleanup() {
  if (window_ != nullptr) session()->shutDown();
  window_.reset();
}

void AcquireWindowTest::connectVlp16(const QString& bag, std::uint16_t hokuyoPort) {
  child<QCheckBox>("acquireVlp16On")->setChecked(true);
  child<QLineEdit>("acquireVlp16")->setText(QStringLiteral("127.0.0.1:0"));
  child<QCheckBox>("acquireHokuyoOn")->setChecked(hokuyoPort != 0);
  child<QLineEdit>("acquireHokuyo")->setText(QStringLiteral("127.0.0.1:%1").arg(hokuyoPort));
  child<QLineEdit>("acquireBag")->setText(bag);
  click("acquireConnect");
  QVERIFY(!child<QPushButton>("acquireConnect")->isEnabled());  // not twice
  QTRY_VERIFY_WITH_TIMEOUT(session()->state() == AcquireSession::State::Monitoring, 5000);
  QVERIFY(session()->vlp16Port() != 0);
}

void AcquireWindowTest::connectLiveRecordMarkerStopAndProcess() {
  const QString bag = scratch_.filePath(QStringLiteral("recordings/walk.bag"));
  connectVlp16(bag);
  QCOMPARE(deviceState(), QStringLiteral("waiting"));
  Emulator emulator(recording_, session()->vlp16Port());
  StallMeter stalls;

  // Live: the device connected, a revolution in the view.
  QTRY_COMPARE_WITH_TIMEOUT(deviceState(), QStringLiteral("connected"), 3000);
  QTRY_VERIFY_WITH_TIMEOUT(acquire()->liveLayer() >= 0, 3000);
  CloudView* view = window_->view();
  QTRY_VERIFY_WITH_TIMEOUT(view->layerPointCount(acquire()->liveLayer()) > 10000, 3000);
  view->resetView();
  const QImage live = view->grabImage();
  QVERIFY(nonBackgroundFraction(live, CloudView::backgroundColour()) > 0.01);
  saveArtifact(window_->grab().toImage(), QStringLiteral("acquire_live"));
  const int redrawsBefore = session()->liveRedraws();
  QTest::qWait(2000);
  const int redraws = session()->liveRedraws() - redrawsBefore;
  std::cout << "live view: " << redraws << " redraws in 2 s\n";
  QVERIFY(redraws >= 2);   // it follows the sensor
  QVERIFY(redraws <= 11);  // at most 5 a second (the 200 ms tick), one in flight

  // Record ~10 s with a marker.
  click("acquireRecord");
  QTRY_VERIFY_WITH_TIMEOUT(session()->state() == AcquireSession::State::Recording, 3000);
  StallMeter recordingStalls;  // the UI while recording with the live view (no screenshots)
  QTest::qWait(4000);
  click("acquireMarker");
  QCOMPARE(session()->markers(), 1);
  QVERIFY(dock()->statusText().contains(QStringLiteral("marker 1")));
  QTRY_VERIFY_WITH_TIMEOUT(session()->recordingSeconds() >= 10.0, 8000);
  QVERIFY(session()->recordedMessages() > 90);
  QVERIFY(session()->bagBytes() > 0);
  QVERIFY(child<QLabel>("acquireFigures")->text().contains(QStringLiteral("messages")));
  std::cout << "event loop while recording: longest stall " << recordingStalls.worst()
            << " ms\n";
  saveArtifact(window_->grab().toImage(), QStringLiteral("acquire_recording"));

  QSignalSpy finished(session(), &AcquireSession::recordingFinished);
  click("acquireStop");
  QVERIFY(finished.wait(5000));
  QCOMPARE(finished.first().at(0).toString(), QFileInfo(bag).absoluteFilePath());
  QTRY_VERIFY_WITH_TIMEOUT(session()->state() == AcquireSession::State::Monitoring, 5000);
  QVERIFY(dock()->statusText().startsWith(QStringLiteral("Recorded walk.bag")));
  QTRY_COMPARE_WITH_TIMEOUT(deviceState(), QStringLiteral("connected"), 3000);  // live again
  QVERIFY(dock()->bagPath() != QFileInfo(bag).absoluteFilePath());  // a new name offered
  saveArtifact(window_->grab().toImage(), QStringLiteral("acquire_stopped"));
  std::cout << "event loop: longest stall " << stalls.worst()
            << " ms from connect to stop (screenshots included)\n";
  emulator.stop();
  QVERIFY(emulator.ok());

  // The bag: every revolution the recorder reported, ~10 a second, the marker, the stop.
  const auto& report = *session()->lastReport();
  const BagContents contents = readBag(bag);
  std::cout << "recorded " << report.seconds << " s: " << contents.scans << " scans, "
            << report.dataPackets << " data packets (emulator sent " << emulator.sent()
            << " in all), " << report.kernelDrops << " kernel and " << report.queueDrops
            << " queue drops\n";
  QCOMPARE(contents.scans, report.scans);
  // 600 rpm: 10 revolutions a second; measured 100-102 for 10.1-10.3 s, bound 9 a second.
  QVERIFY(contents.scans >= static_cast<std::size_t>(9 * report.seconds));
  QVERIFY(report.dataPackets >= static_cast<std::size_t>(700 * report.seconds));
  QCOMPARE(report.kernelDrops, std::size_t{0});
  QCOMPARE(report.queueDrops, std::size_t{0});
  QVERIFY(contents.sweepPoints > 10000);  // a VLP-16 revolution indoors: ~28,000
  QCOMPARE(contents.count(QStringLiteral("marker")), std::size_t{1});
  QCOMPARE(contents.count(QStringLiteral("recording_stopped")), std::size_t{1});
  for (const auto& e : contents.events) {
    if (e.value(QStringLiteral("event")).toString() == QLatin1String("marker")) {
      QCOMPARE(e.value(QStringLiteral("label")).toString(), QStringLiteral("marker 1"));
    }
  }

  // Process this recording: the SLAM Post-process dialog with the bag loaded.
  QVERIFY(child<QPushButton>("acquireProcess")->isEnabled());
  SlamDialog* dialog = window_->slam()->dialog();
  QSignalSpy loaded(dialog, &SlamDialog::bagLoaded);
  click("acquireProcess");
  QVERIFY(dialog->isVisible());
  QCOMPARE(dialog->bagFile(), QFileInfo(bag).absoluteFilePath());
  QVERIFY(loaded.wait(10000));
  QCOMPARE(loaded.first().at(0).toBool(), true);
  QVERIFY(std::abs(dialog->bagDuration() - report.seconds) < 1.0);
  saveArtifact(dialog->grab().toImage(), QStringLiteral("acquire_process_dialog"));
  dialog->close();

  click("acquireDisconnect");
  QTRY_VERIFY_WITH_TIMEOUT(session()->state() == AcquireSession::State::Idle, 5000);
}

void AcquireWindowTest::emulatorStoppedMidRecordingIsReported() {
  // The VLP-16 and a Hokuyo; the VLP-16's cable comes out, the Hokuyo goes on.
  HokuyoServer hokuyo(hokuyoScans_);
  QTRY_VERIFY_WITH_TIMEOUT(hokuyo.port() != 0, 3000);
  const QString bag = scratch_.filePath(QStringLiteral("recordings/unplugged.bag"));
  connectVlp16(bag, hokuyo.port());
  QCOMPARE(session()->devices().size(), std::size_t{2});
  QCOMPARE(session()->devices()[1].device, QStringLiteral("hokuyo"));
  Emulator emulator(recording_, session()->vlp16Port());
  QTRY_COMPARE_WITH_TIMEOUT(deviceState(0), QStringLiteral("connected"), 3000);
  QTRY_COMPARE_WITH_TIMEOUT(deviceState(1), QStringLiteral("connected"), 5000);
  click("acquireRecord");
  QTRY_VERIFY_WITH_TIMEOUT(session()->state() == AcquireSession::State::Recording, 3000);
  QTRY_COMPARE_WITH_TIMEOUT(deviceState(0), QStringLiteral("connected"), 3000);
  QTRY_COMPARE_WITH_TIMEOUT(deviceState(1), QStringLiteral("connected"), 5000);
  QTest::qWait(1500);
  emulator.stop();  // the cable is out
  QElapsedTimer sinceStop;  // QTRY polls every 50 ms
  sinceStop.start();
  QTRY_COMPARE_WITH_TIMEOUT(deviceState(0), QStringLiteral("silent"), 4000);
  const qint64 reported = sinceStop.elapsed();
  std::cout << "silence shown " << reported << " ms after the emulator stopped\n";
  // The recorder's 1 s of silence + 0.1 s + the 200 ms tick: measured 1.1-1.4 s; the issue's
  // bound is 2 s.
  QVERIFY(reported <= 2000);
  // Not before a second without packets (the last one left just before the timer started:
  // 900 ms leaves room for the emulator thread's join).
  QVERIFY(reported >= 900);
  QVERIFY(session()->devices()[0].lastEvent.startsWith(QStringLiteral("silent since")));
  // The Hokuyo records on: 40 scans a second; measured ~60 in 1.5 s, bound 30.
  const quint64 before = deviceMessages(1);
  QTest::qWait(1500);
  std::cout << "hokuyo: " << deviceMessages(1) - before << " scans in 1.5 s with the VLP-16 silent\n";
  QVERIFY(deviceMessages(1) >= before + 30);
  QCOMPARE(deviceState(1), QStringLiteral("connected"));
  saveArtifact(window_->grab().toImage(), QStringLiteral("acquire_unplugged"));
  QCOMPARE(session()->state(), AcquireSession::State::Recording);
  QSignalSpy finished(session(), &AcquireSession::recordingFinished);
  click("acquireStop");
  QVERIFY(finished.wait(5000));
  const BagContents contents = readBag(bag);
  QCOMPARE(contents.count(QStringLiteral("silent")), std::size_t{1});
  const auto& report = *session()->lastReport();
  QCOMPARE(report.gaps.size(), std::size_t{1});
  QCOMPARE(report.gaps[0].device, std::string("vlp16"));
  QVERIFY(contents.scans >= 10);
  QVERIFY(report.hokuyoScans >= static_cast<std::size_t>(30 * report.seconds));
  hokuyo.stop();
  QVERIFY(hokuyo.ok());
}

void AcquireWindowTest::closingTheWindowClosesTheBag() {
  const QString bag = scratch_.filePath(QStringLiteral("recordings/closed.bag"));
  connectVlp16(bag);
  Emulator emulator(recording_, session()->vlp16Port());
  click("acquireRecord");
  QTRY_VERIFY_WITH_TIMEOUT(session()->state() == AcquireSession::State::Recording, 3000);
  QTest::qWait(2000);
  QVERIFY(window_->close());
  QCOMPARE(session()->state(), AcquireSession::State::Idle);
  emulator.stop();
  const BagContents contents = readBag(bag);  // the stop event: closed, not cut
  QCOMPARE(contents.count(QStringLiteral("recording_stopped")), std::size_t{1});
  QVERIFY(contents.scans >= 10);
}

// What an operator can get wrong is one sentence in the dock, and nothing starts.
void AcquireWindowTest::badInputIsOneSentence() {
  for (const char* name : {"acquireVlp16On", "acquireHokuyoOn", "acquireRplidarOn",
                           "acquirePantiltOn", "acquireWebcamsOn"}) {
    child<QCheckBox>(name)->setChecked(false);
  }
  click("acquireConnect");
  QCOMPARE(dock()->statusText(), QStringLiteral("Choose at least one device to connect."));
  QCOMPARE(session()->state(), AcquireSession::State::Idle);
  child<QCheckBox>("acquireVlp16On")->setChecked(true);
  child<QLineEdit>("acquireVlp16")->setText(QStringLiteral("localhost:x"));
  click("acquireConnect");
  QVERIFY2(dock()->statusText().startsWith(QStringLiteral("VLP-16: ")),
           qPrintable(dock()->statusText()));
  QCOMPARE(session()->state(), AcquireSession::State::Idle);
  // A port another program holds (a plain socket, as VeloView's): the recorder's sentence,
  // back to not connected.
  const int other = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  QVERIFY(::bind(other, reinterpret_cast<sockaddr*>(&at), sizeof at) == 0);
  socklen_t len = sizeof at;
  QVERIFY(::getsockname(other, reinterpret_cast<sockaddr*>(&at), &len) == 0);
  const int port = ntohs(at.sin_port);
  child<QLineEdit>("acquireVlp16")->setText(QStringLiteral("127.0.0.1:%1").arg(port));
  click("acquireConnect");
  QTRY_VERIFY_WITH_TIMEOUT(session()->state() == AcquireSession::State::Idle, 3000);
  ::close(other);
  std::cout << "port taken: " << dock()->statusText().toStdString() << "\n";
  QVERIFY(dock()->statusText().contains(QString::number(port)));
  // A bag that exists is not overwritten.
  QVERIFY(QDir().mkpath(scratch_.filePath(QStringLiteral("recordings"))));
  const QString bag = scratch_.filePath(QStringLiteral("recordings/yesterday.bag"));
  QFile existing(bag);
  QVERIFY(existing.open(QIODevice::WriteOnly) && existing.write("a day's work") > 0);
  existing.close();
  const qint64 size = QFileInfo(bag).size();
  connectVlp16(bag);
  click("acquireRecord");
  QVERIFY2(dock()->statusText().endsWith(QStringLiteral("exists already; choose another name")),
           qPrintable(dock()->statusText()));
  QCOMPARE(session()->state(), AcquireSession::State::Monitoring);
  QCOMPARE(QFileInfo(bag).size(), size);
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::AcquireWindowTest)
#include "AcquireWindowTest.moc"
