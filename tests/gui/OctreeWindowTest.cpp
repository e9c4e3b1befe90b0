// An indexed cloud (EPT) in the window, end to end on the simulated lab-13m: the reference
// cloud is written as PLY and indexed with octree::buildEpt; the window opens both (the PLY
// whole, the EPT folder as an indexed layer) and must pick the same points at the same
// screen positions (the EPT keeps positions to 0.1 mm), draw within its point budget, coarse
// while moving and finer once still, and show a damaged index (a truncated tile, a tile the
// hierarchy lists but that is missing) with a one-sentence message and the rest of the cloud.
#include <QApplication>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <tuple>

#include "ImageChecks.hpp"
#include "SimulatedLab.hpp"
#include "WindowTestMain.hpp"
#include "io/cloud/CloudFile.hpp"
#include "octree/EptBuilder.hpp"
#include "octree/EptReader.hpp"
#include "window/CloudLoader.hpp"
#include "window/CloudView.hpp"
#include "window/MainWindow.hpp"
#include "window/octree/OctreeLayer.hpp"
#include "window/octree/PointSplat.hpp"
#include "window/project/ProjectFeature.hpp"

namespace traverse::gui::test {
namespace {

namespace fs = std::filesystem;

// Renders until the indexed layer has every tile its selection asks for (bounded: 60 s).
bool settle(CloudView& view, const OctreeLayer& layer) {
  for (int i = 0; i < 1200; ++i) {
    view.render();
    if (layer.pendingTiles() == 0) return true;
    QTest::qWait(50);
  }
  return false;
}

}  // namespace

class OctreeWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void picksEqualTheFullCloud();
  void drawsWithinTheBudgetCoarseToFine();
  void splatsLookLikeGlPoints();
  void splatsAreTheSameOnAnyThreadCount();
  void damagedTilesAreReportedAndTheRestShown();
  void aProjectKeepsTheIndexedLayer();

 private:
  // Opens `paths` in a fresh window whose view has `budget` (and is moving if `moving`)
  // from its first frame.
  std::unique_ptr<MainWindow> openWindow(const QStringList& paths, const PointBudget& budget,
                                         bool moving = false);

  QTemporaryDir dir_;
  QString plyPath_, eptPath_;
  std::size_t points_ = 0;
};

void OctreeWindowTest::initTestCase() {
  QVERIFY(dir_.isValid());
  auto lab = simulateLabReference();
  QVERIFY2(lab.ok(), lab.ok() ? "" : lab.error().message.c_str());
  points_ = lab->cloud.size();
  plyPath_ = dir_.filePath(QStringLiteral("lab.ply"));
  eptPath_ = dir_.filePath(QStringLiteral("lab-ept"));
  QVERIFY(writeCloudFile(plyPath_.toStdString(), lab->cloud).ok());
  // Span 32: several levels for a lab of this size, so the budget has nodes to choose from.
  octree::IndexSettings settings;
  settings.span = 32;
  settings.memoryMb = 512;
  auto report = octree::buildEpt({plyPath_.toStdString()}, eptPath_.toStdString(), settings);
  QVERIFY2(report.ok(), report.ok() ? "" : report.error().message.c_str());
  QCOMPARE(report->points, std::uint64_t(points_));
  qInfo("lab: %zu points, EPT of %zu nodes, depth %d", points_, report->nodes, report->depth);
  QVERIFY(report->depth >= 3);
}

std::unique_ptr<MainWindow> OctreeWindowTest::openWindow(const QStringList& paths,
                                                         const PointBudget& budget, bool moving) {
  auto window = std::make_unique<MainWindow>();
  window->view()->setPointBudget(budget);
  window->view()->setInteracting(moving);
  window->resize(1280, 800);
  window->show();
  if (!QTest::qWaitForWindowExposed(window.get())) return nullptr;
  QSignalSpy idle(window->loader(), &CloudLoader::idle);
  window->openFiles(paths);
  if (!idle.wait(60000)) return nullptr;
  return window;
}

