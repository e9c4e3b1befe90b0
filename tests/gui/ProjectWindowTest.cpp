// Projects and settings in the window end to end: a project is made from real files (the LAS
// sample, and a copy inside the project folder), a measurement and a view; it is saved,
// the window closed, the folder moved, and a fresh window reopens it with the same layers,
// measurement and view. Corrupt and newer project.json files are refused with one sentence
// and change nothing; unsaved changes are asked about; window settings survive a restart.
// Screenshots land in tests/gui/artifacts/ of the build folder.
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QDropEvent>
#include <QFile>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QTreeWidget>
#include <QUrl>
#include <memory>

#include "ImageChecks.hpp"
#include "WindowFixture.hpp"
#include "WindowTestMain.hpp"
#include "core/PointCloud.hpp"
#include "window/CloudLoader.hpp"
#include "window/CloudView.hpp"
#include "window/LayersDock.hpp"
#include "window/MainWindow.hpp"
#include "window/RecentFiles.hpp"
#include "window/Window.hpp"
#include "window/measure/MeasureFeature.hpp"
#include "window/measure/MeasurementStore.hpp"
#include "window/measure/MeasurementsDock.hpp"
#include "window/project/ProjectFeature.hpp"

namespace traverse::gui::test {
namespace {

QStringList layerTexts(const MainWindow& window) {
  QStringList texts;
  const QTreeWidget* tree = window.layers()->tree();
  for (int i = 0; i < tree->topLevelItemCount(); ++i) texts << tree->topLevelItem(i)->text(0);
  return texts;
}

// Clicks `button` of the next message box named `name` once it is shown (from a nested
// event loop such as QMessageBox::exec()).
void answerNextBox(const QString& name, QMessageBox::StandardButton button) {
  QTimer::singleShot(100, [name, button] {
    for (QWidget* w : QApplication::topLevelWidgets()) {
      auto* box = qobject_cast<QMessageBox*>(w);
      if (box != nullptr && box->objectName() == name && box->isVisible()) {
        box->button(button)->click();
        return;
      }
    }
  });
}

bool writeFile(const QString& path, const QByteArray& bytes) {
  QFile file(path);
  return file.open(QIODevice::WriteOnly) && file.write(bytes) == bytes.size();
}

}  // namespace

class ProjectWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase();
  void cleanup();
  void savedProjectReopensInAFreshWindow();
  void corruptOrNewerProjectIsOneSentenceAndLosesNothing();
  void unsavedChangesAreAskedAbout();
  void droppedProjectJsonOpensAndIsRecent();
  void settingsSurviveARestart();

 private:
  void newWindow();
  bool openAndWait(const QStringList& paths);
  bool openProjectAndWait(const QString& path);

  std::unique_ptr<MainWindow> window_;
  QTemporaryDir scratch_;
  QString folder_;  // the saved project (after the move)
};

void ProjectWindowTest::initTestCase() { QVERIFY(scratch_.isValid()); }

void ProjectWindowTest::cleanup() {
  for (QWidget* widget : QApplication::topLevelWidgets()) {
    if (qobject_cast<QMessageBox*>(widget) != nullptr) widget->close();
  }
}

void ProjectWindowTest::newWindow() {
  window_ = std::make_unique<MainWindow>();
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
}

bool ProjectWindowTest::openAndWait(const QStringList& paths) {
  return test::openAndWait(*window_, paths);
}

bool ProjectWindowTest::openProjectAndWait(const QString& path) {
  QSignalSpy opened(window_->project(), &ProjectFeature::opened);
  window_->openFiles({path});
  return opened.count() == 1 || opened.wait(60000);
}

