// The SLAM Post-process window end to end (seed 000 Figures 4 and 5): a backpack-vlp16 walk
// through the simulated lab-13m is recorded by engine/sim, the dialog is filled as a user
// would (two intervals, loss detection on) and run, and the composition tree, the highlight,
// the trajectory and the image pair are checked against the files the run wrote. Screenshots
// of every state land in tests/gui/artifacts/ of the build folder.
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QSettings>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QTreeWidget>
#include <memory>

#include "ImageChecks.hpp"
#include "WindowTestMain.hpp"
#include "io/cloud/CloudFile.hpp"
#include "sim/Simulator.hpp"
#include "window/CloudView.hpp"
#include "window/LayersDock.hpp"
#include "window/MainWindow.hpp"
#include "window/project/ProjectFeature.hpp"
#include "window/Window.hpp"
#include "window/slam/ImagePairDock.hpp"
#include "window/slam/PoseHighlight.hpp"
#include "window/slam/PoseTreeDock.hpp"
#include "window/slam/SlamDialog.hpp"
#include "window/slam/SlamResultLoader.hpp"
#include "window/slam/SlamRunner.hpp"
#include "window/slam/SlamWorkspace.hpp"
#include "window/slam/TrajectoryActor.hpp"

namespace traverse::gui::test {
namespace {

QJsonObject readJson(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return {};
  return QJsonDocument::fromJson(file.readAll()).object();
}

bool writeJson(const QString& path, const QJsonObject& object) {
  QFile file(path);
  return file.open(QIODevice::WriteOnly) && file.write(QJsonDocument(object).toJson()) > 0;
}

// Pixels in the highlight colour: how much of the selection the view shows.
double highlightFraction(const QImage& image) {
  const QColor target = QColor::fromRgbF(kHighlightColour[0], kHighlightColour[1],
                                         kHighlightColour[2]);
  std::size_t hits = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      if (std::abs(c.red() - target.red()) < 40 && std::abs(c.green() - target.green()) < 40 &&
          std::abs(c.blue() - target.blue()) < 60) {
        ++hits;
      }
    }
  }
  return static_cast<double>(hits) / (static_cast<double>(image.width()) * image.height());
}

QAction* menuAction(QMainWindow* window, const QString& menuTitle, const QString& prefix) {
  for (QAction* top : window->menuBar()->actions()) {
    if (top->menu() == nullptr || top->text().remove(QLatin1Char('&')) != menuTitle) continue;
    for (QAction* action : top->menu()->actions()) {
      if (action->text().remove(QLatin1Char('&')).startsWith(prefix)) return action;
    }
  }
  return nullptr;
}

}  // namespace

class SlamWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void init();
  void cleanup();
  void dialogRunsSlamAndTheTreeShowsEveryKeyframe();
  void imagePairShowsBothFramesWithTheirScores();
  void cancelStopsTheRunAndWritesNothing();
  void badInputIsOneSentence();
  void summaryShowsRos2AndPcapRecordings();
  void resultIsALayerAndReopensFromAProject();

 private:
  SlamDialog* openDialog();
  bool loadBag(SlamDialog* dialog, const QString& path);
  void clickNode(int index);
  QImage grabView() { return window_->view()->grabImage(); }
  template <class W>
  W* field(SlamDialog* dialog, const char* name) {
    return dialog->findChild<W*>(QLatin1String(name));
  }

  QTemporaryDir scratch_;
  QString bag_;
  QString result_;  // the folder the first test's run wrote
  std::unique_ptr<MainWindow> window_;
};

void SlamWindowTest::initTestCase() {
  QVERIFY(scratch_.isValid());
  sim::SimulationSettings settings;
  settings.rig = "backpack-vlp16";
  settings.duration = 6.0;
  settings.writeReference = false;
  const std::string out = scratch_.filePath(QStringLiteral("lab")).toStdString();
  const auto report = sim::simulate("lab-13m", out, settings);
  QVERIFY2(report.ok(), report.ok() ? "" : report.error().message.c_str());
  QVERIFY(report->sweeps >= 50);
  QVERIFY(report->images > 0);  // the webcams recorded
  bag_ = scratch_.filePath(QStringLiteral("lab/recording.bag"));
}

