// bench_gui_view --ept: the view on a generated building (tests/engine/octree/BuildingCloud.hpp)
// opened two ways in the same run, side by side: as an EPT index (octree::buildEpt, then
// CloudView::addOctree with the default point budget) and as the whole cloud (the PLY read
// into memory, CloudView::addCloud with the level-of-detail subset while moving).
#include "EptViewBench.hpp"

#include <vtkCamera.h>
#include <vtkRenderer.h>
#include <QApplication>
#include <QDir>
#include <QTest>

#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "BuildingCloud.hpp"
#include "io/cloud/CloudFile.hpp"
#include "io/cloud/CloudWriter.hpp"
#include "octree/EptBuilder.hpp"
#include "octree/EptReader.hpp"
#include "window/octree/OctreeLayer.hpp"

namespace traverse::bench {
namespace {

double residentMb() {  // VmRSS of this process [MB]
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

// Frames while the camera turns 1 degree about the focal point each frame (then turns back).
Frame movingFrames(gui::CloudView& view, int frames) {
  vtkCamera* camera = view.renderer()->GetActiveCamera();
  view.setInteracting(true);
  const Frame f = medianFrame(view, frames, [camera] { camera->Azimuth(1.0); });
  view.setInteracting(false);
  camera->Azimuth(-frames);
  return f;
}

bool writeBuilding(std::size_t n, const std::string& path) {
  CloudWriter w;
  auto st = w.open(path, kIntensity | kColor | kTime | kLabel);
  if (st.ok()) {
    test::generateBuilding(n, 1 << 20, 11, [&](const PointCloud& c) {
      if (st.ok()) st = w.write(c);
    });
  }
  if (st.ok()) st = w.close();
  if (!st.ok()) std::fprintf(stderr, "bench_gui_view: %s\n", st.error().message.c_str());
  return st.ok();
}

// The building and its index are made in a child process, so that the memory they take is
// not counted in the view's resident memory. The child prints the index time and nodes.
bool makeBuilding(std::size_t n, const std::string& ply, const std::string& ept) {
  std::fflush(stdout);
  const pid_t child = fork();
  if (child == 0) {
    if (!writeBuilding(n, ply)) _exit(1);
    const auto t0 = Clock::now();
    auto report = octree::buildEpt({ply}, ept);
    if (!report.ok()) {
      std::fprintf(stderr, "bench_gui_view: %s\n", report.error().message.c_str());
      _exit(1);
    }
    std::printf("%5.1f M index: %.1f s, %zu nodes, depth %d\n", double(n) / 1e6, seconds(t0),
                report->nodes, report->depth);
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  return child > 0 && waitpid(child, &status, 0) == child && WIFEXITED(status) &&
         WEXITSTATUS(status) == 0;
}

void benchEpt(gui::CloudView& view, double m, const std::string& ept,
              const EptBenchSettings& settings) {
  const int frames = settings.frames;
  const std::string& screenshot = settings.screenshot;
  view.removeAll();
  malloc_trim(0);
  auto t0 = Clock::now();
  auto reader = octree::EptReader::open(ept);
  if (!reader.ok()) return;
  const double floorZ = reader->info().boundsConforming.empty()
                            ? reader->info().bounds.min.z()
                            : reader->info().boundsConforming.min.z();
  const int id =
      view.addOctree(std::make_shared<const octree::EptReader>(std::move(reader).value()));
  gui::OctreeLayer& layer = *view.octreeLayer(id);
  if (settings.clipAbove >= 0) view.setClipAbove(floorZ + settings.clipAbove);
  if (settings.zoom > 0 && settings.zoom != 1.0) {
    view.renderer()->GetActiveCamera()->Dolly(settings.zoom);
    view.render();
  }
  for (int i = 0; i < 6000 && layer.drawnPoints() == 0; ++i) QTest::qWait(5);
  view.grabImage();  // the first frame with points in it
  const double first = seconds(t0);
  const std::size_t firstDrawn = layer.drawnPoints();
  for (int i = 0; i < 12000 && layer.pendingTiles() > 0; ++i) {
    view.render();
    QTest::qWait(5);
  }
  const double refined = seconds(t0);
  const Frame still = medianFrame(view, frames, {});
  const std::size_t stillDrawn = layer.drawnPoints();
  if (!screenshot.empty()) {
    const QString path =
        QStringLiteral("%1-%2M.png").arg(QString::fromStdString(screenshot)).arg(m);
    if (!view.grabImage().save(path))
      std::fprintf(stderr, "bench_gui_view: cannot write %s\n", qPrintable(path));
  }
  const Frame moving = movingFrames(view, frames);
  const std::size_t movingDrawn = layer.drawnPoints();
  view.render();
  t0 = Clock::now();
  const auto hit = view.pick(QPoint(640, 400));
  const double pick = seconds(t0);
  std::printf(
      "%5.1f M EPT:   first frame %.2f s (%zu points), "
      "refined %.2f s; still frame %.0f ms (cpu %.0f; %zu drawn), moving frame %.0f ms "
      "(cpu %.0f; %zu drawn), pick %.0f ms%s, tiles %.0f MB, resident %.0f MB\n",
      m, first, firstDrawn, refined, still.wall * 1e3, still.cpu * 1e3, stillDrawn,
      moving.wall * 1e3, moving.cpu * 1e3, movingDrawn, pick * 1e3, hit ? "" : " (no hit)",
      layer.residentBytes() / 1048576.0, residentMb());
  std::fflush(stdout);
  view.setClipAbove(std::nullopt);
  view.removeAll();
}

void benchWhole(gui::CloudView& view, double m, const std::string& ply, int frames) {
  view.removeAll();
  malloc_trim(0);
  auto t0 = Clock::now();
  auto cloud = readCloudFile(ply);
  if (!cloud.ok()) return;
  const double read = seconds(t0);
  t0 = Clock::now();
  view.addCloud(cloud.value());
  const double add = seconds(t0);
  cloud = PointCloud();
  const Frame still = medianFrame(view, frames, {});
  const Frame moving = movingFrames(view, frames);
  view.setInteracting(true);
  const std::size_t movingDrawn = view.drawnPointCount();
  view.setInteracting(false);
  view.render();
  t0 = Clock::now();
  const auto hit = view.pick(QPoint(640, 400));
  const double pick = seconds(t0);
  std::printf(
      "%5.1f M whole: read %.1f s, add (first frame) %.2f s; still frame %.0f ms "
      "(cpu %.0f), moving frame %.0f ms (cpu %.0f; %zu drawn), pick %.0f ms%s, "
      "resident %.0f MB\n",
      m, read, add, still.wall * 1e3, still.cpu * 1e3, moving.wall * 1e3, moving.cpu * 1e3,
      movingDrawn, pick * 1e3, hit ? "" : " (no hit)", residentMb());
  std::fflush(stdout);
  view.removeAll();
}

}  // namespace

void runEptBench(gui::CloudView& view, const std::vector<double>& millions,
                 const EptBenchSettings& settings) {
  const bool keep = !settings.keep.empty();
  const QString dir =
      keep ? QString::fromStdString(settings.keep)
           : QDir::temp().filePath(
                 QStringLiteral("traverse-view-bench-%1").arg(QApplication::applicationPid()));
  QDir().mkpath(dir);
  const gui::PointBudget budget = view.pointBudget();
  std::printf(
      "EPT budget %llu points still, %llu moving, %zu MB of tiles; point size %s, EDL %s; "
      "resident before any cloud %.0f MB; work folder %s\n",
      static_cast<unsigned long long>(budget.still), static_cast<unsigned long long>(budget.moving),
      budget.memoryMb,
      view.pointSize() > 0 ? qPrintable(QString::number(view.pointSize())) : "automatic",
      view.eyeDomeLighting() ? "on" : "off", residentMb(), qPrintable(dir));
  for (double m : millions) {
    const QString stem =
        keep ? QStringLiteral("/building-%1M").arg(m) : QStringLiteral("/building");
    const std::string ply = (dir + stem + QStringLiteral(".ply")).toStdString();
    const std::string ept = (dir + stem + QStringLiteral("-ept")).toStdString();
    const bool reuse = keep && QFile::exists(QString::fromStdString(ept + "/ept.json")) &&
                       (m > settings.wholeUpTo || QFile::exists(QString::fromStdString(ply)));
    if (reuse) {
      std::printf("%5.1f M index: kept from an earlier run (%s)\n", m, ept.c_str());
    } else {
      QDir(QString::fromStdString(ept)).removeRecursively();
      if (!makeBuilding(static_cast<std::size_t>(m * 1e6), ply, ept)) break;
    }
    benchEpt(view, m, ept, settings);
    if (m <= settings.wholeUpTo) benchWhole(view, m, ply, settings.frames);
    if (!keep) {
      QDir(QString::fromStdString(ept)).removeRecursively();
      QFile::remove(QString::fromStdString(ply));
    }
  }
  if (!keep) QDir(dir).removeRecursively();
}

}  // namespace traverse::bench
