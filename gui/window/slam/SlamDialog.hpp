#pragma once
// The SLAM Post-process dialog, with the fields of seed 000 Figure 4:
//   Process Name; BackPack File (the bag's summary) with "Load file from Backpack";
//   Rig File with "Choose Rig…" (not in the figure: rover-2d's extrinsics, docs/rig.md);
//   Seconds from Init with "Add Interval" ("FROM:TO" seconds from the recording start, or
//   "FROM" for FROM to the end); List Intervals (select and Remove); Skip First Interval;
//   Time Fixed Interval with USE; Automatic Lost Detection; Process.
// Process fills a slam::SlamConfig (its validate() error is shown inline, in one sentence)
// and runs it with SlamRunner into <bag folder>/<bag name>_<process name>/; the dialog shows
// a progress bar with the stage, elapsed and remaining time and Cancel, then the run report
// or the error. Closing the dialog cancels a running job. Threading: UI thread only.
#include <QDialog>
#include <QFutureWatcher>
#include <memory>
#include <vector>

#include "core/Result.hpp"
#include "slam/SlamConfig.hpp"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QTextBrowser;
class QTimer;

namespace traverse::slam {
struct SlamReport;
}

namespace traverse::gui {

class SlamRunner;

class SlamDialog : public QDialog {
  Q_OBJECT

 public:
  explicit SlamDialog(QWidget* parent = nullptr);
  ~SlamDialog() override;

  // What "Load file from Backpack" does after its file chooser: reads the bag's summary off
  // the UI thread; bagLoaded() tells the outcome.
  void setBagFile(const QString& path);
  QString bagFile() const { return bagPath_; }
  double bagDuration() const { return bagDuration_; }  // [s], 0 until a bag is loaded

  // Adds the interval typed in "Seconds from Init"; false (and the error shown) if bad.
  bool addInterval();
  const std::vector<slam::SlamInterval>& intervals() const { return intervals_; }

  Result<slam::SlamConfig> config() const;  // the fields as a validated configuration
  QString outputFolder() const;             // where Process writes
  SlamRunner* runner() const { return runner_; }
  QString errorText() const;
  QString reportText() const;  // the run report as plain text

  void process();  // what the Process button does

 signals:
  void bagLoaded(bool ok);
  void resultReady(const QString& outDir);  // a run finished and wrote its outputs

 protected:
  void reject() override;

 private:
  struct BagSummary;
  using SummaryOutcome = std::shared_ptr<Result<BagSummary>>;
  void buildForm();
  void buildProgress();
  void chooseBag();
  void chooseRig();
  void onSummary();
  void removeIntervals();
  void showIntervals();
  void setRunning(bool running);
  void updateTimes();
  void onSucceeded(const QString& outDir, const slam::SlamReport& report);
  void showError(const QString& message);

  QLineEdit* processName_;
  QPlainTextEdit* bagSummary_;
  QPushButton* loadBag_;
  QLineEdit* rigFile_;
  QPushButton* chooseRig_;
  QLineEdit* seconds_;
  QPushButton* addInterval_;
  QListWidget* intervalList_;
  QPushButton* removeInterval_;
  QCheckBox* skipFirst_;
  QDoubleSpinBox* fixedInterval_;
  QCheckBox* useFixed_;
  QCheckBox* lossDetection_;
  QPushButton* processButton_;
  QLabel* error_;
  QProgressBar* bar_;
  QLabel* stage_;
  QLabel* times_;
  QPushButton* cancel_;
  QTextBrowser* report_;
  QTimer* ticker_;
  SlamRunner* runner_;
  QFutureWatcher<SummaryOutcome> summaryWatcher_;
  QString bagPath_;
  double bagDuration_ = 0.0;
  std::vector<slam::SlamInterval> intervals_;
};

}  // namespace traverse::gui
