#pragma once
// Runs slam::runSlam on a worker thread (QtConcurrent) and bridges the engine's Progress to
// the UI thread: fraction, stage text, elapsed and estimated remaining time, pause and
// cancel. One run at a time. Threading: create and call on the UI thread; every signal is
// emitted on the UI thread.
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
  void cancel();  // also ends a pause
  bool busy() const { return busy_; }

  // Holds the current or next run at its first progress report of at least `fraction`
  // (0: the next report): the job's threads wait there, the UI stays live and the elapsed
  // time goes on, until resume() or cancel(). paused() is emitted once the job waits.
  void pauseAt(double fraction);
  void pause() { pauseAt(0.0); }
  void resume();
  bool isPaused() const;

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
  void paused(double fraction);

 private:
  using Outcome = std::shared_ptr<Result<slam::SlamResult>>;
  struct Hold;
  void finish();
  void onProgress(double fraction, const QString& stage);

  std::shared_ptr<Hold> hold_;  // shared with the job's progress callback
  QFutureWatcher<Outcome> watcher_;
  Progress progress_;
  QElapsedTimer clock_;
  QString outDir_;
  QString stage_;
  double fraction_ = 0.0;
  bool busy_ = false;
};

}  // namespace traverse::gui