void SlamWindowTest::init() {
  window_ = std::make_unique<MainWindow>();
  window_->resize(1280, 800);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
}

void SlamWindowTest::cleanup() {
  for (QWidget* widget : QApplication::topLevelWidgets()) {
    if (qobject_cast<QMessageBox*>(widget) != nullptr) widget->close();
  }
  window_.reset();
}

SlamDialog* SlamWindowTest::openDialog() {
  QAction* action = menuAction(window_.get(), QStringLiteral("Tools"),
                               QStringLiteral("SLAM Post-process"));
  if (action == nullptr) return nullptr;
  action->trigger();
  SlamDialog* dialog = window_->slam()->dialog();
  return dialog->isVisible() ? dialog : nullptr;
}

bool SlamWindowTest::loadBag(SlamDialog* dialog, const QString& path) {
  QSignalSpy loaded(dialog, &SlamDialog::bagLoaded);
  dialog->setBagFile(path);
  return loaded.wait(30000) && loaded.at(0).at(0).toBool();
}

void SlamWindowTest::clickNode(int index) {
  QTreeWidget* tree = window_->slam()->poseTree()->tree();
  QTreeWidgetItem* item = tree->topLevelItem(index);
  QVERIFY(item != nullptr);
  tree->scrollToItem(item);
  QTest::mouseClick(tree->viewport(), Qt::LeftButton, Qt::NoModifier,
                    tree->visualItemRect(item).center());
  QTest::qWait(50);
}

