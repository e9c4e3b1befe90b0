#pragma once
// Reads a SLAM result folder (readSlamResult) off the UI thread behind a QProgressDialog
// whose Cancel cancels the read. One folder at a time; open() while busy is refused (false).
// A failure shows a non-blocking QMessageBox with the one-sentence message and emits failed().
// Threading: create and call on the UI thread; signals are emitted on the UI thread.
#include <QFutureWatcher>
#include <QObject>
#include <QPointer>
#include <memory>

#include "SlamResult.hpp"

class QProgressDialog;
class QWidget;

namespace traverse::gui {

class SlamResultLoader : public QObject {
  Q_OBJECT

 public:
  explicit SlamResultLoader(QWidget* dialogParent);
  ~SlamResultLoader() override;  // cancels and waits for a running read

  bool open(const QString& path);
  bool busy() const { return !current_.isEmpty(); }

 signals:
  void loaded(std::shared_ptr<const traverse::gui::SlamResultData> result);
  void failed(const QString& path, const QString& message);
  void cancelled(const QString& path);

 private:
  using Outcome = std::shared_ptr<Result<SlamResultData>>;
  void finish();

  QPointer<QWidget> dialogParent_;
  QProgressDialog* dialog_ = nullptr;
  QFutureWatcher<Outcome> watcher_;
  QString current_;
  Progress progress_;
};

}  // namespace traverse::gui
