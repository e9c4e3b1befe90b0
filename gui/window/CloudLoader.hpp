#pragma once
// Reads point-cloud files and bags off the UI thread, one file at a time, behind a
// QProgressDialog whose Cancel button cancels the engine job. A failure is shown in a
// (non-blocking) QMessageBox with the engine's one-sentence message and reported by failed().
//
// The kind of file comes from its extension: ".bag" is read with readBagClouds (at most
// maxBagClouds() clouds), an EPT folder (or its ept.json) is opened with octree::EptReader
// (its description and hierarchy; the tiles load as the view needs them), anything else
// with readCloudFile. Threading: create and call on the
// UI thread; the signals are emitted on the UI thread.
#include <QFutureWatcher>
#include <QObject>
#include <QPointer>
#include <QStringList>
#include <cstddef>
#include <memory>

#include "LoadedFile.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

class QProgressDialog;
class QWidget;

namespace traverse::gui {

class CloudLoader : public QObject {
  Q_OBJECT

 public:
  // Dialogs are parented to `dialogParent`.
  explicit CloudLoader(QWidget* dialogParent);
  ~CloudLoader() override;  // cancels and waits for a running job

  // Queues the files; they load in order. Safe to call while a load runs.
  void open(const QStringList& paths);
  bool busy() const;

  void setMaxBagClouds(std::size_t count) { maxBagClouds_ = count; }
  std::size_t maxBagClouds() const { return maxBagClouds_; }

  // The filter of the File > Open dialog.
  static QString fileDialogFilter();
  static bool isBag(const QString& path);
  static bool isEpt(const QString& path);  // an EPT folder or its ept.json (detectFileKind)
  // The job itself (runs on a worker thread; also callable directly).
  static Result<LoadedFile> load(const QString& path, std::size_t maxBagClouds,
                                 const Progress& progress);

 signals:
  void loaded(const traverse::gui::LoadedFile& file);
  void failed(const QString& path, const QString& message);  // not emitted on cancel
  void cancelled(const QString& path);
  void idle();  // the queue is empty and nothing runs

 private:
  using Outcome = std::shared_ptr<Result<LoadedFile>>;
  struct SharedWarnings;
  void startNext();
  void finishCurrent();
  void showError(const QString& message);

  QPointer<QWidget> dialogParent_;
  QProgressDialog* dialog_ = nullptr;
  QFutureWatcher<Outcome> watcher_;
  QStringList queue_;
  QString current_;
  Progress progress_;
  std::shared_ptr<SharedWarnings> warnings_;
  std::size_t maxBagClouds_ = 50;
};

}  // namespace traverse::gui
