#pragma once
// Runs slam::runSlam on a worker thread (QtConcurrent) and bridges the engine's Progress to
// the UI thread: fraction, stage text, elapsed and estimated remaining time, and cancel.
// One run at a time. Threading: create and call on the UI thread; every signal is emitted on
// the UI thread.
#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <memory>
#include <optional>

#include "core/Progress.hpp"
#include "slam/Slam.hpp"

namespace traverse::gui {

class SlamRunner : public QObject {
  Q_OBJECT

 public:
  explicit SlamRunner(QObject* parent = nullptr);
  ~SlamRunner() override;  // cancels and waits for a running job

  // Starts the run writing into `outDir`; false (and nothing starts) when one runs already.
  bool start(const slam::SlamConfig& config, const QString& outDir);
  void cancel();
  bool busy() const { return busy_; }

  double fraction() const { return fraction_; }
  QString stage() const { return stage_; }
  qint64 elapsedMs() const;
  // Linear extrapolation of the elapsed time by the fraction done; none before 2 %.
  std::optional<qint64> remainingMs() const;
  QString outDir() const { return outDir_; }

 signals:
  void progressed(double fraction, const QString& stage);
  void succeeded(const QString& outDir, const traverse::slam::SlamReport& report);
  void failed(const QString& message);  // the engine's one sentence
  void cancelled();

 private:
  using Outcome = std::shared_ptr<Result<slam::SlamResult>>;
  void finish();
  void onProgress(double fraction, const QString& stage);

  QFutureWatcher<Outcome> watcher_;
  Progress progress_;
  QElapsedTimer clock_;
  QString outDir_;
  QString stage_;
  double fraction_ = 0.0;
  bool busy_ = false;
};

}  // namespace traverse::gui