void SlamWindowTest::dialogRunsSlamAndTheTreeShowsEveryKeyframe() {
  SlamDialog* dialog = openDialog();
  QVERIFY(dialog != nullptr);
  QVERIFY(loadBag(dialog, bag_));
  QVERIFY(std::abs(dialog->bagDuration() - 6.0) < 0.3);
  const QString summary = field<QPlainTextEdit>(dialog, "bagSummary")->toPlainText();
  QVERIFY2(summary.contains(QStringLiteral("/velodyne_points")) &&
               summary.contains(QStringLiteral("duration:")) &&
               summary.contains(QStringLiteral("messages:")),
           qPrintable(summary));

  // Fill Figure 4's fields as a user does.
  field<QLineEdit>(dialog, "processName")->setText(QStringLiteral("lab walk"));
  auto* seconds = field<QLineEdit>(dialog, "secondsFromInit");
  auto* add = field<QPushButton>(dialog, "addInterval");
  auto* list = field<QListWidget>(dialog, "intervalList");
  for (const char* text : {"0:2.5", "3.5:6"}) {
    seconds->setText(QLatin1String(text));
    add->click();
  }
  QCOMPARE(list->count(), 2);
  seconds->setText(QStringLiteral("2:4"));  // overlaps both: refused, said inline
  add->click();
  QCOMPARE(list->count(), 2);
  QVERIFY2(dialog->errorText().contains(QStringLiteral("overlaps")), qPrintable(dialog->errorText()));
  list->item(1)->setSelected(true);  // removable
  field<QPushButton>(dialog, "removeInterval")->click();
  QCOMPARE(list->count(), 1);
  seconds->setText(QStringLiteral("3.5:6"));
  add->click();
  QCOMPARE(list->count(), 2);
  QVERIFY(dialog->errorText().isEmpty());
  field<QCheckBox>(dialog, "lossDetection")->setChecked(true);
  const auto config = dialog->config();
  QVERIFY2(config.ok(), config.ok() ? "" : config.error().message.c_str());
  QCOMPARE(config->intervals.size(), std::size_t{2});
  QCOMPARE(config->intervals[1].from, 3.5);
  QVERIFY(config->lossDetection);
  QCOMPARE(config->fixedInterval, 0.0);
  QCOMPARE(config->processName, std::string("lab walk"));
  saveArtifact(dialog->grab().toImage(), QStringLiteral("slam_dialog_filled"));

  // Process: progress with a stage, elapsed time and an enabled Cancel, then the report. The
  // run is held at 10 % so the running state is checked on a machine of any speed.
  SlamRunner* runner = dialog->runner();
  QSignalSpy progressed(runner, &SlamRunner::progressed);
  QSignalSpy paused(runner, &SlamRunner::paused);
  QSignalSpy ready(dialog, &SlamDialog::resultReady);
  QSignalSpy shown(window_->slam(), &SlamWorkspace::resultShown);
  runner->pauseAt(0.1);
  field<QPushButton>(dialog, "process")->click();
  QVERIFY(runner->busy());
  QVERIFY(field<QPushButton>(dialog, "cancel")->isEnabled());
  QVERIFY(!field<QPushButton>(dialog, "process")->isEnabled());
  QVERIFY(paused.count() == 1 || paused.wait(60000));
  QVERIFY(runner->busy() && runner->isPaused());
  QVERIFY(runner->fraction() >= 0.1);
  QTest::qWait(300);  // a tick of the elapsed/remaining label
  const QString times = field<QLabel>(dialog, "times")->text();
  QVERIFY2(times.contains(QStringLiteral("elapsed")), qPrintable(times));
  QVERIFY(!field<QLabel>(dialog, "stage")->text().isEmpty());
  auto* bar = field<QProgressBar>(dialog, "progress");
  QVERIFY(bar->value() > bar->minimum() && bar->value() < bar->maximum());
  QVERIFY(field<QPushButton>(dialog, "cancel")->isEnabled());
  QCOMPARE(ready.count(), 0);
  saveArtifact(dialog->grab().toImage(), QStringLiteral("slam_dialog_running"));
  runner->resume();
  QVERIFY(ready.wait(120000) || ready.count() == 1);
  QVERIFY(progressed.count() > 3);
  QCOMPARE(field<QProgressBar>(dialog, "progress")->value(),
           field<QProgressBar>(dialog, "progress")->maximum());
  result_ = ready.at(0).at(0).toString();
  QCOMPARE(result_, dialog->outputFolder());
  const QJsonObject report = readJson(result_ + QStringLiteral("/report.json"));
  QVERIFY(!report.isEmpty());
  const QString reportText = dialog->reportText();
  const int sweeps = report[QStringLiteral("sweeps")][QStringLiteral("processed")].toInt();
  QVERIFY(sweeps > 30);
  QVERIFY2(reportText.contains(QStringLiteral("%1 processed").arg(sweeps)) &&
               reportText.contains(QStringLiteral("sweeps/s")) &&
               reportText.contains(QStringLiteral("RMSE")),
           qPrintable(reportText));
  const QJsonArray losses = report[QStringLiteral("losses")].toArray();
  if (losses.isEmpty()) {
    QVERIFY(reportText.contains(QStringLiteral("No losses")));
  } else {  // the gap between the intervals is bridged like a loss
    const QString reason = losses[0].toObject()[QStringLiteral("reason")].toString();
    QVERIFY2(reportText.contains(reason), qPrintable(reportText));
  }
  QVERIFY(dialog->errorText().isEmpty());
  saveArtifact(dialog->grab().toImage(), QStringLiteral("slam_dialog_report"));

  // The result opens in the main window: one tree node per keyframe of posetree.json.
  QVERIFY(shown.count() == 1 || shown.wait(60000));
  dialog->close();
  const QJsonArray keyframes =
      readJson(result_ + QStringLiteral("/posetree.json"))[QStringLiteral("keyframes")].toArray();
  QVERIFY(keyframes.size() >= 3);
  QTreeWidget* tree = window_->slam()->poseTree()->tree();
  QCOMPARE(tree->topLevelItemCount(), keyframes.size());
  for (int i = 0; i < keyframes.size(); ++i) {
    const int id = keyframes[i].toObject()[QStringLiteral("id")].toInt();
    QCOMPARE(tree->topLevelItem(i)->text(0), QStringLiteral("Pose %1").arg(id));
  }
  const auto info = probeCloudFile((result_ + QStringLiteral("/cloud.ply")).toStdString());
  QVERIFY(info.ok());
  const int layer = window_->slam()->cloudLayer();
  QCOMPARE(window_->view()->layerPointCount(layer), info->pointCount);
  const SlamResultData* data = window_->slam()->result();
  QVERIFY(data != nullptr && data->cloud.poseId.size() == data->cloud.size());
  for (const PoseNode& node : data->nodes) {  // each node owns its range: pose ids agree
    for (std::size_t i = node.firstPoint; i < node.firstPoint + node.pointCount; ++i) {
      QCOMPARE(data->cloud.poseId[i], node.id);
    }
  }
  const TrajectoryActor& trajectory = window_->slam()->trajectory();
  QCOMPARE(trajectory.markerCount(), static_cast<std::size_t>(keyframes.size()));
  QCOMPARE(trajectory.linePointCount(), data->trajectory.size());
  QCOMPARE(data->trajectory.size(), static_cast<std::size_t>(sweeps));
  window_->view()->setViewDirection(ViewDirection::Top);
  const QImage before = grabView();
  QVERIFY(nonBackgroundFraction(before, CloudView::backgroundColour()) > 0.05);
  saveArtifact(window_->grab().toImage(), QStringLiteral("slam_result_tree"));

  // Selecting a node highlights its points, colours its marker and shows its image pair.
  const int pick = 1;
  clickNode(pick);
  QCOMPARE(window_->slam()->poseTree()->selectedNodes(), std::vector<int>{pick});
  const PoseNode& node = data->nodes[pick];
  QCOMPARE(window_->slam()->highlight().pointCount(), node.pointCount);
  QCOMPARE(trajectory.selectedMarkerCount(), std::size_t{1});
  const QImage selected = grabView();
  const double lit = highlightFraction(selected);
  qInfo("pose %u highlighted on %.1f %% of the view", node.id, 100.0 * lit);
  QVERIFY(lit > 0.005);
  QVERIFY(lit > 5 * highlightFraction(before) + 0.001);
  QVERIFY(window_->pointCountText().contains(QStringLiteral("selected")));
  ImagePairDock* pair = window_->slam()->imagePair();
  const QJsonObject images = keyframes[pick].toObject()[QStringLiteral("images")].toObject();
  // The walk recorded both webcams, so every pose has a front and a back frame (as
  // ImageSelection.RunSlamWritesAFrontAndBackImagePerPoseTreeNode requires of the engine),
  // and the dock shows both with their scores.
  for (const char* camera : {"front", "back"}) {
    QVERIFY2(!images[QLatin1String(camera)].toObject()[QStringLiteral("file")].toString().isEmpty(),
             camera);
  }
  QCOMPARE(pair->shownImageCount(), 2);
  const double score = images[QStringLiteral("front")].toObject()[QStringLiteral("score")].toDouble();
  QVERIFY2(pair->captionText(0).startsWith(QStringLiteral("front")) &&
               pair->captionText(0).contains(QString::number(score, 'f', 1)),
           qPrintable(pair->captionText(0)));
  const double backScore =
      images[QStringLiteral("back")].toObject()[QStringLiteral("score")].toDouble();
  QVERIFY2(pair->captionText(1).startsWith(QStringLiteral("back")) &&
               pair->captionText(1).contains(QString::number(backScore, 'f', 1)),
           qPrintable(pair->captionText(1)));
  saveArtifact(window_->grab().toImage(), QStringLiteral("slam_result_pose_selected"));

  // Show selected only: the full cloud goes, the selection stays.
  window_->slam()->poseTree()->selectedOnlyBox()->setChecked(true);
  QVERIFY(!window_->view()->layerVisible(layer));
  // The status bar counts the points shown: the selection's (was 0: the layer is hidden).
  const QString shownCount = QLocale().toString(static_cast<qulonglong>(node.pointCount));
  QVERIFY2(window_->pointCountText().startsWith(shownCount + QStringLiteral(" points")),
           qPrintable(window_->pointCountText()));
  const QImage alone = grabView();
  const double drawn = nonBackgroundFraction(alone, CloudView::backgroundColour());
  QVERIFY(drawn > 0.005);
  QVERIFY(drawn < nonBackgroundFraction(before, CloudView::backgroundColour()));
  saveArtifact(window_->grab().toImage(), QStringLiteral("slam_result_selected_only"));
  window_->slam()->poseTree()->selectedOnlyBox()->setChecked(false);
  QVERIFY(window_->view()->layerVisible(layer));
}

