#pragma once
// Tools > Changes… wired into the window: opens a change detection's changes.json (or the
// folder `traverse changes A B --out DIR` wrote), lists its clusters in the Changes dock and
// draws them as boxes over the cloud (ChangeBoxes: added green, removed red, moved orange,
// unobserved grey); a selected row's box is drawn white. When no cloud is shown yet, the
// changes.ply beside the file is opened too, and the boxes are drawn once it is in (the
// view's scene origin is its first cloud's). The file is small: read on the UI thread.
// Threading: UI thread only.
#include <QObject>
#include <QString>
#include <memory>

#include "changes/ChangesFile.hpp"
#include "core/Result.hpp"

class QAction;
class QMenu;

namespace traverse::gui {

class ChangeBoxes;
class ChangesDock;
class MainWindow;

class ChangesFeature : public QObject {
  Q_OBJECT

 public:
  ChangesFeature(MainWindow* window, QMenu* tools);
  ~ChangesFeature() override;

  QAction* changesAction() const { return action_; }
  ChangesDock* dock() const { return dock_; }
  ChangeBoxes* boxes() const { return boxes_.get(); }
  // Reads `path` (changes.json or its folder) and shows it; a one-sentence error otherwise
  // (also shown). finished() follows once the boxes are drawn.
  Status open(const QString& path);
  const changes::ChangesFile* file() const { return file_.get(); }

 signals:
  void finished(const QString& message);

 private:
  void showDialog();
  void draw();

  MainWindow* window_;
  QAction* action_;
  ChangesDock* dock_;
  std::unique_ptr<ChangeBoxes> boxes_;
  std::unique_ptr<changes::ChangesFile> file_;
  QString path_;
  bool waitingForCloud_ = false;
};

}  // namespace traverse::gui
