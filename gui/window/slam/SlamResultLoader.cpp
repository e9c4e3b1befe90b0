#include "SlamResultLoader.hpp"

#include <QFileInfo>
#include <QMessageBox>
#include <QProgressDialog>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>

namespace traverse::gui {
namespace {
constexpr int kSteps = 1000;
}

SlamResultLoader::SlamResultLoader(QWidget* dialogParent) : dialogParent_(dialogParent) {
  connect(&watcher_, &QFutureWatcher<Outcome>::finished, this, &SlamResultLoader::finish);
}

SlamResultLoader::~SlamResultLoader() {
  progress_.cancel();
  watcher_.waitForFinished();
}

bool SlamResultLoader::open(const QString& path) {
  if (busy()) return false;
  current_ = path;
  if (dialog_ == nullptr) {
    dialog_ = new QProgressDialog(dialogParent_);
    dialog_->setWindowTitle(tr("Opening SLAM result"));
    dialog_->setRange(0, kSteps);
    dialog_->setMinimumDuration(400);
    dialog_->setAutoReset(false);
    connect(dialog_, &QProgressDialog::canceled, this, [this] { progress_.cancel(); });
  }
  dialog_->reset();
  dialog_->setLabelText(tr("Reading %1").arg(QFileInfo(slamResultFolder(path)).fileName()));
  dialog_->setValue(0);
  QPointer<QProgressDialog> dialog = dialog_;
  progress_ = Progress([dialog](double fraction, const std::string&) {
    const int value = std::min(static_cast<int>(fraction * kSteps), kSteps - 1);
    QMetaObject::invokeMethod(dialog, [dialog, value] {
      if (dialog != nullptr && !dialog->wasCanceled()) dialog->setValue(value);
    }, Qt::QueuedConnection);
  });
  const Progress progress = progress_;
  watcher_.setFuture(QtConcurrent::run([path, progress] {
    return std::make_shared<Result<SlamResultData>>(readSlamResult(path, progress));
  }));
  return true;
}

void SlamResultLoader::finish() {
  const Outcome outcome = watcher_.result();
  const QString path = std::exchange(current_, QString());
  if (dialog_ != nullptr) dialog_->reset();
  if (progress_.cancelled() ||
      (!outcome->ok() && outcome->error().kind == ErrorKind::Cancelled)) {
    emit cancelled(path);
  } else if (outcome->ok()) {
    emit loaded(std::make_shared<const SlamResultData>(std::move(outcome->value())));
  } else {
    const QString message = QString::fromStdString(outcome->error().message);
    auto* box = new QMessageBox(QMessageBox::Warning, tr("Could not open the SLAM result"),
                                message, QMessageBox::Ok, dialogParent_);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
    emit failed(path, message);
  }
}

}  // namespace traverse::gui