void SlamWindowTest::imagePairShowsBothFramesWithTheirScores() {
  // Test 1's result with an image pair given to keyframe 0 (real webcam-like JPEGs), opened
  // through File > Open's path: the posetree.json file itself.
  if (result_.isEmpty()) QSKIP("needs the run of dialogRunsSlamAndTheTreeShowsEveryKeyframe");
  const QString folder = scratch_.filePath(QStringLiteral("with_images"));
  QVERIFY(QDir().mkpath(folder + QStringLiteral("/images")));
  for (const char* name : {"cloud.ply", "trajectory.tum", "report.json"}) {
    QVERIFY(QFile::copy(result_ + QLatin1Char('/') + QLatin1String(name),
                        folder + QLatin1Char('/') + QLatin1String(name)));
  }
  QVERIFY(QFile::copy(realData(QStringLiteral("images/stereo_mrpt/0_left.jpg")),
                      folder + QStringLiteral("/images/kf0000_front.jpg")));
  QVERIFY(QFile::copy(realData(QStringLiteral("images/stereo_mrpt/0_right.jpg")),
                      folder + QStringLiteral("/images/kf0000_back.jpg")));
  QJsonObject tree = readJson(result_ + QStringLiteral("/posetree.json"));
  QJsonArray keyframes = tree[QStringLiteral("keyframes")].toArray();
  auto camera = [](const char* name, double score, int candidates) {
    QJsonArray list;
    for (int i = 0; i < candidates; ++i) {
      list.append(QJsonObject{{QStringLiteral("stamp"), 1486465301.2 + 0.2 * i},
                              {QStringLiteral("score"), score - i}});
    }
    return QJsonObject{
        {QStringLiteral("topic"), QStringLiteral("/camera/%1/image_raw/compressed").arg(name)},
        {QStringLiteral("stamp"), 1486465301.2},
        {QStringLiteral("file"), QStringLiteral("images/kf0000_%1.jpg").arg(name)},
        {QStringLiteral("score"), score},
        {QStringLiteral("candidates"), list}};
  };
  QJsonObject first = keyframes[0].toObject();
  first[QStringLiteral("images")] = QJsonObject{{QStringLiteral("back"), camera("back", 56.7, 2)},
                                                {QStringLiteral("front"), camera("front", 123.4, 3)}};
  keyframes[0] = first;
  QJsonObject second = keyframes[1].toObject();
  second[QStringLiteral("images")] = QJsonObject{};  // a pose without images
  keyframes[1] = second;
  tree[QStringLiteral("keyframes")] = keyframes;
  QVERIFY(writeJson(folder + QStringLiteral("/posetree.json"), tree));

  QSignalSpy shown(window_->slam(), &SlamWorkspace::resultShown);
  window_->openFiles({folder + QStringLiteral("/posetree.json")});
  QVERIFY(shown.wait(60000));
  QCOMPARE(window_->slam()->poseTree()->tree()->topLevelItemCount(), keyframes.size());
  clickNode(0);
  ImagePairDock* pair = window_->slam()->imagePair();
  QCOMPARE(pair->shownImageCount(), 2);
  QCOMPARE(pair->shownImage(0).size(), QSize(1024, 768));  // the JPEG as read
  QVERIFY(pair->captionText(0).startsWith(QStringLiteral("front")));
  QVERIFY2(pair->captionText(0).contains(QStringLiteral("focus 123.4")) &&
               pair->captionText(0).contains(QStringLiteral("of 3 frames")),
           qPrintable(pair->captionText(0)));
  QVERIFY(pair->captionText(1).startsWith(QStringLiteral("back")));
  QVERIFY(pair->captionText(1).contains(QStringLiteral("focus 56.7")));
  // The left and right frames differ: the dock did not show one image twice.
  QVERIFY(differingFraction(pair->shownImage(0), pair->shownImage(1)) > 0.05);
  QTest::qWait(100);
  saveArtifact(window_->grab().toImage(), QStringLiteral("slam_image_pair"));
  clickNode(1);
  QCOMPARE(pair->shownImageCount(), 0);
  QVERIFY(pair->messageText().contains(QStringLiteral("no images for this pose")));
}

