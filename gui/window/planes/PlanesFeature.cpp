#include "PlanesFeature.hpp"

#include <QAction>
#include <QFileDialog>
#include <QLocale>
#include <QMenu>
#include <QStatusBar>

#include "PlaneHighlight.hpp"
#include "PlanesDock.hpp"
#include "core/AtomicFile.hpp"
#include "segment/PlanesJson.hpp"
#include "window/BackgroundJob.hpp"
#include "window/CloudView.hpp"
#include "window/JobControls.hpp"
#include "window/MainWindow.hpp"
#include "window/measure/MeasureFeature.hpp"
#include "window/measure/MeasurementsDock.hpp"

namespace traverse::gui {
namespace {

// Fewer points than a handful of seed cells hold cannot give a plane of the least area.
constexpr std::size_t kMinPoints = 100;

QString count(std::size_t n) {
  return QLocale().toString(static_cast<qulonglong>(n));
}

QString classCounts(const segment::PlaneResult& r) {
  int n[5] = {};
  for (const auto& p : r.planes) ++n[static_cast<int>(p.planeClass)];
  return QObject::tr("%1 floor, %2 ceiling, %3 wall, %4 pillar, %5 other")
      .arg(n[0])
      .arg(n[1])
      .arg(n[2])
      .arg(n[3])
      .arg(n[4]);
}

}  // namespace

PlanesFeature::PlanesFeature(MainWindow* window, QMenu* tools)
    : QObject(window),
      window_(window),
      action_(tools->addAction(tr("&Planes…"))),
      job_(new BackgroundJob(this)),
      dock_(new PlanesDock(window->view(), job_, window)),
      highlight_(std::make_unique<PlaneHighlight>(window->view())) {
  setObjectName(QStringLiteral("PlanesFeature"));
  action_->setObjectName(QStringLiteral("planesAction"));
  action_->setStatusTip(
      tr("Find the planes of a layer (floor, ceiling, walls, pillars) and "
         "measure between them"));
  window->addDockWidget(Qt::RightDockWidgetArea, dock_);
  // A tab beside the Measurements dock: the plane list needs the dock's full height.
  if (QDockWidget* measurements = window->measure()->measurementsDock()) {
    window->tabifyDockWidget(measurements, dock_);
  }
  dock_->hide();
  connect(action_, &QAction::triggered, this, &PlanesFeature::showDock);
  connect(dock_, &PlanesDock::findRequested, this, [this] { (void)find(); });
  connect(dock_, &PlanesDock::exportRequested, this, &PlanesFeature::exportDialog);
  connect(dock_, &PlanesDock::selectionChanged, this, &PlanesFeature::onSelection);
  connect(job_, &BackgroundJob::finished, this, &PlanesFeature::done);
}

PlanesFeature::~PlanesFeature() {
  job_->cancelAndWait();
}

void PlanesFeature::showDock() {
  dock_->refreshLayers();
  dock_->show();
  dock_->raise();
}

void PlanesFeature::say(const QString& message) {
  dock_->controls()->setStatus(message);
  window_->statusBar()->showMessage(message);
  emit finished(message);
}

Status PlanesFeature::find() {
  if (job_->busy()) return Error::invalid("planes are being found already");
  dock_->refreshLayers();
  const int layer = dock_->layer();
  const PointCloud* cloud = window_->view()->layerCloud(layer);
  Status refused;
  if (cloud == nullptr) {
    refused = Error::invalid("Open a point cloud first: there is no visible layer to search.");
  } else if (cloud->empty()) {
    refused = Error::invalid(tr("Layer %1 holds no points.").arg(layer + 1).toStdString());
  } else if (cloud->size() < kMinPoints) {
    refused = Error::invalid(tr("Layer %1 holds only %2 points; finding planes needs at least %3.")
                                 .arg(layer + 1)
                                 .arg(cloud->size())
                                 .arg(kMinPoints)
                                 .toStdString());
  } else if (Status valid = dock_->settings().validate(); !valid.ok()) {
    refused = valid;
  }
  if (!refused.ok()) {
    say(QString::fromStdString(refused.error().message));
    return refused;
  }
  settings_ = dock_->settings();
  jobLayer_ = layer;
  input_ = std::make_shared<const PointCloud>(*cloud);
  output_ = std::make_shared<segment::PlaneResult>();
  dock_->controls()->setRunning(true);
  dock_->controls()->setStatus(tr("Finding planes in %1 points…").arg(count(cloud->size())));
  job_->start([input = input_, out = output_, s = settings_](const Progress& progress) -> Status {
    auto r = segment::extractPlanes(input->positions, s, progress);
    if (!r) return r.error();
    *out = std::move(*r);
    return {};
  });
  return {};
}

void PlanesFeature::done(const Status& status) {
  dock_->controls()->setRunning(false);
  auto cloud = std::move(input_);
  auto out = std::move(output_);
  if (!status.ok()) {
    say(status.error().kind == ErrorKind::Cancelled
            ? tr("Cancelled; the layer's colours are unchanged.")
            : QString::fromStdString(status.error().message));
    return;
  }
  if (window_->view()->layerCloud(jobLayer_) == nullptr ||
      window_->view()->layerPointCount(jobLayer_) != cloud->size()) {
    say(tr("Layer %1 changed while its planes were found; find them again.").arg(jobLayer_ + 1));
    return;
  }
  highlight_->clear();
  result_ = std::move(out);
  resultCloud_ = std::move(cloud);
  resultSettings_ = settings_;
  resultLayer_ = jobLayer_;
  pair_.reset();
  window_->view()->setLayerPlanes(resultLayer_, result_->planeId);
  if (QAction* byPlane = window_->measure()->action(QStringLiteral("colourPlane"))) {
    byPlane->setEnabled(true);
    byPlane->trigger();  // checks the View entry and colours by plane
  }
  dock_->showPlanes(result_->planes, resultCloud_->origin);
  if (result_->planes.empty()) {
    say(tr("No plane of at least %1 m² in layer %2.")
            .arg(resultSettings_.minArea)
            .arg(resultLayer_ + 1));
    return;
  }
  say(tr("%1 planes in layer %2 (%3); %4 of %5 points on a plane")
          .arg(result_->planes.size())
          .arg(resultLayer_ + 1)
          .arg(classCounts(*result_), count(result_->assigned), count(resultCloud_->size())));
}

void PlanesFeature::onSelection() {
  pair_.reset();
  if (result_ == nullptr) return;
  const std::vector<int> ids = dock_->selectedPlanes();
  highlight_->show(*resultCloud_, *result_, ids);
  const Eigen::Vector3d& origin = resultCloud_->origin;
  auto plane = [this](int id) -> const segment::Plane& {
    return result_->planes[static_cast<std::size_t>(id)];
  };
  if (ids.size() == 1) {
    const segment::Plane& p = plane(ids[0]);
    dock_->setSelectionText(
        tr("Plane %1 (%2): normal (%3, %4, %5), d %6 m; %7 points, rms %8 mm, area %9 m², "
           "%10 × %11 m")
            .arg(p.id)
            .arg(QString::fromLatin1(segment::planeClassName(p.planeClass)))
            .arg(p.normal.x(), 0, 'f', 3)
            .arg(p.normal.y(), 0, 'f', 3)
            .arg(p.normal.z(), 0, 'f', 3)
            .arg(p.d + p.normal.dot(origin), 0, 'f', 3)
            .arg(count(p.inliers))
            .arg(p.rms * 1000, 0, 'f', 1)
            .arg(p.area, 0, 'f', 2)
            .arg(p.width, 0, 'f', 2)
            .arg(p.height, 0, 'f', 2));
  } else if (ids.size() == 2) {
    const segment::Plane &a = plane(ids[0]), &b = plane(ids[1]);
    pair_ = segment::planePairDistance(a.normal, a.d, b.normal, b.d, kParallelDeg);
    dock_->setSelectionText(pair_->parallel
                                ? tr("Planes %1 and %2: parallel (%3° apart), distance %4 m")
                                      .arg(a.id)
                                      .arg(b.id)
                                      .arg(pair_->angleDeg, 0, 'f', 2)
                                      .arg(pair_->distance, 0, 'f', 3)
                                : tr("Planes %1 and %2: not parallel, %3° apart")
                                      .arg(a.id)
                                      .arg(b.id)
                                      .arg(pair_->angleDeg, 0, 'f', 1));
  } else {
    dock_->setSelectionText(
        ids.empty() ? tr("Select a plane for its numbers, two for their distance.")
                    : tr("%1 planes selected; select two for their distance.").arg(ids.size()));
  }
}

Status PlanesFeature::exportJson(const QString& path) const {
  if (result_ == nullptr)
    return Error::invalid("find the planes first: there is nothing to export");
  return writeFileAtomically(
      path.toStdString(),
      segment::planesJson(*result_, resultCloud_->origin, resultCloud_->size(), resultSettings_));
}

void PlanesFeature::exportDialog() {
  const QString path = QFileDialog::getSaveFileName(
      window_, tr("Export planes"), QStringLiteral("planes.json"), tr("Planes (*.json)"));
  if (path.isEmpty()) return;
  const Status st = exportJson(path);
  say(st.ok() ? tr("Planes written to %1").arg(path) : QString::fromStdString(st.error().message));
}

}  // namespace traverse::gui
