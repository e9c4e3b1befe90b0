#pragma once
// The Acquire workspace wired into the window: the Acquire menu (Acquire Workspace…), the
// Acquire dock over an AcquireSession, the live scan as a layer of the CloudView (replaced at
// each redraw, listed in no file), a default bag per recording (the project's folder when it
// is saved, else ~/Traverse/recordings; session-YYYYMMDD-HHMMSS.bag), and "Process this
// recording", which opens the SLAM Post-process dialog with the bag just written.
// Threading: UI thread only.
#include <QObject>
#include <QString>

class QAction;

namespace traverse {
struct PointCloud;
}

namespace traverse::gui {

class AcquireDock;
class AcquireSession;
class MainWindow;

class AcquireFeature : public QObject {
  Q_OBJECT

 public:
  explicit AcquireFeature(MainWindow* window);
  ~AcquireFeature() override;

  QAction* workspaceAction() const { return action_; }
  AcquireDock* dock() const { return dock_; }
  AcquireSession* session() const { return session_; }
  int liveLayer() const { return liveLayer_; }  // -1 before the first live scan
  QString lastBag() const { return lastBag_; }  // the last recording closed
  QString defaultBagPath() const;
  void processLastRecording();  // what "Process this recording" does
  void shutDown();              // the window closes: a recording is stopped and its bag closed

 private:
  void onConnect();
  void onRecord();
  void showLive(const PointCloud& cloud);

  MainWindow* window_;
  AcquireSession* session_;
  AcquireDock* dock_;
  QAction* action_;
  int liveLayer_ = -1;
  QString lastBag_;
  QString suggested_;  // the default bag the dock was last given
};

}  // namespace traverse::gui