void SlamWindowTest::cancelStopsTheRunAndWritesNothing() {
  SlamDialog* dialog = openDialog();
  QVERIFY(dialog != nullptr);
  QVERIFY(loadBag(dialog, bag_));
  field<QLineEdit>(dialog, "processName")->setText(QStringLiteral("cancelled run"));
  QSignalSpy cancelled(dialog->runner(), &SlamRunner::cancelled);
  QSignalSpy paused(dialog->runner(), &SlamRunner::paused);
  dialog->runner()->pauseAt(0.05);  // cancelled mid-run, and a held run still cancels
  field<QPushButton>(dialog, "process")->click();
  QVERIFY(dialog->runner()->busy());
  QVERIFY(paused.count() == 1 || paused.wait(60000));
  field<QPushButton>(dialog, "cancel")->click();
  QVERIFY(cancelled.wait(60000));
  QVERIFY(dialog->errorText().contains(QStringLiteral("cancelled")));
  QVERIFY(!QFileInfo::exists(dialog->outputFolder() + QStringLiteral("/posetree.json")));
  QVERIFY(field<QPushButton>(dialog, "process")->isEnabled());
}

// The dialog takes the recordings `traverse slam` reads (issue 17) and summarises each as
// `traverse info` does: a rosbag2 MCAP folder (chosen by its metadata.yaml) and a VeloView pcap.
void SlamWindowTest::summaryShowsRos2AndPcapRecordings() {
  SlamDialog* dialog = openDialog();
  QVERIFY(dialog != nullptr);
  QVERIFY(loadBag(dialog, realData(QStringLiteral("rosbag2_mcap/talker/metadata.yaml"))));
  QString summary = field<QPlainTextEdit>(dialog, "bagSummary")->toPlainText();
  QVERIFY2(summary.contains(QStringLiteral("Storage id:        mcap")) &&
               summary.contains(QStringLiteral("Topic: /topic | Type: std_msgs/msg/String | Count: 10")),
           qPrintable(summary));
  QVERIFY(loadBag(dialog, realData(QStringLiteral("velodyne/vlp16_gps_mrpt.pcap"))));
  summary = field<QPlainTextEdit>(dialog, "bagSummary")->toPlainText();
  QVERIFY2(summary.contains(QStringLiteral("293")), qPrintable(summary));  // data packets
}

