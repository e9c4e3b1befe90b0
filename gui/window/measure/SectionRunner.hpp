#pragma once
// Runs a section cut and its wall-line fit on a worker thread (a BackgroundJob) behind a
// QProgressDialog (object name "sectionProgress", shown after 300 ms) whose Cancel button
// cancels the engine job through Progress::cancelled(). One job at a time.
//
// Cancel is final: once the user cancelled, the job's result is discarded even when the
// worker had already finished, and cancelled() is emitted instead of finished().
// Threading: create and call on the UI thread; signals are emitted on the UI thread. The
// destructor cancels and waits, so the data a job reads must outlive the runner or the job
// must be waited for first (cancelAndWait()).
#include <QObject>
#include <QPointer>
#include <functional>
#include <memory>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "measure/Section.hpp"
#include "measure/WallLines.hpp"

class QProgressDialog;
class QWidget;

namespace traverse::gui {

class BackgroundJob;

struct SectionOutcome {
  std::shared_ptr<const measure::Section> section;
  std::vector<measure::WallLine> walls;
};

class SectionRunner : public QObject {
  Q_OBJECT

 public:
  // The job runs on the worker; it cuts (reporting to and checking `progress`).
  using Job = std::function<Result<measure::Section>(const Progress& progress)>;

  explicit SectionRunner(QWidget* dialogParent);
  ~SectionRunner() override;

  bool start(const QString& label, Job job);  // false while a job runs
  bool busy() const;
  void cancel();         // what the dialog's Cancel does
  void cancelAndWait();  // cancels and returns once the worker is done (no signal)
  QProgressDialog* dialog() const { return dialog_; }

 signals:
  void finished(const traverse::gui::SectionOutcome& outcome);
  void failed(const QString& message);  // one sentence; not on cancel
  void cancelled();

 private:
  void done(const Status& status);

  QPointer<QWidget> dialogParent_;
  QProgressDialog* dialog_ = nullptr;
  BackgroundJob* job_;
  std::shared_ptr<SectionOutcome> outcome_;  // the running job's
};

}  // namespace traverse::gui
