#include "SectionRunner.hpp"

#include <QProgressDialog>
#include <QtConcurrent>
#include <algorithm>

namespace traverse::gui {
namespace {

constexpr int kSteps = 1000;

Result<SectionOutcome> runJob(const SectionRunner::Job& job, const Progress& progress) {
  try {
    auto section = job(progress.child(0.0, 0.7));
    if (!section) return section.error();
    if (progress.cancelled()) return Error::cancelled();
    if (section->size() == 0) {
      return Error::invalid("the section holds no points: try another height or line");
    }
    progress.report(0.7, "fitting wall lines");
    auto walls = measure::extractWallLines(section->points);
    if (!walls) return walls.error();
    if (progress.cancelled()) return Error::cancelled();
    progress.report(1.0, "done");
    return SectionOutcome{std::make_shared<const measure::Section>(std::move(*section)),
                          std::move(*walls)};
  } catch (const std::exception& e) {  // the engine's contract says never; stay up anyway
    return Error::invalid(std::string("the section failed: ") + e.what());
  }
}

}  // namespace

SectionRunner::SectionRunner(QWidget* dialogParent) : dialogParent_(dialogParent) {
  connect(&watcher_, &QFutureWatcher<Outcome>::finished, this, &SectionRunner::done);
}

SectionRunner::~SectionRunner() {
  progress_.cancel();
  watcher_.waitForFinished();
}

bool SectionRunner::start(const QString& label, Job job) {
  if (running_) return false;
  if (dialog_ == nullptr) {
    dialog_ = new QProgressDialog(dialogParent_);
    dialog_->setObjectName(QStringLiteral("sectionProgress"));
    dialog_->setWindowTitle(tr("Section"));
    dialog_->setRange(0, kSteps);
    dialog_->setMinimumDuration(300);
    dialog_->setAutoReset(false);
    dialog_->setAutoClose(false);
    connect(dialog_, &QProgressDialog::canceled, this, &SectionRunner::cancel);
  }
  dialog_->reset();
  dialog_->setLabelText(label);
  dialog_->setValue(0);
  running_ = true;
  userCancelled_ = false;
  silent_ = false;
  QPointer<QProgressDialog> dialog = dialog_;
  progress_ = Progress([dialog](double fraction, const std::string& stage) {
    const int value = std::min(static_cast<int>(fraction * kSteps), kSteps - 1);
    const QString text = QString::fromStdString(stage);
    QMetaObject::invokeMethod(dialog, [dialog, value, text] {
      if (dialog == nullptr || dialog->wasCanceled()) return;
      dialog->setValue(value);
      if (!text.isEmpty() && text != QLatin1String("section")) dialog->setLabelText(text);
    }, Qt::QueuedConnection);
  });
  const Progress progress = progress_;
  watcher_.setFuture(QtConcurrent::run([job = std::move(job), progress] {
    return std::make_shared<Result<SectionOutcome>>(runJob(job, progress));
  }));
  return true;
}

void SectionRunner::cancel() {
  if (!running_) return;
  userCancelled_ = true;
  progress_.cancel();
}

void SectionRunner::cancelAndWait() {
  if (!running_) return;
  silent_ = true;
  cancel();
  watcher_.waitForFinished();
  done();
}

void SectionRunner::done() {
  if (!running_) return;  // cancelAndWait() finished it already
  running_ = false;
  dialog_->reset();
  dialog_->hide();
  const Outcome outcome = watcher_.result();
  if (silent_) return;
  if (userCancelled_ || (!outcome->ok() && outcome->error().kind == ErrorKind::Cancelled)) {
    emit cancelled();
  } else if (!outcome->ok()) {
    emit failed(QString::fromStdString(outcome->error().message));
  } else {
    emit finished(outcome->value());
  }
}

}  // namespace traverse::gui