void OctreeWindowTest::picksEqualTheFullCloud() {
  // A small budget: what is drawn is coarse, the pick must still find the full-resolution point.
  auto window = openWindow({plyPath_, eptPath_}, {20000, 5000, 256});
  QVERIFY(window != nullptr);
  CloudView* view = window->view();
  QCOMPARE(view->layerCount(), std::size_t{2});
  OctreeLayer* octree = view->octreeLayer(1);
  QVERIFY(octree != nullptr);
  QVERIFY(view->octreeLayer(0) == nullptr);
  QCOMPARE(view->layerPointCount(1), points_);
  QVERIFY(settle(*view, *octree));
  QVERIFY(octree->drawnPoints() <= 20000);
  // Where 16 points of the whole cloud appear on the screen (evenly spread over the cloud).
  const PointCloud& full = *view->layerCloud(0);
  const QSize size = view->renderWidget()->size();
  int tried = 0, hits = 0;
  for (std::size_t k = 0; k < 16; ++k) {
    const auto at = view->worldToWidget(full.world(k * full.size() / 16 + 7));
    if (!at || at->x() < 0 || at->y() < 0 || at->x() >= size.width() || at->y() >= size.height()) {
      continue;
    }
    ++tried;
    const QPoint pixel = at->toPoint();
    view->setLayerVisible(1, false);
    view->setLayerVisible(0, true);
    const auto whole = view->pick(pixel);
    view->setLayerVisible(0, false);
    view->setLayerVisible(1, true);
    const auto indexed = view->pick(pixel);
    QCOMPARE(indexed.has_value(), whole.has_value());
    if (!whole) continue;
    ++hits;
    QCOMPARE(whole->layer, 0);
    QCOMPARE(indexed->layer, 1);
    // Same point: the EPT rounds each coordinate to 0.1 mm (at most 0.05 mm off an axis,
    // 0.087 mm in all): bound 0.1 mm.
    const double apart = (indexed->world - whole->world).norm();
    QVERIFY2(
        apart < 1e-4,
        qPrintable(
            QStringLiteral("at (%1, %2): %3 m apart").arg(pixel.x()).arg(pixel.y()).arg(apart)));
  }
  qInfo("%d of %d picks hit; each the same point in both layers", hits, tried);
  QVERIFY(tried >= 12);    // the iso view shows the whole lab
  QVERIFY(hits == tried);  // a point's own screen position always holds a point
}

void OctreeWindowTest::drawsWithinTheBudgetCoarseToFine() {
  const PointBudget budget{150000, 15000, 256};
  auto window = openWindow({eptPath_}, budget, true);  // moving from the first frame
  QVERIFY(window != nullptr);
  CloudView* view = window->view();
  OctreeLayer* octree = view->octreeLayer(0);
  QVERIFY(octree != nullptr);
  QVERIFY(settle(*view, *octree));
  const std::size_t moving = octree->drawnPoints();
  QVERIFY(moving > 0);
  QVERIFY(moving <= budget.moving);
  view->setInteracting(false);
  view->render();
  const std::size_t first = octree->drawnPoints();  // before the finer tiles arrive
  QVERIFY(settle(*view, *octree));
  const std::size_t still = octree->drawnPoints();
  qInfo("drawn: moving %zu, still at once %zu, still refined %zu of %zu (budget %llu / %llu)",
        moving, first, still, points_, static_cast<unsigned long long>(budget.still),
        static_cast<unsigned long long>(budget.moving));
  QVERIFY(still <= budget.still);
  QVERIFY(still > moving);
  QVERIFY(still > first);  // the still frame grew as tiles came in (coarse to fine)
  QCOMPARE(view->drawnPointCount(), still);
  // Colour by intensity works on the tiles; the picture shows the lab.
  view->setColourMode(ColourMode::Intensity);
  const QImage image = view->grabImage();
  QVERIFY(nonBackgroundFraction(image, CloudView::backgroundColour()) > 0.05);
  QVERIFY(saturatedFraction(image) > 0.02);
  view->setColourMode(ColourMode::Height);
  view->setEyeDomeLighting(true);
  const QImage edl = view->grabImage();
  QVERIFY(nonBackgroundFraction(edl, CloudView::backgroundColour()) > 0.05);
  QVERIFY(!saveArtifact(window->grab().toImage(), QStringLiteral("octree_lab_still")).isEmpty());
}

