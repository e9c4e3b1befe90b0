// Tools > Changes… (issue 13): a change detection's folder opens in the window. The folder is
// what `traverse changes` writes (changes.json, changes.ply) for two epochs of the simulated
// lab: epoch B has a table taken away, a chair moved 2 m and a cabinet added; detectChanges
// runs on them here. The cloud comes in as a layer, the dock lists one row per change the
// engine found with its class, points and box, the boxes are drawn in their class colours over
// the cloud (pixels of each colour on screen), and a file that is not a changes.json is refused
// with one sentence. Screenshot in tests/gui/artifacts/.
#include <QAction>
#include <QApplication>
#include <QLabel>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <fstream>
#include <memory>

#include "BoxSamples.hpp"
#include "ImageChecks.hpp"
#include "SimulatedLab.hpp"
#include "WindowFixture.hpp"
#include "WindowTestMain.hpp"
#include "changes/Changes.hpp"
#include "changes/Epoch.hpp"
#include "io/cloud/CloudFile.hpp"
#include "window/CloudLoader.hpp"
#include "window/CloudView.hpp"
#include "window/MainWindow.hpp"
#include "window/changes/ChangeBoxes.hpp"
#include "window/changes/ChangesDock.hpp"
#include "window/changes/ChangesFeature.hpp"

namespace traverse::gui::test {

using changes::Change;
using changes::ChangeClass;

class ChangesWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void cleanupTestCase() { window_.reset(); }
  void folderOpensWithRowsAndColouredBoxes();
  void refusesAFileThatIsNoChangesJson();

 private:
  std::unique_ptr<MainWindow> window_;
  QTemporaryDir scratch_;
  changes::ChangeResult result_;
};

namespace {

using V = Eigen::Vector3f;

// `room` (the lab's reference cloud, in its own frame) with `boxes` added, seen from the
// middle of the lab.
Result<changes::Epoch> epochOf(const PointCloud& room, const std::vector<std::pair<V, V>>& boxes,
                               const std::string& name) {
  PointCloud cloud;
  cloud.origin = room.origin;
  cloud.positions = room.positions;
  for (const auto& [lo, hi] : boxes) {
    traverse::test::addBoxFaces(cloud.positions, (lo.cast<double>() - room.origin).cast<float>(),
                                (hi.cast<double>() - room.origin).cast<float>());
  }
  const V middle = (Eigen::Vector3d(6.5, 2.75, 1.5) - room.origin).cast<float>();
  std::vector<V> viewpoints(cloud.size(), middle);
  return changes::makeEpoch(std::move(cloud), std::move(viewpoints), name);
}

// The change of class c whose box holds `inside` (world frame), or null.
const Change* findChange(const std::vector<Change>& list, ChangeClass c, const V& inside) {
  for (const auto& ch : list) {
    const Eigen::Vector3d q = inside.cast<double>();
    if (ch.changeClass == c && (q.array() >= ch.min.array()).all() &&
        (q.array() <= ch.max.array()).all()) {
      return &ch;
    }
  }
  return nullptr;
}

// Pixels within 40 of `colour` in every channel.
std::size_t pixelsNear(const QImage& image, const QColor& colour) {
  std::size_t n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QColor p = image.pixelColor(x, y);
      n += std::abs(p.red() - colour.red()) < 40 && std::abs(p.green() - colour.green()) < 40 &&
           std::abs(p.blue() - colour.blue()) < 40;
    }
  }
  return n;
}

}  // namespace

void ChangesWindowTest::initTestCase() {
  QVERIFY(scratch_.isValid());
  auto lab = simulateLabReference();
  QVERIFY(lab.ok());
  // Furniture in the lab (world frame, metres): a table (A only), a chair moved 2 m from
  // (9, 1) to (9, 3), a cabinet (B only).
  const std::pair<V, V> table{{6.0f, 1.0f, 0.0f}, {7.6f, 1.8f, 0.75f}};
  const std::pair<V, V> chairA{{9.0f, 1.0f, 0.0f}, {9.5f, 1.5f, 0.9f}};
  const std::pair<V, V> chairB{{9.0f, 3.0f, 0.0f}, {9.5f, 3.5f, 0.9f}};
  const std::pair<V, V> cabinet{{2.0f, 4.5f, 0.0f}, {3.0f, 5.3f, 1.8f}};
  auto a = epochOf(lab->cloud, {table, chairA}, "A");
  auto b = epochOf(lab->cloud, {chairB, cabinet}, "B");
  QVERIFY(a.ok() && b.ok());
  auto found = changes::detectChanges(*a, *b);
  QVERIFY2(found.ok(), found.ok() ? "" : found.error().message.c_str());
  result_ = std::move(*found);
  for (const auto& c : result_.changes) {
    qInfo("%s: %zu points, (%.2f %.2f %.2f) .. (%.2f %.2f %.2f)",
          changes::changeClassName(c.changeClass), c.points, c.min.x(), c.min.y(), c.min.z(),
          c.max.x(), c.max.y(), c.max.z());
  }
  QVERIFY(findChange(result_.changes, ChangeClass::Removed, {6.8f, 1.4f, 0.7f}) != nullptr);
  QVERIFY(findChange(result_.changes, ChangeClass::Moved, {9.25f, 3.25f, 0.5f}) != nullptr);
  QVERIFY(findChange(result_.changes, ChangeClass::Added, {2.5f, 4.9f, 0.9f}) != nullptr);
  std::ofstream(scratch_.filePath(QStringLiteral("changes.json")).toStdString())
      << changes::changesJson(result_, changes::ChangeSettings{});
  QVERIFY(writeCloudFile(scratch_.filePath(QStringLiteral("changes.ply")).toStdString(),
                         changes::changesCloud(*a, *b, result_))
              .ok());
  window_ = shownWindow();
  QVERIFY(window_ != nullptr);
}

