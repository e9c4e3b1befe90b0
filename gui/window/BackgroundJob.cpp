#include "BackgroundJob.hpp"

#include <QPointer>
#include <QtConcurrent>
#include <exception>

namespace traverse::gui {

BackgroundJob::BackgroundJob(QObject* parent) : QObject(parent) {
  connect(&watcher_, &QFutureWatcher<Outcome>::finished, this, &BackgroundJob::done);
}

BackgroundJob::~BackgroundJob() {
  progress_.cancel();
  watcher_.waitForFinished();
}

bool BackgroundJob::start(Work work) {
  if (running_) return false;
  running_ = true;
  userCancelled_ = false;
  silent_ = false;
  QPointer<BackgroundJob> self = this;
  // Reports come from the worker: queue them to this object's (the UI) thread.
  progress_ = Progress([self](double fraction, const std::string& stage) {
    const QString text = QString::fromStdString(stage);
    QMetaObject::invokeMethod(
        self,
        [self, fraction, text] {
          if (self != nullptr && self->running_ && !self->userCancelled_) {
            emit self->progressed(fraction, text);
          }
        },
        Qt::QueuedConnection);
  });
  const Progress progress = progress_;
  watcher_.setFuture(QtConcurrent::run([work = std::move(work), progress] {
    try {
      return std::make_shared<Status>(work(progress));
    } catch (const std::exception& e) {
      return std::make_shared<Status>(Error::invalid(std::string("the job failed: ") + e.what()));
    }
  }));
  return true;
}

void BackgroundJob::cancel() {
  if (!running_) return;
  userCancelled_ = true;
  progress_.cancel();
}

void BackgroundJob::cancelAndWait() {
  if (!running_) return;
  silent_ = true;
  cancel();
  watcher_.waitForFinished();
  done();
}

void BackgroundJob::done() {
  if (!running_) return;  // cancelAndWait() finished it already
  running_ = false;
  const Outcome outcome = watcher_.result();
  if (silent_) return;
  if (userCancelled_) {
    emit finished(Error::cancelled());
  } else {
    emit finished(*outcome);
  }
}

}  // namespace traverse::gui
