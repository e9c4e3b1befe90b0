#include "SlamRunner.hpp"

#include <QPointer>
#include <QtConcurrent/QtConcurrentRun>
#include <exception>

namespace traverse::gui {

SlamRunner::SlamRunner(QObject* parent) : QObject(parent) {
  connect(&watcher_, &QFutureWatcher<Outcome>::finished, this, &SlamRunner::finish);
}

SlamRunner::~SlamRunner() {
  progress_.cancel();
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
  progress_ = Progress([self](double fraction, const std::string& stage) {
    const QString text = QString::fromStdString(stage);
    QMetaObject::invokeMethod(self, [self, fraction, text] {
      if (self != nullptr) self->onProgress(fraction, text);
    }, Qt::QueuedConnection);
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
  if (busy_) progress_.cancel();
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
