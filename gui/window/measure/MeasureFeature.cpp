#include "MeasureFeature.hpp"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QStatusBar>
#include <QUndoStack>

#include "MeasureTool.hpp"
#include "MeasurementStore.hpp"
#include "MeasurementsDock.hpp"
#include "SectionDialog.hpp"
#include "SectionDock.hpp"
#include "SectionRunner.hpp"
#include "SectionView.hpp"
#include "measure/Measurements.hpp"
#include "measure/WallLines.hpp"
#include "window/CloudLoader.hpp"
#include "window/CloudView.hpp"
#include "window/MainWindow.hpp"

namespace traverse::gui {
namespace {

constexpr double kLineOvershoot = 0.25;  // [m] a drawn section line runs past its picks

QMenu* findMenu(QMenuBar* bar, const QString& title) {
  for (QAction* action : bar->actions()) {
    if (action->menu() != nullptr && action->menu()->title() == title) return action->menu();
  }
  return nullptr;
}

QAction* actionAfter(QMenu* menu, QAction* action) {
  const QList<QAction*> actions = menu->actions();
  const int i = actions.indexOf(action);
  return i >= 0 && i + 1 < actions.size() ? actions[i + 1] : nullptr;
}

}  // namespace

MeasureFeature* installMeasuring(MainWindow* window) { return new MeasureFeature(window); }

MeasureFeature::MeasureFeature(MainWindow* window)
    : QObject(window),
      window_(window),
      view_(window->view()),
      store_(new MeasurementStore(this)),
      tool_(new MeasureTool(window->view(), store_, this)) {
  setObjectName(QStringLiteral("MeasureFeature"));
  qRegisterMetaType<traverse::Status>();
  createMenus();
  sectionDock_ = new SectionDock(window);
  window->addDockWidget(Qt::BottomDockWidgetArea, sectionDock_);
  sectionDock_->hide();  // until there is a section
  runner_ = new SectionRunner(window);
  runner_->setParent(this);
  connect(runner_, &SectionRunner::finished, this, [this](const SectionOutcome& outcome) {
    sectionDock_->setSection(outcome.section, outcome.walls);
    sectionDock_->show();
    sectionDock_->raise();
    emit sectionFinished(Status());
  });
  connect(runner_, &SectionRunner::failed, this, [this](const QString& message) {
    const Status status = Error::invalid(message.toStdString());
    report(status, tr("Section"));
    emit sectionFinished(status);
  });
  connect(runner_, &SectionRunner::cancelled, this, [this] {
    window_->statusBar()->showMessage(tr("The section was cancelled"), 5000);
    emit sectionFinished(Error::cancelled());
  });
  connect(sectionDock_, &SectionDock::exported, this, &MeasureFeature::exported);
  connect(sectionDock_->view(), &SectionView::wallDistanceMeasured, this,
          [this](const measure::WallDistance& d) {
            const measure::Section* s = sectionDock_->view()->section();
            auto m = measure::makeMeasurement(
                store_->nextName(measure::MeasurementKind::WallToWall).toStdString(),
                measure::MeasurementKind::WallToWall, {s->toWorld(d.footA), s->toWorld(d.footB)},
                d.distance);
            if (m) store_->add(std::move(*m));
          });
  connect(tool_, &MeasureTool::missed, this, [this] {
    window_->statusBar()->showMessage(tr("No point near the click"), 3000);
  });
  connect(tool_, &MeasureTool::sectionLineDrawn, this,
          [this](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
            // Past both picks, so the walls picked at the ends are cut too.
            const Eigen::Vector2d d = (b - a).head<2>().normalized() * kLineOvershoot;
            report(makeVerticalSection(a.head<2>() - d, b.head<2>() + d, pendingHalfWidth_),
                   tr("Vertical section"));
          });
  connect(window->loader(), &CloudLoader::loaded, this, [this] { updateViewEntries(); });
  updateViewEntries();
}

QAction* MeasureFeature::action(const QString& objectName) const {
  return window_->findChild<QAction*>(objectName);
}

QAction* MeasureFeature::addModeAction(QMenu* menu, const QString& text, const QString& name,
                                       int mode, const QKeySequence& key) {
  QAction* action = menu->addAction(text);
  action->setObjectName(name);
  action->setCheckable(true);
  action->setShortcut(key);
  connect(action, &QAction::toggled, this, [this, mode](bool on) {
    if (on) {
      tool_->setMode(static_cast<MeasureTool::Mode>(mode));
      window_->statusBar()->showMessage(tr("Click points on the cloud (Esc drops them)"));
    } else if (tool_->mode() == static_cast<MeasureTool::Mode>(mode)) {
      tool_->setMode(MeasureTool::Mode::None);
    }
  });
  return action;
}

void MeasureFeature::createMenus() {
  QMenuBar* bar = window_->menuBar();
  QMenu* view = findMenu(bar, tr("&View"));
  QMenu* help = findMenu(bar, tr("&Help"));
  auto* edit = new QMenu(tr("&Edit"), window_);
  bar->insertMenu(view != nullptr ? view->menuAction() : nullptr, edit);
  QAction* undo = store_->undoStack()->createUndoAction(this, tr("&Undo"));
  undo->setObjectName(QStringLiteral("editUndo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = store_->undoStack()->createRedoAction(this, tr("&Redo"));
  redo->setObjectName(QStringLiteral("editRedo"));
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);

  auto* measure = new QMenu(tr("&Measure"), window_);
  bar->insertMenu(help != nullptr ? help->menuAction() : nullptr, measure);
  auto* modes = new QActionGroup(this);
  modes->setExclusionPolicy(QActionGroup::ExclusionPolicy::ExclusiveOptional);
  QList<QAction*> dockActions;
  using Mode = MeasureTool::Mode;
  for (auto [text, name, mode, key] :
       {std::tuple{tr("&Distance"), QStringLiteral("measureDistance"), Mode::Distance,
                   QKeySequence(Qt::Key_D)},
        std::tuple{tr("&Polyline"), QStringLiteral("measurePolyline"), Mode::Polyline,
                   QKeySequence(Qt::Key_P)},
        std::tuple{tr("&Height Difference"), QStringLiteral("measureHeight"), Mode::Height,
                   QKeySequence(Qt::Key_H)}}) {
    QAction* a = addModeAction(measure, text, name, static_cast<int>(mode), key);
    modes->addAction(a);
    dockActions << a;
  }
  connect(tool_, &MeasureTool::modeChanged, this, [modes](MeasureTool::Mode mode) {
    if (mode == MeasureTool::Mode::None || mode == MeasureTool::Mode::SectionLine) {
      if (QAction* checked = modes->checkedAction()) checked->setChecked(false);
    }
  });
  measure->addSeparator();
  QAction* section = measure->addAction(tr("New &Section..."), this,
                                        &MeasureFeature::showSectionDialog);
  section->setObjectName(QStringLiteral("measureSection"));
  section->setShortcut(Qt::Key_S);
  measure->addSeparator();
  QAction* csv = measure->addAction(tr("&Export Measurements as CSV..."), this,
                                    &MeasureFeature::exportCsvDialog);
  csv->setObjectName(QStringLiteral("measureExportCsv"));
  QAction* save = measure->addAction(tr("Sa&ve Measurements..."), this, &MeasureFeature::saveDialog);
  save->setObjectName(QStringLiteral("measureSave"));
  QAction* open = measure->addAction(tr("&Open Measurements..."), this, &MeasureFeature::openDialog);
  open->setObjectName(QStringLiteral("measureOpen"));
  dockActions << csv;

  measurementsDock_ = new MeasurementsDock(store_, dockActions, window_);
  window_->addDockWidget(Qt::RightDockWidgetArea, measurementsDock_);
  if (view != nullptr) createViewEntries(view);
}

void MeasureFeature::createViewEntries(QMenu* view) {
  QAction* ring = window_->colourAction(ColourMode::Ring);
  QActionGroup* group = ring != nullptr ? ring->actionGroup() : nullptr;
  QAction* before = ring != nullptr ? actionAfter(view, ring) : nullptr;
  for (auto [text, name, mode] :
       {std::tuple{tr("Colour by &Pose"), QStringLiteral("colourPose"), ColourMode::Pose},
        std::tuple{tr("Colour by Pla&ne"), QStringLiteral("colourPlane"), ColourMode::Plane},
        std::tuple{tr("Colour by &Label"), QStringLiteral("colourLabel"), ColourMode::Label}}) {
    auto* a = new QAction(text, view);
    a->setObjectName(name);
    a->setCheckable(true);
    if (group != nullptr) group->addAction(a);
    connect(a, &QAction::triggered, this, [this, m = mode] { view_->setColourMode(m); });
    view->insertAction(before, a);
  }
  view->addSeparator();
  QMenu* size = view->addMenu(tr("Point Si&ze"));
  auto* sizes = new QActionGroup(size);
  for (int px : {0, 1, 2, 3, 4, 6}) {
    QAction* a = size->addAction(px == 0 ? tr("Automatic") : tr("%1 px").arg(px));
    a->setObjectName(QStringLiteral("pointSize%1").arg(px));
    a->setCheckable(true);
    a->setChecked(px == 0);
    sizes->addAction(a);
    connect(a, &QAction::triggered, this, [this, px] { view_->setPointSize(float(px)); });
  }
  QMenu* lod = view->addMenu(tr("&Level of Detail While Moving"));
  auto* lods = new QActionGroup(lod);
  for (int points : {0, 100000, 300000, 1000000, 3000000}) {
    QAction* a = lod->addAction(points == 0 ? tr("Off (always all points)")
                                            : tr("%1 k points").arg(points / 1000));
    a->setObjectName(QStringLiteral("lod%1").arg(points));
    a->setCheckable(true);
    lods->addAction(a);
    connect(a, &QAction::triggered, this, [this, points] {
      view_->setLodThreshold(static_cast<std::size_t>(points));
      window_->statusBar()->showMessage(tr("Applies to the clouds opened from now on"), 5000);
    });
  }
  connect(lod, &QMenu::aboutToShow, this, [this, lods] {
    for (QAction* a : lods->actions()) {
      a->setChecked(a->objectName() == QStringLiteral("lod%1").arg(view_->lodThreshold()));
    }
  });
  QAction* edl = view->addAction(tr("&Eye-Dome Lighting"));
  edl->setObjectName(QStringLiteral("viewEdl"));
  edl->setCheckable(true);
  edl->setShortcut(Qt::Key_E);
  connect(edl, &QAction::toggled, view_, &CloudView::setEyeDomeLighting);
  QAction* ceiling = view->addAction(tr("&Hide Points Above..."));
  ceiling->setObjectName(QStringLiteral("viewClip"));
  ceiling->setCheckable(true);
  connect(ceiling, &QAction::triggered, this, [this, ceiling](bool on) {
    if (!on) {
      view_->setClipAbove(std::nullopt);
      return;
    }
    bool ok = false;
    const double z = QInputDialog::getDouble(window_, tr("Hide points above"),
                                             tr("Hide the points above the height z [m]:"),
                                             view_->clipAbove().value_or(2.0), -10000.0, 10000.0,
                                             2, &ok);
    ceiling->setChecked(ok);
    if (ok) view_->setClipAbove(z);
  });
  view->addAction(measurementsDock_->toggleViewAction());
}

void MeasureFeature::updateViewEntries() {
  for (auto [name, mode] : {std::pair{"colourPose", ColourMode::Pose},
                            std::pair{"colourPlane", ColourMode::Plane},
                            std::pair{"colourLabel", ColourMode::Label}}) {
    if (QAction* a = action(QString::fromLatin1(name))) a->setEnabled(view_->anyLayerHas(mode));
  }
}

Result<std::shared_ptr<const PointCloud>> MeasureFeature::visibleCloud() const {
  std::vector<const PointCloud*> visible;
  for (int id = 0; id < static_cast<int>(view_->layerCount()); ++id) {
    if (view_->layerVisible(id)) visible.push_back(view_->layerCloud(id));
  }
  if (visible.empty()) return Error::invalid("there is no visible point cloud to cut");
  if (visible.size() == 1) {
    return std::shared_ptr<const PointCloud>(visible.front(), [](const PointCloud*) {});
  }
  auto merged = std::make_shared<PointCloud>();
  merged->origin = visible.front()->origin;
  for (const PointCloud* c : visible) merged->append(*c);
  return std::shared_ptr<const PointCloud>(std::move(merged));
}

Status MeasureFeature::startSection(
    const QString& label,
    std::function<Result<measure::Section>(const PointCloud&, const Progress&)> cut) {
  if (runner_->busy()) return Error::invalid("a section is being cut already");
  auto cloud = visibleCloud();
  if (!cloud) return cloud.error();
  // The cloud is a view layer (or a merge of them): stopJobs() waits before layers go.
  runner_->start(label, [cloud = *cloud, cut = std::move(cut)](const Progress& progress) {
    return cut(*cloud, progress);
  });
  return {};
}

Status MeasureFeature::makeHorizontalSection(double z, double dz) {
  const measure::HorizontalSectionSettings settings{z, dz};
  return startSection(tr("Cutting at z = %1 ± %2 m").arg(z, 0, 'f', 2).arg(dz, 0, 'f', 2),
                      [settings](const PointCloud& cloud, const Progress& progress) {
                        return measure::horizontalSection(cloud, settings, progress);
                      });
}

Status MeasureFeature::makeVerticalSection(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                           double halfWidth) {
  measure::VerticalSectionSettings settings;
  settings.polyline = {from, to};
  settings.halfWidth = halfWidth;
  return startSection(tr("Cutting along the line"),
                      [settings](const PointCloud& cloud, const Progress& progress) {
                        return measure::verticalSection(cloud, settings, progress);
                      });
}

void MeasureFeature::stopJobs() { runner_->cancelAndWait(); }

void MeasureFeature::showSectionDialog() {
  SectionDialog dialog(window_);
  if (dialog.exec() != QDialog::Accepted) return;
  if (!dialog.vertical()) {
    report(makeHorizontalSection(dialog.z(), dialog.halfWidth()), tr("Horizontal section"));
    return;
  }
  pendingHalfWidth_ = dialog.halfWidth();
  tool_->setMode(MeasureTool::Mode::SectionLine);
  window_->statusBar()->showMessage(tr("Pick the two ends of the section line on the cloud"));
}

void MeasureFeature::report(const Status& status, const QString& title) {
  if (status) return;
  auto* box = new QMessageBox(QMessageBox::Warning, title,
                              QString::fromStdString(status.error().message), QMessageBox::Ok,
                              window_);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();  // not modal to the event loop: long jobs and tests go on
}

void MeasureFeature::exportCsvDialog() {
  const QString path = QFileDialog::getSaveFileName(window_, tr("Export measurements"),
                                                    QStringLiteral("measurements.csv"),
                                                    tr("CSV (*.csv)"));
  if (path.isEmpty()) return;
  const Status status = store_->exportCsv(path);
  report(status, tr("Export measurements"));
  if (status) emit exported(path, QStringLiteral("measurements-csv"));
}

void MeasureFeature::saveDialog() {
  const QString path = QFileDialog::getSaveFileName(window_, tr("Save measurements"),
                                                    QStringLiteral("measurements.json"),
                                                    tr("Measurements (*.json)"));
  if (!path.isEmpty()) report(store_->save(path), tr("Save measurements"));
}

void MeasureFeature::openDialog() {
  const QString path = QFileDialog::getOpenFileName(window_, tr("Open measurements"), QString(),
                                                    tr("Measurements (*.json)"));
  if (!path.isEmpty()) report(store_->load(path), tr("Open measurements"));
}

}  // namespace traverse::gui