// The indexed layer's tiles are splatted on the CPU (SplatProp); the same points as a cloud
// layer are drawn by VTK as GL points: both must give the same picture in each colour mode,
// at another point size, with points hidden above a height and with EDL.
void OctreeWindowTest::splatsLookLikeGlPoints() {
  auto window = openWindow({eptPath_}, {400000, 5000, 1024});
  QVERIFY(window != nullptr);
  CloudView* view = window->view();
  OctreeLayer* octree = view->octreeLayer(0);
  QVERIFY(octree != nullptr);
  QVERIFY(settle(*view, *octree));
  // The shown tiles' points as one cloud (world positions kept), drawn by VTK.
  const auto tiles = octree->shownTiles();
  QVERIFY(!tiles.empty());
  PointCloud drawn;
  drawn.origin = tiles.front()->origin;
  for (const auto& tile : tiles) {
    for (std::size_t i = 0; i < tile->size(); ++i) {
      drawn.pushFrom(*tile, i);
      drawn.positions.back() = (tile->world(i) - drawn.origin).cast<float>();
    }
  }
  QCOMPARE(drawn.size(), octree->drawnPoints());
  QVERIFY(drawn.size() > 300000);
  QCOMPARE(view->addCloud(drawn), 1);
  const auto both = [&](const char* what) {
    view->setLayerVisible(0, false);
    view->setLayerVisible(1, true);
    const QImage gl = view->grabImage();
    view->setLayerVisible(1, false);
    view->setLayerVisible(0, true);
    const bool settled = settle(*view, *octree);
    const QImage splat = view->grabImage();
    const double shown = nonBackgroundFraction(splat, CloudView::backgroundColour());
    const double differ = differingFraction(gl, splat, 24);
    qInfo("%s: %.1f %% of the view shows points, %.3f %% of it differs", what, 100 * shown,
          100 * differ / std::max(shown, 1e-9));
    view->setLayerVisible(1, true);
    return settled && shown > 0.05 &&
                   nonBackgroundFraction(gl, CloudView::backgroundColour()) > 0.05
               ? differ / shown
               : 1.0;
  };
  // Measured in two runs: 0.003-0.029 % of the shown pixels differ, 0.21-0.41 % with EDL
  // (ties between points at one depth); bound 2 %. Splats moved by one pixel: 15.6 %.
  QVERIFY(both("height") < 0.02);
  view->setColourMode(ColourMode::Intensity);
  QVERIFY(both("intensity") < 0.02);
  view->setColourMode(ColourMode::Height);
  view->setPointSize(4);
  QVERIFY(both("4 px points") < 0.02);
  view->setPointSize(0);
  const Bounds box = octree->sceneBounds();
  view->setClipAbove(view->sceneOrigin().z() + 0.5 * (box.min.z() + box.max.z()));
  QVERIFY(both("hidden above mid-height") < 0.02);
  view->setClipAbove(std::nullopt);
  view->setEyeDomeLighting(true);
  QVERIFY(both("eye-dome lighting") < 0.02);
  QVERIFY(!saveArtifact(view->grabImage(), QStringLiteral("octree_lab_splat_edl")).isEmpty());
}

// PointSplat deals rows to threads: 1, 2 or 3 threads must give the same pixels, the nearest
// of overlapping points must win, and the hide plane must hide.
void OctreeWindowTest::splatsAreTheSameOnAnyThreadCount() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Eigen::Vector3f> points(200000);
  std::vector<std::uint32_t> rgba(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i] = {u(rng), u(rng), u(rng)};
    rgba[i] = 0xff000000u | static_cast<std::uint32_t>(rng() & 0xffffffu);
  }
  // A perspective view from z = 4 looking down -z (GL's clip matrix: fov 60 deg, 1..10 m).
  const float f = 1.0f / std::tan(30.0f * float(M_PI) / 180.0f), n = 1.0f, far = 10.0f;
  Eigen::Matrix4f clipFromView;
  clipFromView << f / 1.6f, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + n) / (n - far),
      2 * far * n / (n - far), 0, 0, -1, 0;
  Eigen::Matrix4f viewFromLocal = Eigen::Matrix4f::Identity();
  viewFromLocal(2, 3) = -4.0f;
  SplatSet set{points.data(), rgba.data(), points.size(), clipFromView * viewFromLocal};
  SplatSettings settings;
  settings.width = 640;
  settings.height = 400;
  settings.pointSize = 3;
  std::vector<SplatImage> images(3);
  for (int threads = 1; threads <= 3; ++threads) {
    settings.threads = threads;
    splat({set}, settings, images[std::size_t(threads - 1)]);
  }
  const auto same = [](const SplatImage& a, const SplatImage& b) {
    if (a.pixels.size() != b.pixels.size()) return false;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
      if (a.pixels[i].depth != b.pixels[i].depth || a.pixels[i].rgba != b.pixels[i].rgba) {
        return false;
      }
    }
    return std::tie(a.rowMin, a.rowMax, a.colMin, a.colMax) ==
           std::tie(b.rowMin, b.rowMax, b.colMin, b.colMax);
  };
  QVERIFY(same(images[0], images[1]));
  QVERIFY(same(images[0], images[2]));
  std::size_t covered = 0;
  for (const SplatPixel& p : images[0].pixels) covered += p.depth < 1.0f ? 1 : 0;
  qInfo("200,000 points of 3 px: %zu of %d pixels covered", covered, 640 * 400);
  QVERIFY(covered > 640 * 400 / 10);  // measured 51,813 (20 %)
  // Two points on the axis, the nearer one (z = 0.5) hides the farther (z = -0.5).
  std::vector<Eigen::Vector3f> pair{{0, 0, -0.5f}, {0, 0, 0.5f}};
  std::vector<std::uint32_t> colours{0xff0000ffu, 0xff00ff00u};
  SplatSet two{pair.data(), colours.data(), 2, clipFromView * viewFromLocal};
  SplatImage image;
  splat({two}, settings, image);
  const SplatPixel centre = image.pixels[std::size_t(200 * 640 + 320)];
  QCOMPARE(centre.rgba, 0xff00ff00u);
  std::swap(pair[0], pair[1]);
  std::swap(colours[0], colours[1]);
  splat({two}, settings, image);
  QCOMPARE(image.pixels[std::size_t(200 * 640 + 320)].rgba, 0xff00ff00u);  // order does not matter
  // Hidden above z = 0 (normal -z): only the farther point is left.
  two.hidePlane = Eigen::Vector4f(0, 0, -1, 0);
  splat({two}, settings, image);
  QCOMPARE(image.pixels[std::size_t(200 * 640 + 320)].rgba, 0xff0000ffu);
}