void ProjectWindowTest::savedProjectReopensInAFreshWindow() {
  newWindow();
  window_->resize(1280, 800);
  ProjectFeature* project = window_->project();
  QCOMPARE(project->name(), QStringLiteral("Untitled"));
  QVERIFY(window_->windowTitle().startsWith(QStringLiteral("Untitled[*]")));
  QVERIFY(!window_->isWindowModified());
  // One file outside the project folder, one copied inside it (written relative).
  const QString made = scratch_.filePath(QStringLiteral("survey"));
  QVERIFY(QDir().mkpath(made + QStringLiteral("/data")));
  const QString inside = made + QStringLiteral("/data/copy.las");
  QVERIFY(QFile::copy(simpleLas(), inside));
  QVERIFY(openAndWait({simpleLas(), inside}));
  QCOMPARE(window_->view()->layerCount(), std::size_t{2});
  QVERIFY(window_->isWindowModified());  // files opened

  // A measurement between two of the cloud's points, renamed in the dock.
  const PointCloud* cloud = window_->view()->layerCloud(0);
  QVERIFY(cloud != nullptr && cloud->size() > 100);
  auto m = measure::makeMeasurement("Distance 1", measure::MeasurementKind::Distance,
                                    {cloud->world(0), cloud->world(cloud->size() / 2)});
  QVERIFY(m.ok());
  MeasureFeature* measure = window_->measure();
  measure->store()->add(*m);
  measure->measurementsDock()->table()->item(0, 0)->setText(QStringLiteral("Across the cloud"));
  QCOMPARE(measure->store()->list().at(0).name, std::string("Across the cloud"));
  const double value = measure->store()->list().at(0).value;
  QVERIFY(value > 0.1);

  // The view: intensity colours, 3 px points, eye-dome lighting, the top view.
  window_->findChild<QAction*>(QStringLiteral("colourIntensity"))->trigger();
  window_->findChild<QAction*>(QStringLiteral("pointSize3"))->trigger();
  window_->findChild<QAction*>(QStringLiteral("viewEdl"))->trigger();
  window_->view()->setViewDirection(ViewDirection::Top);
  QCOMPARE(window_->view()->colourMode(), ColourMode::Intensity);
  const QStringList layers = layerTexts(*window_);
  const std::size_t points = window_->view()->layerPointCount(0);
  const QImage before = window_->view()->grabImage();
  saveArtifact(window_->grab().toImage(), QStringLiteral("project_before_save"));

  const Status saved = project->saveTo(made);
  QVERIFY2(saved.ok(), saved.ok() ? "" : saved.error().message.c_str());
  QVERIFY(!window_->isWindowModified());
  QCOMPARE(project->name(), QStringLiteral("survey"));
  QVERIFY(window_->windowTitle().startsWith(QStringLiteral("survey[*]")));
  QCOMPARE(window_->recentFiles()->paths().front(), QDir::cleanPath(made));
  QVERIFY(window_->close());  // no unsaved changes: no question
  window_.reset();

  // The folder moves as a whole; a fresh window opens it.
  folder_ = scratch_.filePath(QStringLiteral("survey-moved"));
  QVERIFY(QDir().rename(made, folder_));
  newWindow();
  QVERIFY(openProjectAndWait(folder_));
  QCOMPARE(window_->project()->folder(), QDir::cleanPath(folder_));
  QCOMPARE(window_->view()->layerCount(), std::size_t{2});
  QCOMPARE(layerTexts(*window_), layers);
  QCOMPARE(window_->view()->layerPointCount(0), points);
  QCOMPARE(window_->view()->layerPointCount(1), points);
  const auto& list = window_->measure()->store()->list();
  QCOMPARE(list.size(), std::size_t{1});
  QCOMPARE(list.at(0).name, std::string("Across the cloud"));
  QCOMPARE(list.at(0).value, value);
  QCOMPARE(window_->measure()->measurementsDock()->table()->rowCount(), 1);
  QCOMPARE(window_->view()->colourMode(), ColourMode::Intensity);
  QVERIFY(window_->findChild<QAction*>(QStringLiteral("colourIntensity"))->isChecked());
  QCOMPARE(window_->view()->pointSize(), 3.0f);
  QVERIFY(window_->view()->eyeDomeLighting());
  QVERIFY(window_->findChild<QAction*>(QStringLiteral("viewEdl"))->isChecked());
  QVERIFY(!window_->isWindowModified());
  QVERIFY(window_->windowTitle().startsWith(QStringLiteral("survey[*]")));
  // Same camera, same colours: the same picture (the window size came back from settings).
  const QImage after = window_->view()->grabImage();
  QCOMPARE(after.size(), before.size());
  const double differing = differingFraction(before, after);
  qInfo("reopened view differs from the saved one on %.4f %% of its pixels", 100 * differing);
  QVERIFY(differing < 0.01);
  QVERIFY(nonBackgroundFraction(after, CloudView::backgroundColour()) > 0.02);
  saveArtifact(window_->grab().toImage(), QStringLiteral("project_reopened"));
}

