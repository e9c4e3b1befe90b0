#include "SlamRunner.hpp"

#include <QPointer>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>

namespace traverse::gui {

// Where the job is held: the progress callback waits while the fraction it reports is at
// least `at` (infinity: no hold).
struct SlamRunner::Hold {
  std::mutex mutex;
  std::condition_variable released;
  double at = std::numeric_limits<double>::infinity();
  bool waiting = false;

  // Called on the job's thread; returns once the hold is off. `onHeld` runs once, locked.
  template <class F>
  void wait(double fraction, F onHeld) {
    std::unique_lock<std::mutex> lock(mutex);
    if (fraction < at) return;
    waiting = true;
    onHeld();
    released.wait(lock, [&] { return fraction < at; });
    waiting = false;
  }
  void set(double fraction) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      at = fraction;
    }
    released.notify_all();
  }
};

SlamRunner::SlamRunner(QObject* parent) : QObject(parent), hold_(std::make_shared<Hold>()) {
  connect(&watcher_, &QFutureWatcher<Outcome>::finished, this, &SlamRunner::finish);
}

SlamRunner::~SlamRunner() {
  progress_.cancel();
  resume();
  watcher_.waitForFinished();
}

bool SlamRunner::start(const slam::SlamConfig& config, const QString& outDir) {
  if (busy_) return false;
  busy_ = true;
  outDir_ = outDir;
  fraction_ = 0.0;
  stage_ = tr("starting");
  clock_.start();
  QPointer<SlamRunner> self(this);
  const std::shared_ptr<Hold> hold = hold_;
  progress_ = Progress([self, hold](double fraction, const std::string& stage) {
    const QString text = QString::fromStdString(stage);
    QMetaObject::invokeMethod(self, [self, fraction, text] {
      if (self != nullptr) self->onProgress(fraction, text);
    }, Qt::QueuedConnection);
    hold->wait(fraction, [self, fraction] {
      QMetaObject::invokeMethod(self, [self, fraction] {
        if (self != nullptr) emit self->paused(fraction);
      }, Qt::QueuedConnection);
    });
  });
  const Progress progress = progress_;
  const std::string dir = outDir.toStdString();
  watcher_.setFuture(QtConcurrent::run([config, dir, progress]() -> Outcome {
    try {
      return std::make_shared<Result<slam::SlamResult>>(slam::runSlam(config, dir, progress));
    } catch (const std::exception& e) {  // the engine's contract says never; stay up anyway
      return std::make_shared<Result<slam::SlamResult>>(
          Error::invalid(std::string("SLAM stopped unexpectedly: ") + e.what()));
    }
  }));
  emit progressed(0.0, stage_);
  return true;
}

void SlamRunner::cancel() {
  if (!busy_) return;
  progress_.cancel();
  resume();  // a held job must get to its next cancel check
}

void SlamRunner::pauseAt(double fraction) { hold_->set(std::max(fraction, 0.0)); }

void SlamRunner::resume() { hold_->set(std::numeric_limits<double>::infinity()); }

bool SlamRunner::isPaused() const {
  const std::lock_guard<std::mutex> lock(hold_->mutex);
  return hold_->waiting;
}

void SlamRunner::onProgress(double fraction, const QString& stage) {
  if (!busy_) return;
  fraction_ = std::max(fraction_, fraction);  // the bar never runs backwards
  if (!stage.isEmpty()) stage_ = stage;
  emit progressed(fraction_, stage_);
}

qint64 SlamRunner::elapsedMs() const { return clock_.isValid() ? clock_.elapsed() : 0; }

std::optional<qint64> SlamRunner::remainingMs() const {
  if (!busy_ || fraction_ < 0.02) return std::nullopt;
  return static_cast<qint64>(static_cast<double>(elapsedMs()) * (1.0 - fraction_) / fraction_);
}

void SlamRunner::finish() {
  const Outcome outcome = watcher_.result();
  busy_ = false;
  resume();  // a hold the run never reached does not carry over to the next one
  if (progress_.cancelled() ||
      (!outcome->ok() && outcome->error().kind == ErrorKind::Cancelled)) {
    emit cancelled();
  } else if (outcome->ok()) {
    fraction_ = 1.0;
    emit succeeded(outDir_, outcome->value().report);
  } else {
    emit failed(QString::fromStdString(outcome->error().message));
  }
}

}  // namespace traverse::gui
