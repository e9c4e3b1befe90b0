#pragma once
// One engine job at a time on a worker thread (QtConcurrent), with progress and cancel: the
// shape the Tools dialogs and docks share (FilterDialog, PlanesDock, CompareDock).
//
//   job->start([input, out](const Progress& p) -> Status { ...; *out = ...; return {}; });
//   connect(job, &BackgroundJob::finished, ...);  // read *out there
//
// The work reports to and checks the Progress it is given and leaves its result in whatever
// it captured (shared, so it outlives a cancelled dialog). Reports reach the UI thread as
// progressed(). Cancel is final: once cancel() was called, finished() carries
// Error::cancelled() even when the work had completed. An exception out of the work (the
// engine's contract says never) becomes an Error::invalid with its message.
// Threading: create and call on the UI thread; signals are emitted on the UI thread. The
// destructor cancels and waits for the worker, so the data the work reads must outlive the
// job object, or be shared with the work (as FilterDialog does).
#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <functional>
#include <memory>

#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::gui {

class BackgroundJob : public QObject {
  Q_OBJECT

 public:
  using Work = std::function<Status(const Progress& progress)>;

  explicit BackgroundJob(QObject* parent = nullptr);
  ~BackgroundJob() override;

  bool start(Work work);  // false while a job runs
  bool busy() const { return running_; }
  void cancel();         // the job's Cancel button
  void cancelAndWait();  // cancels and returns once the worker is done (no signal)

 signals:
  void progressed(double fraction, const QString& stage);  // fraction 0..1
  // The job ended: success, Error::cancelled(), or a one-sentence error.
  void finished(const traverse::Status& status);

 private:
  using Outcome = std::shared_ptr<Status>;
  void done();

  QFutureWatcher<Outcome> watcher_;
  Progress progress_;
  bool running_ = false;
  bool userCancelled_ = false;
  bool silent_ = false;
};

}  // namespace traverse::gui