void ProjectWindowTest::corruptOrNewerProjectIsOneSentenceAndLosesNothing() {
  QVERIFY(window_ != nullptr);
  const QStringList layers = layerTexts(*window_);
  const auto measurements = window_->measure()->store()->list().items();
  const QString bad = scratch_.filePath(QStringLiteral("broken"));
  QVERIFY(QDir().mkpath(bad));
  const QString newer = scratch_.filePath(QStringLiteral("newer"));
  QVERIFY(QDir().mkpath(newer));
  // A save cut short, and a file from a later version.
  const QByteArray cut =
      "{\"format\": \"traverse-project\", \"version\": 1, \"recordings\": [{\"pa";
  const QByteArray later = "{\"format\": \"traverse-project\", \"version\": 42}";
  QVERIFY(writeFile(bad + QStringLiteral("/project.json"), cut));
  QVERIFY(writeFile(newer + QStringLiteral("/project.json"), later));
  for (const auto& [folder, expected] :
       {std::pair{bad, QStringLiteral("is not valid JSON")},
        std::pair{newer, QStringLiteral("was written by a newer Traverse")}}) {
    QSignalSpy failed(window_->project(), &ProjectFeature::openFailed);
    window_->openFiles({folder});
    QCOMPARE(failed.count(), 1);
    const QString message = failed.front().front().toString();
    qInfo("%s", qPrintable(message));
    QVERIFY2(message.contains(expected), qPrintable(message));
    QVERIFY2(message.contains(folder + QStringLiteral("/project.json")), qPrintable(message));
    QVERIFY(!message.contains(QLatin1Char('\n')));
    QCOMPARE(message.count(QStringLiteral(". ")), 0);  // one sentence
    auto* box = window_->findChild<QMessageBox*>(QStringLiteral("projectMessage"));
    QVERIFY(box != nullptr && box->isVisible());
    QCOMPARE(box->text(), message);
    saveArtifact(window_->grab().toImage(), QStringLiteral("project_refused"));
    box->close();
    QTest::qWait(20);
    // Nothing lost: the open project, its layers and measurements are all still there.
    QCOMPARE(window_->project()->folder(), QDir::cleanPath(folder_));
    QCOMPARE(layerTexts(*window_), layers);
    QCOMPARE(window_->view()->layerCount(), std::size_t{2});
    QCOMPARE(window_->measure()->store()->list().items(), measurements);
    QVERIFY(!window_->isWindowModified());
  }
}

void ProjectWindowTest::unsavedChangesAreAskedAbout() {
  QVERIFY(window_ != nullptr);
  MeasurementStore* store = window_->measure()->store();
  auto m = measure::makeMeasurement("Sill", measure::MeasurementKind::HeightDifference,
                                    {{0, 0, 0}, {0, 0, 0.9}});
  store->add(*m);
  QVERIFY(window_->isWindowModified());
  // Cancel keeps the window, Discard closes it.
  answerNextBox(QStringLiteral("projectSavePrompt"), QMessageBox::Cancel);
  QVERIFY(!window_->close());
  QVERIFY(window_->isVisible());
  answerNextBox(QStringLiteral("projectSavePrompt"), QMessageBox::Cancel);
  window_->findChild<QAction*>(QStringLiteral("projectNew"))->trigger();
  QCOMPARE(store->list().size(), std::size_t{2});  // New was cancelled
  answerNextBox(QStringLiteral("projectSavePrompt"), QMessageBox::Discard);
  window_->findChild<QAction*>(QStringLiteral("projectNew"))->trigger();
  QCOMPARE(store->list().size(), std::size_t{0});
  QCOMPARE(window_->view()->layerCount(), std::size_t{0});
  QCOMPARE(window_->layers()->tree()->topLevelItemCount(), 0);
  QCOMPARE(window_->project()->name(), QStringLiteral("Untitled"));
  QVERIFY(!window_->isWindowModified());
  // Save answers by saving: the project on disk gets the change.
  QVERIFY(openProjectAndWait(folder_));
  store->add(*m);
  answerNextBox(QStringLiteral("projectSavePrompt"), QMessageBox::Save);
  QVERIFY(window_->close());
  window_.reset();
  newWindow();
  QVERIFY(openProjectAndWait(folder_));
  QCOMPARE(window_->measure()->store()->list().size(), std::size_t{2});
  QCOMPARE(window_->measure()->store()->list().at(1).name, std::string("Sill"));
}

