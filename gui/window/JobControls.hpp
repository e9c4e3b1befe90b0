#pragma once
// The run row of a tool dock: a start button, a progress bar and Cancel for one
// BackgroundJob, and a status line under them (what ran, or a one-sentence error). While the
// job runs the start button is disabled and Cancel enabled; the bar follows progressed().
// Threading: UI thread only.
#include <QWidget>

class QLabel;
class QProgressBar;
class QPushButton;

namespace traverse::gui {

class BackgroundJob;

class JobControls : public QWidget {
  Q_OBJECT

 public:
  JobControls(const QString& startText, BackgroundJob* job, QWidget* parent);

  QPushButton* startButton() const { return start_; }
  QPushButton* cancelButton() const { return cancel_; }
  QProgressBar* progressBar() const { return bar_; }
  QLabel* statusLabel() const { return status_; }
  void setStatus(const QString& text);
  void setRunning(bool running);  // what start() and finished() switch; the owner calls it

 signals:
  void startClicked();

 private:
  QPushButton* start_;
  QPushButton* cancel_;
  QProgressBar* bar_;
  QLabel* status_;
};

}  // namespace traverse::gui