void SlamWindowTest::badInputIsOneSentence() {
  SlamDialog* dialog = openDialog();
  QVERIFY(dialog != nullptr);
  field<QPushButton>(dialog, "process")->click();  // nothing loaded yet
  QVERIFY2(dialog->errorText().contains(QStringLiteral("BackPack file")),
           qPrintable(dialog->errorText()));
  const QString notABag = scratch_.filePath(QStringLiteral("notes.bag"));
  QFile file(notABag);
  QVERIFY(file.open(QIODevice::WriteOnly));
  file.write("these are field notes, not a recording\n");
  file.close();
  QVERIFY(!loadBag(dialog, notABag));
  QVERIFY2(dialog->errorText().contains(QStringLiteral("notes.bag")),
           qPrintable(dialog->errorText()));
  QVERIFY(!dialog->errorText().trimmed().contains(QLatin1Char('\n')));
  QVERIFY(loadBag(dialog, bag_));
  auto* seconds = field<QLineEdit>(dialog, "secondsFromInit");
  seconds->setText(QStringLiteral("7:9"));  // after the 6 s recording
  field<QPushButton>(dialog, "addInterval")->click();
  QVERIFY2(dialog->errorText().contains(QStringLiteral("after the recording ends")),
           qPrintable(dialog->errorText()));
  seconds->setText(QStringLiteral("four"));
  field<QPushButton>(dialog, "addInterval")->click();
  QVERIFY2(dialog->errorText().contains(QStringLiteral("FROM:TO")), qPrintable(dialog->errorText()));
  QCOMPARE(field<QListWidget>(dialog, "intervalList")->count(), 0);
  // The rig file (rover-2d's extrinsics) goes into the configuration as typed.
  auto* rig = field<QLineEdit>(dialog, "rigFile");
  QVERIFY(rig != nullptr && field<QPushButton>(dialog, "chooseRig") != nullptr);
  rig->setText(QStringLiteral("  /survey/rover/rig.json "));
  QVERIFY(dialog->config().ok());
  QCOMPARE(QString::fromStdString(dialog->config()->rigPath),
           QStringLiteral("/survey/rover/rig.json"));
  rig->clear();
  QVERIFY(dialog->config()->rigPath.empty());
  field<QCheckBox>(dialog, "useFixed")->setChecked(true);  // USE with 0 s
  QVERIFY(!dialog->config().ok());

  // A result folder whose posetree.json is cut short.
  const QString broken = scratch_.filePath(QStringLiteral("broken_result"));
  QVERIFY(QDir().mkpath(broken));
  QFile tree(broken + QStringLiteral("/posetree.json"));
  QVERIFY(tree.open(QIODevice::WriteOnly));
  tree.write("{\"keyframes\": [{\"id\": 0, \"points\": {\"first\": 0,");
  tree.close();
  QSignalSpy failed(window_->slam()->loader(), &SlamResultLoader::failed);
  window_->openFiles({broken});
  QVERIFY(failed.wait(30000));
  const QString message = failed.at(0).at(1).toString();
  QVERIFY2(message.contains(QStringLiteral("posetree.json")) &&
               message.contains(QStringLiteral("not valid JSON")),
           qPrintable(message));
  QCOMPARE(window_->slam()->cloudLayer(), -1);
}

