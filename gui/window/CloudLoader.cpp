#include "CloudLoader.hpp"

#include <QFileInfo>
#include <QMessageBox>
#include <QProgressDialog>
#include <QtConcurrent/QtConcurrentRun>
#include <mutex>
#include <utility>

#include "io/FileKind.hpp"
#include "io/cloud/CloudFile.hpp"
#include "io/recording/RecordingClouds.hpp"
#include "octree/EptReader.hpp"

namespace traverse::gui {
namespace {

constexpr int kSteps = 1000;

Result<LoadedFile> loadBag(const QString& path, std::size_t maxClouds, const Progress& progress) {
  // Ask for one more than the limit to learn whether the bag holds more. ROS 1 bags keep their
  // own reader; ROS 2 bags, MCAP and pcap go through the recording reader.
  const bool ros1 = QFileInfo(path).suffix().compare(QLatin1String("bag"), Qt::CaseInsensitive) == 0;
  const std::size_t limit = maxClouds == 0 ? 0 : maxClouds + 1;
  auto clouds = ros1 ? readBagClouds(path.toStdString(), {}, limit, progress)
                     : readRecordingClouds(path.toStdString(), limit, progress);
  if (!clouds.ok()) return clouds.error();
  LoadedFile file;
  file.path = path;
  file.kind = LoadedFile::Kind::Bag;
  file.clouds = std::move(clouds).value();
  if (maxClouds != 0 && file.clouds.size() > maxClouds) {
    file.clouds.resize(maxClouds);
    file.moreInFile = true;
  }
  if (file.clouds.empty()) {
    return Error::format(QFileInfo(path).fileName().toStdString() +
                         " holds no sensor_msgs/PointCloud2 or VelodyneScan messages");
  }
  return file;
}

Result<LoadedFile> loadCloud(const QString& path, const Progress& progress) {
  auto cloud = readCloudFile(path.toStdString(), progress);
  if (!cloud.ok()) return cloud.error();
  LoadedFile file;
  file.path = path;
  file.clouds.push_back(StampedCloud{{}, {}, 0.0, std::move(cloud).value()});
  return file;
}

Result<LoadedFile> loadEpt(const QString& path, const Progress& progress) {
  auto reader = octree::EptReader::open(path.toStdString(), progress);
  if (!reader.ok()) return reader.error();
  LoadedFile file;
  file.path = path;
  file.octree = std::make_shared<const octree::EptReader>(std::move(reader).value());
  return file;
}

}  // namespace

// Warnings arrive on the worker thread; the UI thread takes them when the job ends.
struct CloudLoader::SharedWarnings {
  std::mutex mutex;
  QStringList list;
  void add(const std::string& message) {
    std::lock_guard<std::mutex> lock(mutex);
    list << QString::fromStdString(message);
  }
  QStringList take() {
    std::lock_guard<std::mutex> lock(mutex);
    return std::exchange(list, {});
  }
};

CloudLoader::CloudLoader(QWidget* dialogParent) : dialogParent_(dialogParent) {
  connect(&watcher_, &QFutureWatcher<Outcome>::finished, this, &CloudLoader::finishCurrent);
}

CloudLoader::~CloudLoader() {
  queue_.clear();
  progress_.cancel();
  watcher_.waitForFinished();
}

QString CloudLoader::fileDialogFilter() {
  return tr("Point clouds and recordings (*.ply *.pcd *.las *.laz *.xyz *.csv *.txt *.bag *.mcap "
            "*.db3 *.pcap metadata.yaml ept.json);;All files (*)");
}

bool CloudLoader::isBag(const QString& path) {
  const QFileInfo info(path);
  if (info.fileName() == QLatin1String("metadata.yaml")) return true;  // a ROS 2 bag folder
  for (const char* suffix : {"bag", "mcap", "db3", "pcap"}) {
    if (info.suffix().compare(QLatin1String(suffix), Qt::CaseInsensitive) == 0) return true;
  }
  return false;
}

bool CloudLoader::isEpt(const QString& path) {
  return detectFileKind(path.toStdString()) == FileKind::Ept;
}

Result<LoadedFile> CloudLoader::load(const QString& path, std::size_t maxBagClouds,
                                     const Progress& progress) {
  try {
    if (isEpt(path)) return loadEpt(path, progress);
    return isBag(path) ? loadBag(path, maxBagClouds, progress) : loadCloud(path, progress);
  } catch (const std::exception& e) {  // the engine's contract says never; stay up anyway
    return Error::invalid(QFileInfo(path).fileName().toStdString() + ": " + e.what());
  }
}

void CloudLoader::open(const QStringList& paths) {
  queue_ += paths;
  if (!busy()) startNext();
}

bool CloudLoader::busy() const { return !current_.isEmpty(); }

void CloudLoader::startNext() {
  if (queue_.isEmpty()) {
    emit idle();
    return;
  }
  current_ = queue_.takeFirst();
  if (dialog_ == nullptr) {
    dialog_ = new QProgressDialog(dialogParent_);
    dialog_->setWindowTitle(tr("Opening"));
    dialog_->setRange(0, kSteps);
    dialog_->setMinimumDuration(400);
    dialog_->setAutoReset(false);
    connect(dialog_, &QProgressDialog::canceled, this, [this] { progress_.cancel(); });
  }
  dialog_->reset();
  dialog_->setLabelText(tr("Reading %1").arg(QFileInfo(current_).fileName()));
  dialog_->setValue(0);
  QPointer<QProgressDialog> dialog = dialog_;
  auto warnings = std::make_shared<SharedWarnings>();
  warnings_ = warnings;
  progress_ = Progress([dialog](double fraction, const std::string& stage) {
    const int value = static_cast<int>(fraction * kSteps);
    const QString label = QString::fromStdString(stage);
    QMetaObject::invokeMethod(dialog, [dialog, value, label] {
      if (dialog == nullptr || dialog->wasCanceled()) return;
      dialog->setValue(std::min(value, kSteps - 1));
      if (!label.isEmpty()) dialog->setLabelText(label);
    }, Qt::QueuedConnection);
  }, [warnings](const std::string& message) { warnings->add(message); });
  const QString path = current_;
  const std::size_t maxClouds = maxBagClouds_;
  const Progress progress = progress_;
  watcher_.setFuture(QtConcurrent::run([path, maxClouds, progress] {
    return std::make_shared<Result<LoadedFile>>(load(path, maxClouds, progress));
  }));
}

void CloudLoader::finishCurrent() {
  const Outcome outcome = watcher_.result();
  const QString path = std::exchange(current_, QString());
  if (dialog_ != nullptr) dialog_->reset();
  // A Cancel the reader did not see in time (it checks only now and then) still wins: the
  // user asked for nothing to be opened.
  const bool cancel = progress_.cancelled() ||
                      (!outcome->ok() && outcome->error().kind == ErrorKind::Cancelled);
  if (cancel) {
    queue_.clear();  // Cancel stops the whole batch
    emit cancelled(path);
  } else if (outcome->ok()) {
    outcome->value().warnings = warnings_->take();
    emit loaded(outcome->value());
  } else {
    const QString message = QString::fromStdString(outcome->error().message);
    showError(message);
    emit failed(path, message);
  }
  startNext();
}

void CloudLoader::showError(const QString& message) {
  auto* box = new QMessageBox(QMessageBox::Warning, tr("Could not open the file"), message,
                              QMessageBox::Ok, dialogParent_);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

}  // namespace traverse::gui