void OctreeWindowTest::damagedTilesAreReportedAndTheRestShown() {
  const fs::path damaged = fs::path(dir_.filePath(QStringLiteral("damaged-ept")).toStdString());
  fs::copy(eptPath_.toStdString(), damaged, fs::copy_options::recursive);
  // Depth 1 tiles: one truncated by 5 bytes, one deleted (the hierarchy still lists it).
  std::vector<fs::path> depth1;
  for (const auto& entry : fs::directory_iterator(damaged / "ept-data")) {
    if (entry.path().filename().string().rfind("1-", 0) == 0) depth1.push_back(entry.path());
  }
  std::sort(depth1.begin(), depth1.end());
  QVERIFY(depth1.size() >= 2);
  fs::resize_file(depth1[0], fs::file_size(depth1[0]) - 5);
  fs::remove(depth1[1]);
  auto window = openWindow({QString::fromStdString(damaged.string())}, {400000, 40000, 256});
  QVERIFY(window != nullptr);
  CloudView* view = window->view();
  OctreeLayer* octree = view->octreeLayer(0);
  QVERIFY(octree != nullptr);
  QVERIFY(settle(*view, *octree));
  QTest::qWait(200);  // the last problem's queued message
  const QString message = window->statusBar()->currentMessage();
  qInfo("status: %s", qPrintable(message));
  QVERIFY(message.contains(QStringLiteral("ept-data/1-")));
  QVERIFY(message.contains(QStringLiteral("rest of the cloud is shown")));
  QVERIFY(octree->drawnPoints() > points_ / 10);
  QVERIFY(nonBackgroundFraction(view->grabImage(), CloudView::backgroundColour()) > 0.05);
}

void OctreeWindowTest::aProjectKeepsTheIndexedLayer() {
  const QString folder = dir_.filePath(QStringLiteral("survey"));
  {
    auto window = openWindow({eptPath_}, {100000, 10000, 256});
    QVERIFY(window != nullptr);
    const Status saved = window->project()->saveTo(folder);
    QVERIFY2(saved.ok(), saved.ok() ? "" : saved.error().message.c_str());
  }
  auto window = std::make_unique<MainWindow>();
  window->show();
  QVERIFY(QTest::qWaitForWindowExposed(window.get()));
  QSignalSpy opened(window->project(), &ProjectFeature::opened);
  QVERIFY(window->project()->open(folder));
  QVERIFY(opened.count() == 1 || opened.wait(60000));
  QCOMPARE(window->view()->layerCount(), std::size_t{1});
  QVERIFY(window->view()->octreeLayer(0) != nullptr);
  QCOMPARE(window->view()->layerPointCount(0), points_);
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::OctreeWindowTest)
#include "OctreeWindowTest.moc"