// The result's cloud is a layer of the Layers dock; the result comes back with a saved project;
// the overlays survive the view going first.
void SlamWindowTest::resultIsALayerAndReopensFromAProject() {
  QVERIFY(!result_.isEmpty());
  QSignalSpy shown(window_->slam(), &SlamWorkspace::resultShown);
  window_->openFiles({result_});
  QVERIFY(shown.wait(60000));
  const int layer = window_->slam()->cloudLayer();
  const std::size_t points = window_->view()->layerPointCount(layer);
  QTreeWidgetItem* item = window_->layers()->itemForLayer(layer);
  QVERIFY(item != nullptr);
  QVERIFY2(item->text(0).contains(QLocale().toString(static_cast<qulonglong>(points)) +
                                  QStringLiteral(" points")),
           qPrintable(item->text(0)));
  item->setCheckState(0, Qt::Unchecked);
  QVERIFY(!window_->view()->layerVisible(layer));
  QVERIFY(window_->pointCountText().startsWith(QStringLiteral("0 points")));
  item->setCheckState(0, Qt::Checked);
  QVERIFY(window_->view()->layerVisible(layer));
  // Show selected only hides the layer: its check box follows.
  clickNode(0);
  window_->slam()->poseTree()->selectedOnlyBox()->setChecked(true);
  QCOMPARE(item->checkState(0), Qt::Unchecked);
  window_->slam()->poseTree()->selectedOnlyBox()->setChecked(false);
  QCOMPARE(item->checkState(0), Qt::Checked);
  saveArtifact(window_->grab().toImage(), QStringLiteral("slam_result_in_layers"));

  // Saved in a project and reopened in a fresh window: the same result, tree and layer.
  QVERIFY(window_->isWindowModified());
  const QString folder = scratch_.filePath(QStringLiteral("slam.project"));
  const Status saved = window_->project()->saveTo(folder);
  QVERIFY2(saved.ok(), saved.ok() ? "" : saved.error().message.c_str());
  const QJsonObject project = readJson(folder + QStringLiteral("/project.json"));
  const QJsonArray runs = project[QStringLiteral("runs")].toArray();
  QCOMPARE(runs.size(), 1);
  const QJsonObject run = runs[0].toObject();
  QCOMPARE(run[QStringLiteral("resultFolder")].toString(), QDir(result_).absolutePath());
  const QJsonObject report = readJson(result_ + QStringLiteral("/report.json"));
  QCOMPARE(run[QStringLiteral("parameters")].toObject(),
           report[QStringLiteral("parameters")].toObject());
  QCOMPARE(run[QStringLiteral("report")].toObject()[QStringLiteral("cloudPoints")],
           report[QStringLiteral("cloudPoints")]);
  const int nodes = window_->slam()->poseTree()->tree()->topLevelItemCount();
  window_ = std::make_unique<MainWindow>();
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
  QSignalSpy opened(window_->project(), &ProjectFeature::opened);
  window_->openFiles({folder});
  QVERIFY(opened.wait(60000));
  QVERIFY(window_->slam()->result() != nullptr);
  QCOMPARE(window_->slam()->result()->folder, QDir(result_).absolutePath());
  QCOMPARE(window_->slam()->poseTree()->tree()->topLevelItemCount(), nodes);
  QCOMPARE(window_->view()->layerPointCount(window_->slam()->cloudLayer()), points);
  QVERIFY(window_->layers()->itemForLayer(window_->slam()->cloudLayer()) != nullptr);
  QVERIFY(!window_->isWindowModified());
  saveArtifact(window_->grab().toImage(), QStringLiteral("slam_project_reopened"));

  // The overlays on a view of their own: taken out when they go first, harmless when the
  // view goes first (they hold it weakly).
  const auto data = std::make_shared<SlamResultData>(*window_->slam()->result());
  window_.reset();
  auto* view = new CloudView;
  view->resize(640, 480);
  view->show();
  QVERIFY(QTest::qWaitForWindowExposed(view));
  view->addCloud(data->cloud);
  view->setViewDirection(ViewDirection::Top);
  const QImage plain = view->grabImage();
  auto highlight = std::make_unique<PoseHighlight>(view);
  auto trajectory = std::make_unique<TrajectoryActor>(view);
  highlight->show(*data, {0, 1}, false);
  trajectory->show(*data);
  const QImage overlaid = view->grabImage();
  QVERIFY(differingFraction(plain, overlaid) > 0.002);
  highlight.reset();
  trajectory.reset();
  QVERIFY(differingFraction(plain, view->grabImage()) < 0.0005);
  highlight = std::make_unique<PoseHighlight>(view);
  trajectory = std::make_unique<TrajectoryActor>(view);
  highlight->show(*data, {0}, true);
  trajectory->show(*data);
  view->grabImage();
  delete view;
  highlight->show(*data, {1}, false);  // no view: nothing to draw into, no crash
  trajectory->show(*data);
  trajectory->setSelected({0});
  highlight.reset();
  trajectory.reset();
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::SlamWindowTest)

#include "SlamWindowTest.moc"