void ChangesWindowTest::folderOpensWithRowsAndColouredBoxes() {
  ChangesFeature* feature = window_->changes();
  QVERIFY(feature != nullptr);
  QSignalSpy finished(feature, &ChangesFeature::finished);
  QVERIFY(feature->open(scratch_.path()).ok());  // the folder: changes.json and changes.ply
  QVERIFY(finished.wait(60000));
  QCOMPARE(window_->view()->layerCount(), std::size_t{1});  // changes.ply came in
  QTableWidget* table = feature->dock()->table();
  const auto& found = result_.changes;
  QCOMPARE(table->rowCount(), static_cast<int>(found.size()));
  int counts[4] = {0, 0, 0, 0};
  std::size_t boxes = 0;
  for (int row = 0; row < table->rowCount(); ++row) {
    const Change& c = found[static_cast<std::size_t>(row)];
    QCOMPARE(table->item(row, 0)->text(), QString::fromLatin1(changes::changeClassName(c.changeClass)));
    QCOMPARE(table->item(row, 1)->text(),
             QLocale().toString(static_cast<qulonglong>(c.points)));
    const Eigen::Vector3d centre = 0.5 * (c.min + c.max);
    QCOMPARE(table->item(row, 3)->text(), QStringLiteral("%1, %2, %3")
                                              .arg(centre.x(), 0, 'f', 2)
                                              .arg(centre.y(), 0, 'f', 2)
                                              .arg(centre.z(), 0, 'f', 2));
    ++counts[static_cast<int>(c.changeClass)];
    boxes += c.changeClass == ChangeClass::Moved ? 2 : 1;  // the moved one's old place too
  }
  QVERIFY(feature->dock()->summaryLabel()->text().contains(
      QStringLiteral("%1 added, %2 removed, %3 moved, %4 unobserved; registration RMSE %5 mm")
          .arg(counts[0])
          .arg(counts[1])
          .arg(counts[2])
          .arg(counts[3])
          .arg(result_.registration.rmse * 1000, 0, 'f', 1)));
  QCOMPARE(feature->boxes()->boxCount(), boxes);
  // Each class found has its colour on screen where the boxes' lines are: pixels of that
  // colour with the boxes drawn, less those of the cloud's own colouring without them.
  // Measured 115 (added), 242 (removed), 107 (moved) in a top view; bound 50.
  window_->view()->setClipAbove(2.0);  // the boxes stand under the ceiling
  window_->view()->setViewDirection(ViewDirection::Top);
  const QImage shot = window_->view()->grabImage();
  feature->boxes()->clear();
  const QImage bare = window_->view()->grabImage();
  feature->boxes()->show(feature->file()->changes);
  for (auto c : {ChangeClass::Added, ChangeClass::Removed, ChangeClass::Moved}) {
    const QColor colour = ChangeBoxes::colourOf(c);
    const auto n =
        static_cast<long>(pixelsNear(shot, colour)) - static_cast<long>(pixelsNear(bare, colour));
    qInfo("%s: %ld pixels of its colour more with the boxes", changes::changeClassName(c), n);
    QVERIFY(n > 50);
  }
  table->selectRow(1);
  QApplication::processEvents();
  saveArtifact(window_->grab().toImage(), QStringLiteral("changes-boxes"));
}

void ChangesWindowTest::refusesAFileThatIsNoChangesJson() {
  const QString path = scratch_.filePath(QStringLiteral("planes.json"));
  std::ofstream(path.toStdString()) << "{\"planes\": []}\n";
  ChangesFeature* feature = window_->changes();
  const Status st = feature->open(path);
  QVERIFY(!st.ok());
  QCOMPARE(QString::fromStdString(st.error().message),
           QStringLiteral("changes.json: no \"changes\" list; is this a changes.json?"));
  QCOMPARE(feature->dock()->summaryLabel()->text(), QString::fromStdString(st.error().message));
  QCOMPARE(feature->dock()->table()->rowCount(),
           static_cast<int>(result_.changes.size()));  // the last file stays shown
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::ChangesWindowTest)
#include "ChangesWindowTest.moc"
