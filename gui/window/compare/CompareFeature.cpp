#include "CompareFeature.hpp"

#include <QAction>
#include <QActionGroup>
#include <QFileDialog>
#include <QLocale>
#include <QMenu>
#include <QMenuBar>
#include <QStatusBar>

#include "CompareDock.hpp"
#include "core/AtomicFile.hpp"
#include "window/BackgroundJob.hpp"
#include "window/CloudView.hpp"
#include "window/JobControls.hpp"
#include "window/MainWindow.hpp"
#include "window/measure/MeasureFeature.hpp"
#include "window/measure/MeasurementsDock.hpp"

namespace traverse::gui {
namespace {

// The job: registration (first half of the bar when asked for), distances, statistics.
Status runComparison(const PointCloud& a, PointCloud b, bool registerFirst,
                     compare::DistanceModel model, CompareOutcome& out, const Progress& progress) {
  const Progress distances = registerFirst ? progress.child(0.5, 1.0) : progress;
  if (registerFirst) {
    progress.report(0.0, "registering B onto A");
    auto r = compare::registerClouds(a, b, compare::RegistrationSettings{}, progress.child(0, 0.5));
    if (!r) return r.error();
    compare::moveCloud(b, r->T_a_b);
    out.report.registration = *r;
  }
  progress.report(registerFirst ? 0.5 : 0.0, "distances of B to A");
  compare::DistanceSettings ds;
  ds.model = model;
  auto d = compare::cloudToCloud(a, b, ds, distances);
  if (!d) return d.error();
  auto s = compare::distanceStatistics(d->distance);
  if (!s) return Error::invalid("no point of B lies within reach of A");
  out.report.model = model;
  out.report.beyond = d->beyond;
  out.report.modelFallbacks = d->modelFallbacks;
  out.report.stats = std::move(*s);
  out.distance = std::move(d->distance);
  return {};
}

QString layerName(int layer) {
  return QObject::tr("layer %1").arg(layer + 1);
}

}  // namespace

CompareFeature::CompareFeature(MainWindow* window, QMenu* tools)
    : QObject(window),
      window_(window),
      action_(tools->addAction(tr("&Compare…"))),
      colour_(nullptr),
      job_(new BackgroundJob(this)),
      dock_(new CompareDock(window->view(), job_, window)) {
  setObjectName(QStringLiteral("CompareFeature"));
  action_->setObjectName(QStringLiteral("compareAction"));
  action_->setStatusTip(
      tr("Distances of one layer to another (C2C), with registration, a "
         "histogram and statistics"));
  // View > Colour by Distance, in the colour modes' group after Colour by Label.
  if (QAction* label = window->measure()->action(QStringLiteral("colourLabel"))) {
    colour_ = new QAction(tr("Colour by &Distance"), label->parent());
    colour_->setObjectName(QStringLiteral("colourDistance"));
    colour_->setCheckable(true);
    colour_->setEnabled(false);
    if (label->actionGroup() != nullptr) label->actionGroup()->addAction(colour_);
    for (QWidget* menu : label->associatedWidgets()) {
      const auto actions = menu->actions();
      const int at = static_cast<int>(actions.indexOf(label));
      menu->insertAction(at + 1 < actions.size() ? actions[at + 1] : nullptr, colour_);
    }
    connect(colour_, &QAction::triggered, this,
            [this] { window_->view()->setColourMode(ColourMode::Distance); });
  }
  window->addDockWidget(Qt::RightDockWidgetArea, dock_);
  if (QDockWidget* measurements = window->measure()->measurementsDock()) {
    window->tabifyDockWidget(measurements, dock_);
  }
  dock_->hide();
  connect(action_, &QAction::triggered, this, &CompareFeature::showDock);
  connect(dock_, &CompareDock::compareRequested, this, [this] { (void)start(); });
  connect(dock_, &CompareDock::saveRequested, this, &CompareFeature::saveDialog);
  connect(job_, &BackgroundJob::finished, this, &CompareFeature::done);
}

CompareFeature::~CompareFeature() {
  job_->cancelAndWait();
}

void CompareFeature::showDock() {
  dock_->refreshLayers();
  dock_->show();
  dock_->raise();
}

void CompareFeature::say(const QString& message) {
  dock_->controls()->setStatus(message);
  window_->statusBar()->showMessage(message);
  emit finished(message);
}

Status CompareFeature::start() {
  if (job_->busy()) return Error::invalid("a comparison is running already");
  dock_->refreshLayers();
  const int layerA = dock_->referenceLayer(), layerB = dock_->comparedLayer();
  const CloudView* view = window_->view();
  const PointCloud* a = view->layerCloud(layerA);
  const PointCloud* b = view->layerCloud(layerB);
  Status refused;
  if (a == nullptr || b == nullptr) {
    refused = Error::invalid("Open two point clouds first: a comparison needs two visible layers.");
  } else if (layerA == layerB) {
    refused = Error::invalid(
        "Choose two different layers: the reference A and the compared B are the same.");
  } else if (Status checkA = compare::checkCloud(*a, layerName(layerA).toStdString());
             !checkA.ok()) {
    refused = checkA;
  } else if (Status checkB = compare::checkCloud(*b, layerName(layerB).toStdString());
             !checkB.ok()) {
    refused = checkB;
  }
  if (!refused.ok()) {
    say(QString::fromStdString(refused.error().message));
    return refused;
  }
  jobLayer_ = layerB;
  jobPoints_ = b->size();
  running_ = std::make_shared<CompareOutcome>();
  running_->report.a = layerName(layerA).toStdString();
  running_->report.b = layerName(layerB).toStdString();
  dock_->controls()->setRunning(true);
  dock_->controls()->setStatus(
      tr("Comparing %1 with %2…").arg(layerName(layerB), layerName(layerA)));
  job_->start([a = std::make_shared<const PointCloud>(*a),
               b = std::make_shared<const PointCloud>(*b), reg = dock_->registerFirst(),
               model = dock_->model(), out = running_](const Progress& progress) -> Status {
    return runComparison(*a, *b, reg, model, *out, progress);
  });
  return {};
}

void CompareFeature::done(const Status& status) {
  dock_->controls()->setRunning(false);
  auto out = std::move(running_);
  if (!status.ok()) {
    say(status.error().kind == ErrorKind::Cancelled
            ? tr("Cancelled; the layers' colours are unchanged.")
            : QString::fromStdString(status.error().message));
    return;
  }
  CloudView* view = window_->view();
  if (view->layerCloud(jobLayer_) == nullptr || view->layerPointCount(jobLayer_) != jobPoints_) {
    say(tr("Layer %1 changed during the comparison; compare again.").arg(jobLayer_ + 1));
    return;
  }
  outcome_ = std::move(out);
  outcomeLayer_ = jobLayer_;
  const auto& s = outcome_->report.stats;
  view->setLayerDistances(outcomeLayer_, outcome_->distance, s.min, s.max);
  if (colour_ != nullptr) {
    colour_->setEnabled(true);
    colour_->trigger();  // checks the View entry and colours by distance
  } else {
    view->setColourMode(ColourMode::Distance);
  }
  dock_->showResult(outcome_->report.registration, s, outcome_->report.beyond);
  say(tr("%1 to %2: mean distance %3, rms %4 over %5 points")
          .arg(QString::fromStdString(outcome_->report.b),
               QString::fromStdString(outcome_->report.a), distanceText(s.mean),
               distanceText(s.rms), QLocale().toString(static_cast<qulonglong>(s.count))));
}

Status CompareFeature::saveJson(const QString& path) const {
  if (outcome_ == nullptr)
    return Error::invalid("compare two layers first: there is nothing to save");
  return writeFileAtomically(path.toStdString(), compare::compareJson(outcome_->report));
}

void CompareFeature::saveDialog() {
  const QString path = QFileDialog::getSaveFileName(
      window_, tr("Save statistics"), QStringLiteral("stats.json"), tr("Statistics (*.json)"));
  if (path.isEmpty()) return;
  const Status st = saveJson(path);
  say(st.ok() ? tr("Statistics written to %1").arg(path)
              : QString::fromStdString(st.error().message));
}

}  // namespace traverse::gui