void ProjectWindowTest::droppedProjectJsonOpensAndIsRecent() {
  window_ = nullptr;
  newWindow();
  QMimeData mime;
  mime.setUrls({QUrl::fromLocalFile(folder_ + QStringLiteral("/project.json"))});
  QDragEnterEvent enter(QPoint(600, 400), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(window_.get(), &enter);
  QVERIFY(enter.isAccepted());
  QSignalSpy opened(window_->project(), &ProjectFeature::opened);
  QDropEvent drop(QPointF(600, 400), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(window_.get(), &drop);
  QVERIFY(opened.wait(60000));
  QCOMPARE(window_->project()->folder(), QDir::cleanPath(folder_));
  QCOMPARE(window_->view()->layerCount(), std::size_t{2});
  // A project folder is dropped too, and it heads File > Open Recent.
  QMimeData folderMime;
  folderMime.setUrls({QUrl::fromLocalFile(folder_)});
  QDragEnterEvent enterFolder(QPoint(600, 400), Qt::CopyAction, &folderMime, Qt::LeftButton,
                              Qt::NoModifier);
  QApplication::sendEvent(window_.get(), &enterFolder);
  QVERIFY(enterFolder.isAccepted());
  QCOMPARE(window_->recentFiles()->paths().front(), QDir::cleanPath(folder_));
  const QList<QAction*> recent = window_->recentFiles()->menu()->actions();
  QCOMPARE(recent.front()->data().toString(), QDir::cleanPath(folder_));
}

void ProjectWindowTest::settingsSurviveARestart() {
  QVERIFY(window_ != nullptr);
  window_->project()->newProject();
  window_->resize(1100, 700);
  window_->layers()->hide();
  window_->findChild<QAction*>(QStringLiteral("colourHeight"))->trigger();
  window_->findChild<QAction*>(QStringLiteral("pointSize4"))->trigger();
  window_->view()->setLodThreshold(123456);
  QTest::qWait(50);
  QVERIFY(window_->close());
  window_.reset();
  newWindow();
  QCOMPARE(window_->size(), QSize(1100, 700));
  QVERIFY(!window_->layers()->isVisible());
  QCOMPARE(window_->view()->pointSize(), 4.0f);
  QVERIFY(window_->findChild<QAction*>(QStringLiteral("pointSize4"))->isChecked());
  QCOMPARE(window_->view()->colourMode(), ColourMode::Height);
  QVERIFY(window_->view()->eyeDomeLighting());  // left on by the first test's project
  QCOMPARE(window_->view()->lodThreshold(), std::size_t{123456});
  // The content docks do not come back empty.
  auto* section = window_->findChild<QDockWidget*>(QStringLiteral("SectionDock"));
  QVERIFY(section != nullptr && !section->isVisible());
  window_->layers()->show();
  saveArtifact(window_->grab().toImage(), QStringLiteral("project_settings_restored"));
  window_.reset();
}

}  // namespace traverse::gui::test

TRAVERSE_WINDOW_TEST_MAIN(traverse::gui::test::ProjectWindowTest)

#include "ProjectWindowTest.moc"
